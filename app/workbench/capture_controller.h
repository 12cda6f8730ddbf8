#pragma once
// Live capture and the tracker's placement: the Capture menu, the stream read frame after frame (as
// fast as it comes) until stopped, the stream ends or the device fails, recording to a folder, and
// the two clicks on the depth view that place the tracker (the hand's palm, then the object).
#include <QObject>
#include <QPointF>
#include <QString>

class QAction;
class QMenu;
class QTimer;
class QWidget;

namespace hoi {

class ErrorReporter;
class Session;

class CaptureController : public QObject {
  Q_OBJECT
 public:
  CaptureController(Session* session, ErrorReporter* errors, QWidget* dialog_parent);
  // The Capture menu's actions.
  void fillMenu(QMenu* capture);
  // With a folder, records the stream there.
  void startCapture(const QString& record_folder = QString());
  void stopCapture();
  bool isCapturing() const;
  // Whether captures run the depth tracker and the physics on the stream.
  void setTrackStream(bool on);
  bool tracksStream() const;
  // The next two clicks on the depth view place the tracker.
  void beginTrackerPlacement();
  // A click on the depth view; true when the placement took it.
  bool takeDepthClick(const QPointF& pixel);

 signals:
  void message(const QString& text, int timeout_ms);
  // Before the stream's first frame (the timeline stops its playback).
  void captureStarting();

 private:
  void readNextFrame();

  Session* session_;
  ErrorReporter* errors_;
  QWidget* dialog_parent_;
  QTimer* timer_ = nullptr;
  QAction* track_stream_action_ = nullptr;
  int placement_step_ = 0;  // 1: waiting for the hand click, 2: for the object click
  QPointF placement_hand_pixel_;
};

}  // namespace hoi
