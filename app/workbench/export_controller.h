#pragma once
// Images out of the workbench and the scrub profile: screenshots of the window or one view, a frame
// range exported as PNGs, and profileScrub (the redraw time of each step, for hoi bench figures).
#include <QObject>
#include <QString>
#include <functional>
#include <vector>

class QMenu;
class QWidget;

namespace hoi {

class ErrorReporter;
class ImageView;
class PointCloudView;
class Session;

// Per scrub step, in ms: the whole step and its parts (the frame made current with its overlays'
// geometry, the 3D render, the 2D views with the events the step queued); and the process's
// resident memory after each step (MB, /proc/self/statm; empty where there is none).
struct ScrubProfile {
  std::vector<double> total_ms, frame_ms, view3d_ms, views2d_ms;
  std::vector<double> resident_mb;
};

struct WorkbenchViews {
  QWidget* window = nullptr;
  ImageView* depth = nullptr;
  ImageView* colour = nullptr;
  PointCloudView* cloud = nullptr;
};

class ExportController : public QObject {
  Q_OBJECT
 public:
  ExportController(Session* session, ErrorReporter* errors, WorkbenchViews views);
  // View > Screenshot and View > Export frame range; the range starts at current_frame().
  void fillMenu(QMenu* view, std::function<int()> current_frame);
  // Renders every view now and writes the window image; false (and a message) on failure.
  bool saveScreenshot(const QString& path);
  // One view ("depth", "colour", "3d") or the window ("window") as a PNG; false and a message on failure.
  bool saveViewImage(const QString& view, const QString& path);
  // Frames first..last (inclusive) of `view` as folder/frame_NNNNNN.png; returns the number written.
  int exportFrameRange(const QString& view, int first, int last, const QString& folder);
  // Steps through `frames` frames (wrapping) with every overlay on, rendering every view each step,
  // and returns the time of each step in ms (the frame's reading and preprocessing included). With
  // pace_fps > 0 a step starts every 1/pace_fps s (playback), else right after the last.
  ScrubProfile profileScrub(int frames, double pace_fps = 0.0);

 signals:
  void message(const QString& text, int timeout_ms);

 private:
  Session* session_;
  ErrorReporter* errors_;
  WorkbenchViews views_;
};

}  // namespace hoi
