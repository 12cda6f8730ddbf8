#pragma once
// Timeline: first/last, step -10/-1/+1/+10, play/pause at a chosen speed, slider, frame box, and a
// strip of markers under the slider (implausible frames, contact changes, prevented slides, frames
// where the tracker lost the object or did not see the hand) with jumps to the next and previous
// marker. Emits the frame the user asks for; the owner decides whether that frame becomes current
// and calls setCurrentFrame back.
#include <QColor>
#include <QWidget>
#include <vector>

#include "eval/frame_events.h"

class QSlider;
class QSpinBox;
class QToolButton;
class QLabel;
class QTimer;
class QComboBox;

namespace hoi {

class TimelineWidget : public QWidget {
  Q_OBJECT
 public:
  explicit TimelineWidget(QWidget* parent = nullptr);

  void setFrameCount(int count, double fps);
  struct Marker {
    int frame = 0;
    QColor colour;
    QString tip;
  };
  void setMarkers(std::vector<Marker> markers);
  const std::vector<Marker>& markers() const { return markers_; }
  // Playback speed factor (0.25 .. 4) of the sequence's fps.
  void setSpeed(double factor);
  double speed() const { return speed_; }
  void setCurrentFrame(int index);
  int currentFrame() const { return current_; }
  bool isPlaying() const;

 public slots:
  void stepBy(int delta);
  void goToFirst();
  void goToLast();
  // The next (previous) marked frame after (before) the current one; no-op when there is none.
  void goToNextMarker();
  void goToPreviousMarker();
  void togglePlay();
  void stop();

 signals:
  void frameRequested(int index);
  void playingChanged(bool playing);

 private:
  void advanceOnTimer();
  void updateInterval();

  QSlider* slider_ = nullptr;
  QSpinBox* frame_box_ = nullptr;
  QToolButton* play_button_ = nullptr;
  QLabel* count_label_ = nullptr;
  QTimer* timer_ = nullptr;
  QComboBox* speed_box_ = nullptr;
  class MarkerStrip* strip_ = nullptr;
  std::vector<Marker> markers_;
  double fps_ = 30.0;
  double speed_ = 1.0;
  int frame_count_ = 0;
  int current_ = 0;
};

// The timeline's markers of a run's frame events (findFrameEvents), one colour per kind of event,
// the event's name as the tip.
std::vector<TimelineWidget::Marker> frameEventMarkers(const std::vector<FrameEvent>& events);

}  // namespace hoi
