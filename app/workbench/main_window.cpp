#include "workbench/main_window.h"

#include <QAction>
#include <QApplication>
#include <QFileDialog>
#include <QMenuBar>
#include <QMessageBox>
#include <QAbstractSpinBox>
#include <QKeyEvent>
#include <QLineEdit>
#include <QSplitter>
#include <QStatusBar>
#include <QVBoxLayout>
#include <cstdio>

#include "hand/hand_mesh.h"
#include "io/error.h"
#include "widgets/image_conversion.h"
#include "widgets/image_view.h"
#include "widgets/point_cloud_view.h"
#include "widgets/session.h"
#include "widgets/timeline_widget.h"

namespace hoi {

MainWindow::MainWindow(Session* session, bool interactive, QWidget* parent)
    : QMainWindow(parent), session_(session), interactive_(interactive) {
  setWindowTitle(tr("hoi workbench"));
  auto* central = new QWidget(this);
  auto* layout = new QVBoxLayout(central);
  layout->setContentsMargins(2, 2, 2, 2);
  auto* splitter = new QSplitter(Qt::Horizontal, central);
  depth_view_ = new ImageView(tr("Depth"), splitter);
  depth_view_->setObjectName("depth_view");
  color_view_ = new ImageView(tr("Colour"), splitter);
  color_view_->setObjectName("color_view");
  cloud_view_ = new PointCloudView(splitter);
  cloud_view_->setObjectName("cloud_view");
  splitter->addWidget(depth_view_);
  splitter->addWidget(color_view_);
  splitter->addWidget(cloud_view_);
  splitter->setSizes({400, 400, 480});
  layout->addWidget(splitter, 1);
  timeline_ = new TimelineWidget(central);
  layout->addWidget(timeline_);
  setCentralWidget(central);
  buildMenus();

  connect(timeline_, &TimelineWidget::frameRequested, this, [this](int index) {
    if (!session_->setCurrentFrame(index)) timeline_->stop();
  });
  connect(session_, &Session::sequenceOpened, this, &MainWindow::showSequence);
  connect(session_, &Session::currentFrameChanged, this, &MainWindow::showFrame);
  connect(session_, &Session::errorOccurred, this, [this](const QString& message) {
    timeline_->stop();
    reportError(tr("Cannot read frame"), message);
  });

  // Left/Right/Space reach the timeline from anywhere in the window (also from the 3D view,
  // which would otherwise take them), except while typing in an input field.
  qApp->installEventFilter(this);
  statusBar()->showMessage(tr("Open a sequence folder with File > Open"));
  resize(1280, 640);
}

bool MainWindow::eventFilter(QObject* watched, QEvent* event) {
  if (event->type() != QEvent::KeyPress) return QMainWindow::eventFilter(watched, event);
  auto* widget = qobject_cast<QWidget*>(watched);
  if (!widget || widget->window() != this || qobject_cast<QAbstractSpinBox*>(widget) ||
      qobject_cast<QLineEdit*>(widget))
    return QMainWindow::eventFilter(watched, event);
  const auto* key = static_cast<QKeyEvent*>(event);
  if (key->modifiers() & (Qt::ControlModifier | Qt::AltModifier | Qt::MetaModifier)) return false;
  switch (key->key()) {
    case Qt::Key_Left: timeline_->stepBy(-1); return true;
    case Qt::Key_Right: timeline_->stepBy(1); return true;
    case Qt::Key_Space: timeline_->togglePlay(); return true;
    default: return QMainWindow::eventFilter(watched, event);
  }
}

void MainWindow::buildMenus() {
  QMenu* file = menuBar()->addMenu(tr("&File"));
  file->addAction(tr("&Open sequence folder..."), this, &MainWindow::chooseFolder, QKeySequence::Open);
  file->addAction(tr("Open .&oni recording..."), this, &MainWindow::chooseOniFile);
  file->addAction(tr("Open live &device"), this, [this] { openSequence("device"); });
  file->addSeparator();
  file->addAction(tr("&Quit"), qApp, &QApplication::quit, QKeySequence::Quit);
  QMenu* view = menuBar()->addMenu(tr("&View"));
  view->addAction(tr("Reset 3D camera"), this, [this] {
    cloud_view_->resetCamera();
    cloud_view_->renderNow();
  });
}

void MainWindow::chooseFolder() {
  const QString dir = QFileDialog::getExistingDirectory(this, tr("Open sequence folder"));
  if (!dir.isEmpty()) openSequence(dir);
}

void MainWindow::chooseOniFile() {
  const QString path = QFileDialog::getOpenFileName(this, tr("Open OpenNI2 recording"), QString(),
                                                    tr("OpenNI2 recordings (*.oni)"));
  if (!path.isEmpty()) openSequence(path);
}

bool MainWindow::openSequence(const QString& spec) {
  try {
    session_->openSequence(spec);
    return true;
  } catch (const InputError& e) {
    reportError(tr("Cannot open sequence"), QString::fromStdString(e.what()));
  } catch (const std::exception& e) {
    reportError(tr("Cannot open sequence"), QString::fromStdString(e.what()));
  }
  return false;
}

void MainWindow::showSequence() {
  const SequenceInfo& info = session_->info();
  timeline_->setFrameCount(session_->frameCount(), info.fps);
  cloud_view_->resetCameraOnNextCloud();
  setWindowTitle(tr("hoi workbench - %1").arg(session_->sequenceSpec()));
  if (!session_->groundTruthWarning().isEmpty())
    reportError(tr("Ground truth not shown"), session_->groundTruthWarning());
}

void MainWindow::showFrame(int index) {
  const Frame& frame = session_->currentFrame();
  const SequenceInfo& info = session_->info();
  const auto& options = session_->preprocessOptions();
  depth_view_->setImage(qimageFromDepth(frame.depth, info.depth_scale_m, options.min_depth_m,
                                        options.max_depth_m));
  color_view_->setImage(qimageFromBgr(frame.color));
  cloud_view_->setCloud(session_->currentCloud(), options.min_depth_m, options.max_depth_m);
  showGroundTruth(index);
  timeline_->setCurrentFrame(index);
  statusBar()->showMessage(tr("frame %1 of %2   %3 points   t = %4 s")
                               .arg(index)
                               .arg(session_->frameCount())
                               .arg(session_->currentCloud().size())
                               .arg(frame.timestamp_s, 0, 'f', 3));
}

void MainWindow::showGroundTruth(int index) {
  static const QColor kFingerColours[5] = {QColor(242, 77, 77), QColor(242, 191, 51), QColor(89, 217, 89),
                                           QColor(77, 166, 242), QColor(191, 102, 242)};
  const GroundTruthFrame* gt = session_->groundTruthFrame(index);
  if (!gt) {
    cloud_view_->clearOverlays();
    depth_view_->setMarkers({});
    color_view_->setMarkers({});
    return;
  }
  const auto& hand = session_->handModel();
  if (hand && gt->has_theta) {
    const HandSurfaceMesh surface = tessellateHand(*hand, hand->pose(gt->theta), 1, 12);
    cloud_view_->setHandSurface(surface.mesh, surface.normals);
  } else {
    cloud_view_->setHandSurface(TriangleMesh(), {});
  }
  Eigen::Isometry3d object_pose;
  object_pose.matrix() = gt->object_pose;
  cloud_view_->setObjectSurface(session_->objectMesh(), object_pose);
  cloud_view_->setFingertips(std::vector<Eigen::Vector3d>(gt->tips_m.begin(), gt->tips_m.end()));
  std::vector<ImageView::Marker> color_markers, depth_markers;
  const SequenceInfo& info = session_->info();
  for (int f = 0; f < kFingerCount; ++f) {
    const QString name = QString::fromStdString(fingerNames()[f]);
    color_markers.push_back({QPointF(gt->tips_px[f].x(), gt->tips_px[f].y()), kFingerColours[f], name, !gt->tips_visible[f]});
    const Eigen::Vector2d d = info.cameras.depth.project(gt->tips_m[f]);
    depth_markers.push_back({QPointF(d.x(), d.y()), kFingerColours[f], QString(), !gt->tips_visible[f]});
  }
  color_view_->setMarkers(color_markers);
  depth_view_->setMarkers(depth_markers);
}

void MainWindow::reportError(const QString& title, const QString& message) {
  last_error_ = message;
  std::fprintf(stderr, "error: %s\n", message.toLocal8Bit().constData());
  if (interactive_) QMessageBox::warning(this, title, message);
}

bool MainWindow::saveScreenshot(const QString& path) {
  QApplication::processEvents();
  cloud_view_->renderNow();
  const QImage image = grab().toImage();
  if (image.isNull() || !image.save(path)) {
    reportError(tr("Screenshot"), tr("%1: cannot be written").arg(path));
    return false;
  }
  return true;
}

}  // namespace hoi
