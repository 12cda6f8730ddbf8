#pragma once
// Timeline: slider, frame box, step and play/pause. Emits the frame the user asks for; the
// owner decides whether that frame becomes current and calls setCurrentFrame back.
#include <QWidget>

class QSlider;
class QSpinBox;
class QToolButton;
class QLabel;
class QTimer;

namespace hoi {

class TimelineWidget : public QWidget {
  Q_OBJECT
 public:
  explicit TimelineWidget(QWidget* parent = nullptr);

  void setFrameCount(int count, double fps);
  void setCurrentFrame(int index);
  int currentFrame() const { return current_; }
  bool isPlaying() const;

 public slots:
  void stepBy(int delta);
  void togglePlay();
  void stop();

 signals:
  void frameRequested(int index);
  void playingChanged(bool playing);

 private:
  void advanceOnTimer();

  QSlider* slider_ = nullptr;
  QSpinBox* frame_box_ = nullptr;
  QToolButton* play_button_ = nullptr;
  QLabel* count_label_ = nullptr;
  QTimer* timer_ = nullptr;
  int frame_count_ = 0;
  int current_ = 0;
};

}  // namespace hoi
