#pragma once
// The workbench window: depth, colour and 3D views of the current frame over a timeline.
#include <QMainWindow>

namespace hoi {

class Session;
class ImageView;
class PointCloudView;
class TimelineWidget;

class MainWindow : public QMainWindow {
  Q_OBJECT
 public:
  // `interactive` false: errors go to stderr instead of dialogs (batch screenshots).
  explicit MainWindow(Session* session, bool interactive, QWidget* parent = nullptr);

  // Opens a sequence; on failure reports the error (dialog or stderr) and returns false.
  bool openSequence(const QString& spec);
  // Renders every view now and writes the window image; false (and a message) on failure.
  bool saveScreenshot(const QString& path);
  QString lastError() const { return last_error_; }

 protected:
  bool eventFilter(QObject* watched, QEvent* event) override;

 private:
  void buildMenus();
  void showSequence();
  void showFrame(int index);
  void showGroundTruth(int index);
  void reportError(const QString& title, const QString& message);
  void chooseFolder();
  void chooseOniFile();

  Session* session_;
  bool interactive_;
  ImageView* depth_view_ = nullptr;
  ImageView* color_view_ = nullptr;
  PointCloudView* cloud_view_ = nullptr;
  TimelineWidget* timeline_ = nullptr;
  QString last_error_;
};

}  // namespace hoi
