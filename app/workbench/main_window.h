#pragma once
// The workbench window: depth, colour and 3D views of the current frame over a timeline.
#include <QMainWindow>
#include <vector>

namespace hoi {
struct FrameResult;
}
class QAction;
class QMenu;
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

// Per scrub step, in ms: the whole step and its parts (the frame made current with its overlays'
// geometry, the 3D render, the 2D views with the events the step queued).
struct ScrubProfile {
  std::vector<double> total_ms, frame_ms, view3d_ms, views2d_ms;
};

class MainWindow : public QMainWindow {
  Q_OBJECT
 public:
  // `interactive` false: errors go to stderr instead of dialogs (batch screenshots).
  explicit MainWindow(Session* session, bool interactive, QWidget* parent = nullptr);

  // Opens a sequence; on failure reports the error (dialog or stderr) and returns false.
  bool openSequence(const QString& spec);
  // Renders every view now and writes the window image; false (and a message) on failure.
  bool saveScreenshot(const QString& path);
  // One view ("depth", "colour", "3d") or the window ("window") as a PNG; false and a message on failure.
  bool saveViewImage(const QString& view, const QString& path);
  // Frames first..last (inclusive) of `view` as folder/frame_NNNNNN.png; returns the number written.
  int exportFrameRange(const QString& view, int first, int last, const QString& folder);
  // Window layout, docks and the 3D camera, kept between sessions (QSettings).
  void saveLayout() const;
  void restoreLayout();
  // Capture: reads the open stream frame after frame (as fast as it comes) until stopped, the
  // stream ends or the device fails; with a folder, records it there.
  void startCapture(const QString& record_folder = QString());
  void stopCapture();
  bool isCapturing() const;
  // Whether captures run the depth tracker and the physics on the stream (Capture menu).
  void setTrackStream(bool on);
  bool tracksStream() const;
  // The next two clicks on the depth view place the tracker: the hand's palm, then the object.
  void beginTrackerPlacement();
  // Loads results.json of one mode / a label file; on failure reports the error and returns false.
  bool loadResults(const QString& path);
  bool openLabels(const QString& path);
  void setLabelingMode(bool on);
  // Shows a dock: "evaluation", "tuning", "plots" or "inspector"; false (and a message) otherwise.
  bool showPanel(const QString& name);
  // Steps through `frames` frames (wrapping) with every overlay on, rendering every view each step,
  // and returns the time of each step in ms (the frame's reading and preprocessing included). With
  // pace_fps > 0 a step starts every 1/pace_fps s (playback), else right after the last.
  ScrubProfile profileScrub(int frames, double pace_fps = 0.0);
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
  QString lastError() const { return last_error_; }

 protected:
  bool eventFilter(QObject* watched, QEvent* event) override;
  void closeEvent(QCloseEvent* event) override;

 private:
  void buildMenus();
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
  void buildLayerMenu(QMenu* view);
  void buildLabelMenu();
  void reportError(const QString& title, const QString& message);
  void chooseFolder();
  void chooseOniFile();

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
  QAction* labeling_action_ = nullptr;
  std::vector<QAction*> tip_actions_;
  QTextBrowser* inspector_ = nullptr;
  int inspected_finger_ = -1;  // picked in 3D; -1: all five
  bool camera_restored_ = false;
  bool segment_cloud_ = true;
  class QTimer* capture_timer_ = nullptr;
  class QAction* track_stream_action_ = nullptr;
  int placement_step_ = 0;  // 1: waiting for the hand click, 2: for the object click
  QPointF placement_hand_pixel_;
  QString last_error_;
};

}  // namespace hoi
