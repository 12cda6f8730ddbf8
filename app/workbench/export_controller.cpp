#include "workbench/export_controller.h"

#include <QApplication>
#include <QDir>
#include <QFileDialog>
#include <QMenu>
#include <QPainter>
#include <algorithm>
#include <chrono>
#include <fstream>
#include <unistd.h>

#include "widgets/image_view.h"
#include "widgets/point_cloud_view.h"
#include "widgets/session.h"
#include "workbench/error_reporter.h"

namespace hoi {

ExportController::ExportController(Session* session, ErrorReporter* errors, WorkbenchViews views)
    : QObject(views.window), session_(session), errors_(errors), views_(views) {}

void ExportController::fillMenu(QMenu* view, std::function<int()> current_frame) {
  QMenu* shots = view->addMenu(tr("&Screenshot"));
  for (const char* name : {"window", "depth", "colour", "3d"}) {
    shots->addAction(tr("of the %1...").arg(name), this, [this, name] {
      const QString path = QFileDialog::getSaveFileName(views_.window, tr("Save screenshot"), QString(), tr("PNG (*.png)"));
      if (!path.isEmpty()) saveViewImage(name, path);
    });
  }
  view->addAction(tr("Export frame range as PNG..."), this, [this, current_frame] {
    const QString folder = QFileDialog::getExistingDirectory(views_.window, tr("Folder for the frames"));
    if (folder.isEmpty()) return;
    const int first = current_frame();
    const int last = std::min(session_->frameCount() - 1, first + 99);
    const int written = exportFrameRange("window", first, last, folder);
    emit message(tr("wrote %1 frames to %2").arg(written).arg(folder), 5000);
  });
}

bool ExportController::saveScreenshot(const QString& path) {
  QApplication::processEvents();
  // The 3D view is a native OpenGL window that grab() does not see: its own image goes where it is.
  // (Rendered before grab(), which leaves the view's OpenGL state unfit for a render of its own.)
  PointCloudView* cloud = views_.cloud;
  const QImage view3d = cloud->isVisible() ? cloud->renderToImage() : QImage();  // full detail
  QImage image = views_.window->grab().toImage();
  if (!view3d.isNull()) {
    QPainter painter(&image);
    painter.drawImage(QRect(cloud->mapTo(views_.window, QPoint(0, 0)), cloud->size()), view3d);
  }
  if (image.isNull() || !image.save(path)) {
    errors_->report(tr("Screenshot"), tr("%1: cannot be written").arg(path));
    return false;
  }
  return true;
}

bool ExportController::saveViewImage(const QString& view, const QString& path) {
  QApplication::processEvents();
  QImage image;
  if (view == "window") return saveScreenshot(path);
  if (view == "3d") image = views_.cloud->renderToImage();
  else if (view == "depth") image = views_.depth->grab().toImage();
  else if (view == "colour" || view == "color") image = views_.colour->grab().toImage();
  else {
    errors_->report(tr("Screenshot"), tr("%1: unknown view (depth, colour, 3d or window)").arg(view));
    return false;
  }
  if (image.isNull() || !image.save(path)) {
    errors_->report(tr("Screenshot"), tr("%1: cannot be written").arg(path));
    return false;
  }
  return true;
}

int ExportController::exportFrameRange(const QString& view, int first, int last, const QString& folder) {
  if (!QDir().mkpath(folder)) {
    errors_->report(tr("Export"), tr("%1: cannot be created").arg(folder));
    return 0;
  }
  int written = 0;
  for (int i = std::max(0, first); i <= std::min(last, session_->frameCount() - 1); ++i) {
    if (!session_->setCurrentFrame(i)) break;
    if (!saveViewImage(view, QDir(folder).filePath(QString("frame_%1.png").arg(i, 6, 10, QChar('0'))))) break;
    ++written;
  }
  return written;
}

namespace {

// The resident set of this process in MB (Linux: /proc/self/statm), or a negative number.
double residentMegabytes() {
  std::ifstream statm("/proc/self/statm");
  long long size_pages = 0, resident_pages = 0;
  if (!(statm >> size_pages >> resident_pages)) return -1.0;
  return static_cast<double>(resident_pages) * static_cast<double>(::sysconf(_SC_PAGESIZE)) / (1024.0 * 1024.0);
}

}  // namespace

ScrubProfile ExportController::profileScrub(int frames, double pace_fps) {
  PhysicsLayers all;
  all.ghost = true;
  views_.cloud->setPhysicsLayers(all);
  QApplication::processEvents();
  ScrubProfile profile;
  const int count = std::max(1, session_->frameCount());
  const int start = session_->currentFrameIndex();
  const auto ms = [](auto from, auto to) { return std::chrono::duration<double, std::milli>(to - from).count(); };
  auto next_step = std::chrono::steady_clock::now();
  for (int k = 1; k <= frames; ++k) {
    if (pace_fps > 0) {  // as playback: the next step when its time comes (the events of the wait handled)
      next_step += std::chrono::microseconds(static_cast<long long>(1e6 / pace_fps));
      while (std::chrono::steady_clock::now() < next_step) QApplication::processEvents(QEventLoop::AllEvents, 1);
    }
    // One step as the timeline makes it, done to the end: the frame (from the prefetch cache when the
    // worker has it), the 3D view rendered, then the event loop's turn as in the application: the 2D
    // views and the timeline painted in one pass (one flush to the screen), the plots' cursor.
    const auto begin = std::chrono::steady_clock::now();
    session_->setCurrentFrame((start + k) % count);
    const auto shown = std::chrono::steady_clock::now();
    views_.cloud->renderNow();
    const auto rendered = std::chrono::steady_clock::now();
    QApplication::processEvents();
    const auto end = std::chrono::steady_clock::now();
    profile.frame_ms.push_back(ms(begin, shown));
    profile.view3d_ms.push_back(ms(shown, rendered));
    profile.views2d_ms.push_back(ms(rendered, end));
    profile.total_ms.push_back(ms(begin, end));
    if (const double resident = residentMegabytes(); resident >= 0.0) profile.resident_mb.push_back(resident);
  }
  return profile;
}

}  // namespace hoi
