#include "workbench/capture_controller.h"

#include <QAction>
#include <QFileDialog>
#include <QMenu>
#include <QTimer>

#include "widgets/session.h"
#include "workbench/error_reporter.h"

namespace hoi {

CaptureController::CaptureController(Session* session, ErrorReporter* errors, QWidget* dialog_parent)
    : QObject(dialog_parent), session_(session), errors_(errors), dialog_parent_(dialog_parent) {
  track_stream_action_ = new QAction(tr("&Track the stream (Stage I + physics, mode full)"), this);
  track_stream_action_->setCheckable(true);
}

void CaptureController::fillMenu(QMenu* capture) {
  capture->addAction(tr("&Start the stream"), this, [this] { startCapture(); });
  capture->addAction(tr("Start and &record to a folder..."), this, [this] {
    const QString folder = QFileDialog::getSaveFileName(dialog_parent_, tr("New sequence folder for the recording"));
    if (!folder.isEmpty()) startCapture(folder);
  });
  capture->addAction(tr("S&top"), this, [this] { stopCapture(); });
  capture->addSeparator();
  capture->addAction(track_stream_action_);
  capture->addAction(tr("&Place the tracker: click the hand, then the object"), this, [this] { beginTrackerPlacement(); });
  capture->addAction(tr("Use a &known object model..."), this, [this] {
    const QString path = QFileDialog::getOpenFileName(dialog_parent_, tr("Object mesh (metres, the object's frame)"),
                                                      QString(), tr("Meshes (*.ply *.obj)"));
    if (path.isEmpty()) return;
    if (errors_->attempt(tr("Known object model"), [&] { session_->setKnownObjectModel(path.toStdString()); }))
      emit message(tr("live tracking uses %1 instead of fusing the object").arg(path), 5000);
  });
  capture->addAction(tr("&Fuse the object (no known model)"), this, [this] {
    session_->setKnownObjectModel("");
    emit message(tr("live tracking fuses the object"), 5000);
  });
  capture->addAction(tr("Object model &complete now"), this, [this] {
    session_->forceObjectComplete();
    emit message(tr("the object model counts as complete from frame %1").arg(session_->currentFrameIndex()), 5000);
  });
}

void CaptureController::setTrackStream(bool on) { track_stream_action_->setChecked(on); }
bool CaptureController::tracksStream() const { return track_stream_action_->isChecked(); }

void CaptureController::beginTrackerPlacement() {
  if (!session_->hasSequence()) {
    errors_->report(tr("Place the tracker"), tr("Open a live device, an .oni file or a sequence first."));
    return;
  }
  placement_step_ = 1;
  emit message(tr("Place the tracker: click the middle of the hand in the depth view"), 0);
}

bool CaptureController::takeDepthClick(const QPointF& pixel) {
  if (placement_step_ == 1) {
    placement_hand_pixel_ = pixel;
    placement_step_ = 2;
    emit message(tr("Place the tracker: now click the object in the depth view"), 0);
    return true;
  }
  if (placement_step_ != 2) return false;
  placement_step_ = 0;
  if (errors_->attempt(tr("Cannot place the tracker"), [&] {
        session_->placeTrackerStart(Eigen::Vector2d(placement_hand_pixel_.x(), placement_hand_pixel_.y()),
                                    Eigen::Vector2d(pixel.x(), pixel.y()));
      }))
    emit message(tr("tracker placed: Capture > Track the stream, then start the stream"), 8000);
  return true;
}

void CaptureController::startCapture(const QString& record_folder) {
  if (!session_->hasSequence()) {
    errors_->report(tr("Capture"), tr("Open a live device or an .oni file first (File menu)."));
    return;
  }
  if (tracksStream() &&
      !errors_->attempt(tr("Cannot track the stream"), [&] { session_->startLiveTracking(RefinementMode::kFull); }))
    return;
  if (!record_folder.isEmpty() &&
      !errors_->attempt(tr("Cannot record"), [&] { session_->startRecording(record_folder); }))
    return;
  emit captureStarting();
  if (!timer_) {
    timer_ = new QTimer(this);
    timer_->setInterval(0);  // as fast as frames come (a device's read blocks until the next)
    connect(timer_, &QTimer::timeout, this, &CaptureController::readNextFrame);
  }
  timer_->start();
}

void CaptureController::readNextFrame() {
  if (!session_->nextStreamFrame()) {
    stopCapture();
    return;
  }
  QString tracking;
  if (const KinematicEstimate* e = session_->lastLiveEstimate(); e && session_->isLiveTracking())
    tracking = tr(", Stage I %1 ms, object model %2%3%4%5")
                   .arg(e->total_ms, 0, 'f', 1)
                   .arg(e->object_complete ? tr("complete") : tr("fusing"))
                   .arg(e->object_lost ? tr(", object lost: it stays where it was last seen until it is back there") : QString())
                   .arg(e->hand_lost ? tr(", hand not seen: it keeps its pose and is picked up again when seen") : QString())
                   .arg(e->hand_tracking_lost ? tr(", hand lost (unhealthy fit): searching for it")
                        : e->hand_recovered   ? tr(", hand recovered")
                                              : QString());
  emit message(tr("capturing: frame %1, %2 fps%3%4")
                   .arg(session_->streamedFrames())
                   .arg(session_->streamFps(), 0, 'f', 1)
                   .arg(session_->isRecording() ? tr(", recording") : QString())
                   .arg(tracking),
               0);
}

void CaptureController::stopCapture() {
  if (timer_) timer_->stop();
  session_->stopLiveTracking();
  if (session_->isRecording()) {
    const int kept = session_->stopRecording();
    emit message(tr("recording finished: %1 frames").arg(kept), 8000);
  }
}

bool CaptureController::isCapturing() const { return timer_ && timer_->isActive(); }

}  // namespace hoi
