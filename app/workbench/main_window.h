#pragma once
// The workbench window: depth, colour and 3D views of the current frame over a timeline, the panels
// in docks, the menus. It lays out and wires: files in and out live in FileController, capture
// and the tracker's placement in CaptureController, images out and the scrub profile in
// ExportController, the View menu in ViewMenuController, labelling's menu and toolbar in
// LabelMenuController, error reporting in ErrorReporter; what the views draw comes from the pure
// functions of widgets/ (physics_overlay.h, inspector_text.h, image_markers.h, frameEventMarkers).
#include <QMainWindow>
#include <vector>

#include "workbench/capture_controller.h"
#include "workbench/error_reporter.h"
#include "workbench/export_controller.h"
#include "workbench/file_controller.h"

namespace hoi {
struct FrameResult;
}
class QDockWidget;
class QSplitter;
class QTextBrowser;

namespace hoi {

class Session;
class ImageView;
class PointCloudView;
class TimelineWidget;
class LabelingController;
class EvaluationPanel;
class TuningPanel;
class PlotsPanel;
class ViewMenuController;
class LabelMenuController;

class MainWindow : public QMainWindow {
  Q_OBJECT
 public:
  // `interactive` false: errors go to stderr instead of dialogs (batch screenshots).
  explicit MainWindow(Session* session, bool interactive, QWidget* parent = nullptr);

  // Opens a sequence; on failure reports the error (dialog or stderr) and returns false.
  bool openSequence(const QString& spec) { return files_->openSequence(spec); }
  // Images out (ExportController).
  bool saveScreenshot(const QString& path) { return exporter_->saveScreenshot(path); }
  bool saveViewImage(const QString& view, const QString& path) { return exporter_->saveViewImage(view, path); }
  int exportFrameRange(const QString& view, int first, int last, const QString& folder) {
    return exporter_->exportFrameRange(view, first, last, folder);
  }
  // Window layout, docks and the 3D camera, kept between sessions (QSettings).
  void saveLayout() const;
  void restoreLayout();
  // Capture and the tracker's placement (CaptureController).
  void startCapture(const QString& record_folder = QString()) { capture_->startCapture(record_folder); }
  void stopCapture() { capture_->stopCapture(); }
  bool isCapturing() const { return capture_->isCapturing(); }
  void setTrackStream(bool on) { capture_->setTrackStream(on); }
  bool tracksStream() const { return capture_->tracksStream(); }
  void beginTrackerPlacement() { capture_->beginTrackerPlacement(); }
  // Loads results.json of one mode / a label file; on failure reports the error and returns false.
  bool loadResults(const QString& path) { return files_->loadResults(path); }
  bool openLabels(const QString& path) { return files_->openLabels(path); }
  void setLabelingMode(bool on);
  // Shows a dock: "evaluation", "tuning", "plots" or "inspector"; false (and a message) otherwise.
  bool showPanel(const QString& name);
  ScrubProfile profileScrub(int frames, double pace_fps = 0.0) { return exporter_->profileScrub(frames, pace_fps); }
  // Zooms the colour view on the fingertip markers of the current frame (after layout).
  void focusColourViewOnHand();
  // Points the 3D camera at the fingertips of the current frame (results, else ground truth).
  void focus3dOnHand();
  LabelingController* labeling() const { return labeling_; }
  EvaluationPanel* evaluationPanel() const { return evaluation_; }
  PointCloudView* cloudView() const { return cloud_view_; }
  TuningPanel* tuningPanel() const { return tuning_; }
  PlotsPanel* plotsPanel() const { return plots_; }
  QString inspectorText() const;
  QString lastError() const { return errors_.lastError(); }

 protected:
  bool eventFilter(QObject* watched, QEvent* event) override;
  void closeEvent(QCloseEvent* event) override;

 private:
  void buildMenus(const std::vector<QDockWidget*>& docks, QSplitter* splitter);
  void showSequence();
  void showFrame(int index);
  void showGroundTruth(int index);
  void showMarkers2d();
  void showPhysics(int index);
  // The frame the 3D view and the inspector show: the tuning panel's re-solve of it, else the
  // inspected mode's; null without results for the frame.
  const FrameResult* shownResult(int index) const;
  void showInspector();
  void showTimelineMarkers();

  Session* session_;
  bool interactive_;
  ImageView* depth_view_ = nullptr;
  ImageView* color_view_ = nullptr;
  PointCloudView* cloud_view_ = nullptr;
  TimelineWidget* timeline_ = nullptr;
  LabelingController* labeling_ = nullptr;
  EvaluationPanel* evaluation_ = nullptr;
  TuningPanel* tuning_ = nullptr;
  PlotsPanel* plots_ = nullptr;
  QTextBrowser* inspector_ = nullptr;
  int inspected_finger_ = -1;  // picked in 3D; -1: all five
  bool camera_restored_ = false;
  ErrorReporter errors_;
  CaptureController* capture_ = nullptr;
  FileController* files_ = nullptr;
  ExportController* exporter_ = nullptr;
  ViewMenuController* view_menu_ = nullptr;
  LabelMenuController* label_menu_ = nullptr;
};

}  // namespace hoi
