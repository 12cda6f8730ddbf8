#include "workbench/main_window.h"

#include <QAction>
#include <QDockWidget>
#include <QCloseEvent>
#include <QSettings>
#include <QTextBrowser>
#include <QApplication>
#include <QMenuBar>
#include <QAbstractSpinBox>
#include <QKeyEvent>
#include <QLineEdit>
#include <QSplitter>
#include <QStatusBar>
#include <QVBoxLayout>

#include "eval/frame_events.h"
#include "hand/hand_mesh.h"
#include "widgets/evaluation_panel.h"
#include "widgets/image_markers.h"
#include "widgets/image_view.h"
#include "widgets/inspector_text.h"
#include "widgets/labeling_controller.h"
#include "widgets/point_cloud_view.h"
#include "widgets/session.h"
#include "widgets/timeline_widget.h"
#include "widgets/plots_panel.h"
#include "widgets/tuning_panel.h"
#include "workbench/capture_controller.h"
#include "workbench/error_reporter.h"
#include "workbench/export_controller.h"
#include "workbench/file_controller.h"
#include "workbench/label_menu_controller.h"
#include "workbench/view_menu_controller.h"

namespace hoi {

MainWindow::MainWindow(Session* session, bool interactive, QWidget* parent)
    : QMainWindow(parent), session_(session), interactive_(interactive), errors_(this, interactive) {
  setWindowTitle(tr("hoi workbench"));
  capture_ = new CaptureController(session_, &errors_, this);
  files_ = new FileController(session_, &errors_, this);
  connect(files_, &FileController::resultsLoaded, this, [this] { findChild<QDockWidget*>("evaluation_dock")->show(); });
  connect(capture_, &CaptureController::message, this, [this](const QString& text, int ms) { statusBar()->showMessage(text, ms); });
  auto* central = new QWidget(this);
  auto* layout = new QVBoxLayout(central);
  layout->setContentsMargins(2, 2, 2, 2);
  auto* splitter = new QSplitter(Qt::Horizontal, central);
  splitter->setObjectName("view_splitter");
  depth_view_ = new ImageView(tr("Depth"), splitter);
  connect(depth_view_, &ImageView::pixelClicked, this, [this](const QPointF& pixel) { capture_->takeDepthClick(pixel); });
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
  labeling_ = new LabelingController(session_, color_view_, this);
  connect(capture_, &CaptureController::captureStarting, timeline_, &TimelineWidget::stop);
  exporter_ = new ExportController(session_, &errors_, {this, depth_view_, color_view_, cloud_view_});
  connect(exporter_, &ExportController::message, this, [this](const QString& text, int ms) { statusBar()->showMessage(text, ms); });
  // Panels: docks named "<name>_dock", hidden until asked for (View menu, --panels).
  const auto add_dock = [this](QWidget* panel, const QString& title, const QString& name, Qt::DockWidgetArea area) {
    panel->setObjectName(name + "_panel");
    auto* dock = new QDockWidget(title, this);
    dock->setObjectName(name + "_dock");
    dock->setWidget(panel);
    addDockWidget(area, dock);
    dock->hide();
    return dock;
  };
  evaluation_ = new EvaluationPanel(session_, this);
  plots_ = new PlotsPanel(session_, this);
  tuning_ = new TuningPanel(session_, this);
  inspector_ = new QTextBrowser(this);
  auto* evaluation_dock = add_dock(evaluation_, tr("Evaluation"), "evaluation", Qt::RightDockWidgetArea);
  auto* plots_dock = add_dock(plots_, tr("Plots"), "plots", Qt::BottomDockWidgetArea);
  auto* tuning_dock = add_dock(tuning_, tr("Tuning"), "tuning", Qt::LeftDockWidgetArea);
  auto* inspector_dock = add_dock(inspector_, tr("Inspector"), "inspector", Qt::RightDockWidgetArea);
  connect(plots_, &PlotsPanel::frameRequested, this, [this](int frame) { session_->setCurrentFrame(frame); });
  connect(tuning_, &TuningPanel::errorOccurred, this, [this](const QString& m) { errors_.report(tr("Parameters"), m); });
  connect(session_, &Session::tunedResultChanged, this, [this] { showPhysics(session_->currentFrameIndex()); });
  buildMenus({evaluation_dock, inspector_dock, tuning_dock, plots_dock}, splitter);
  connect(cloud_view_, &PointCloudView::contactPicked, this, [this](int finger) {
    inspected_finger_ = finger;
    findChild<QDockWidget*>("inspector_dock")->show();
    showInspector();
  });
  connect(session_, &Session::resultsChanged, this, [this] {
    if (session_->hasSequence()) showFrame(session_->currentFrameIndex());  // the cloud's labels too
    showTimelineMarkers();
  });

  connect(session_, &Session::labelsChanged, this, &MainWindow::showMarkers2d);
  connect(session_, &Session::resultsChanged, this, &MainWindow::showMarkers2d);
  connect(labeling_, &LabelingController::frameRequested, this, [this](int index) { session_->setCurrentFrame(index); });
  connect(labeling_, &LabelingController::message, this, [this](const QString& text) { statusBar()->showMessage(text, 4000); });
  connect(evaluation_, &EvaluationPanel::errorOccurred, this, [this](const QString& m) { errors_.report(tr("Evaluation"), m); });

  connect(timeline_, &TimelineWidget::frameRequested, this, [this](int index) {
    if (!session_->setCurrentFrame(index)) timeline_->stop();
  });
  connect(session_, &Session::sequenceOpened, this, &MainWindow::showSequence);
  connect(session_, &Session::currentFrameChanged, this, &MainWindow::showFrame);
  connect(session_, &Session::errorOccurred, this, [this](const QString& message) {
    timeline_->stop();
    errors_.report(tr("Cannot read frame"), message);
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
  if (labeling_->handleKey(*key)) return true;
  switch (key->key()) {
    case Qt::Key_Left: timeline_->stepBy(key->modifiers() & Qt::ShiftModifier ? -10 : -1); return true;
    case Qt::Key_Right: timeline_->stepBy(key->modifiers() & Qt::ShiftModifier ? 10 : 1); return true;
    case Qt::Key_Home: timeline_->goToFirst(); return true;
    case Qt::Key_End: timeline_->goToLast(); return true;
    case Qt::Key_M:
      if (key->modifiers() & Qt::ShiftModifier) timeline_->goToPreviousMarker(); else timeline_->goToNextMarker();
      return true;
    case Qt::Key_Space: timeline_->togglePlay(); return true;
    default: return QMainWindow::eventFilter(watched, event);
  }
}

void MainWindow::buildMenus(const std::vector<QDockWidget*>& docks, QSplitter* splitter) {
  QMenu* file = menuBar()->addMenu(tr("&File"));
  files_->fillFileMenu(file);
  QMenu* capture = menuBar()->addMenu(tr("&Capture"));
  capture_->fillMenu(capture);
  QMenu* view = menuBar()->addMenu(tr("&View"));
  view->setObjectName("view_menu");
  exporter_->fillMenu(view, [this] { return timeline_->currentFrame(); });
  view_menu_ = new ViewMenuController(session_, cloud_view_, this);
  view_menu_->fillMenu(view, docks, [this] { focus3dOnHand(); });
  connect(view_menu_, &ViewMenuController::cloudColouringChanged, this, [this] {
    if (session_->hasSequence()) showFrame(session_->currentFrameIndex());
  });
  label_menu_ = new LabelMenuController(session_, labeling_, files_, &errors_, {this, depth_view_, color_view_, splitter});
  connect(label_menu_, &LabelMenuController::message, this, [this](const QString& text, int ms) { statusBar()->showMessage(text, ms); });
  connect(label_menu_, &LabelMenuController::zoomOnHandRequested, this, &MainWindow::focusColourViewOnHand);
  connect(label_menu_, &LabelMenuController::markersChanged, this, &MainWindow::showMarkers2d);
}

void MainWindow::showTimelineMarkers() {
  std::vector<TimelineWidget::Marker> markers;
  const int mode = session_->inspectedMode();
  if (mode >= 0) {
    const GroundTruth* truth = session_->groundTruth();
    const auto held = [this, truth](const FrameResult& r) {
      if (truth)
        if (const GroundTruthFrame* gt = session_->groundTruthFrame(r.index); gt && gt->held_known) return gt->held;
      return r.object_carried;
    };
    markers = frameEventMarkers(findFrameEvents(session_->loadedResults(static_cast<size_t>(mode)).frames, held));
  }
  timeline_->setMarkers(std::move(markers));
}

void MainWindow::showPhysics(int index) {
  const int mode = session_->inspectedMode();
  const FrameResult* tuned = session_->tunedFrame();
  const FrameResult* r = shownResult(index);
  if (!r) {
    cloud_view_->setPhysicsOverlay(PhysicsOverlay());
    showInspector();
    return;
  }
  const LoadedResults& run = session_->loadedResults(static_cast<size_t>(mode));
  PhysicsOverlayInputs inputs;
  inputs.friction_mu = tuned ? session_->options().optimizer.friction_mu : run.friction_mu;
  inputs.max_candidate_distance_m = tuned ? session_->options().optimizer.max_candidate_distance_m : run.max_candidate_distance_m;
  const TriangleMesh& shown_mesh = session_->shownObjectMesh();
  if (!shown_mesh.empty()) {
    const GroundTruth* truth = session_->groundTruth();
    const ObjectDynamicsOptions& dynamics = session_->options().dynamics;
    inputs.has_object_model = true;
    inputs.object_mass_kg = truth ? truth->object_mass_kg : dynamics.object_mass_kg;
    inputs.gravity_m_s2 = dynamics.gravity_m_s2;
    // Eq. 4 of the model the run used (the fused surface for tracker runs).
    inputs.centre_of_mass_object = &shown_mesh == &session_->objectMesh()
                                       ? session_->objectCentreOfMass()
                                       : hollowMassProperties(shown_mesh.vertices, inputs.object_mass_kg).centre_of_mass;
  }
  if (const FrameResult* ghost = session_->tunedGhost()) {
    inputs.ghosts.push_back(ghost);  // after a parameter change: the result shown before it
  } else {
    for (int back = 1; back <= 5; ++back)
      inputs.ghosts.push_back(session_->fullResultFrame(static_cast<size_t>(mode), index - back));
  }
  const PhysicsOverlay overlay = physicsOverlayOf(*r, inputs);
  cloud_view_->setPhysicsOverlay(overlay);
  if (const HandModel* hand = session_->inspectedHandModel()) {  // the run's own hand where it carries one
    const HandSurfaceMesh surface = tessellateHand(*hand, hand->pose(r->theta), 1, 12);
    cloud_view_->setHandSurface(surface.mesh, surface.normals);
    cloud_view_->setFingertips(std::vector<Eigen::Vector3d>(r->tips_m.begin(), r->tips_m.end()));
  }
  // object.nonrigid: the run's canonical surface through the frame's deformation, with its graph.
  const Session::ShownDeformation deformation = session_->shownDeformation(*r);
  if (deformation.graph && deformation.canonical_surface)
    cloud_view_->setObjectSurface(*deformation.canonical_surface, r->object_pose, deformation.graph.get());
  else if (!shown_mesh.empty())
    cloud_view_->setObjectSurface(shown_mesh, r->object_pose);
  showInspector();
}

QString MainWindow::inspectorText() const { return inspector_->toPlainText(); }

void MainWindow::showInspector() {
  const int index = session_->currentFrameIndex();
  const int mode = session_->inspectedMode();
  const FrameResult* tuned = session_->tunedFrame();
  const FrameResult* r = shownResult(index);
  if (!r) {
    inspector_->setPlainText(tr("No results for frame %1 (File > Load results).").arg(index));
    return;
  }
  InspectorInputs inputs;
  inputs.mode = session_->runs()[mode].summary.mode;
  inputs.re_solved = tuned != nullptr;
  inputs.friction_mu = tuned ? session_->options().optimizer.friction_mu : session_->loadedResults(static_cast<size_t>(mode)).friction_mu;
  inputs.optimizer = session_->options().optimizer;
  inputs.object_mass_kg = session_->options().dynamics.object_mass_kg;
  inputs.gravity_m_s2 = session_->options().dynamics.gravity_m_s2;
  inputs.only_finger = inspected_finger_;
  const QString html = inspectorHtml(*r, inputs);
  inspector_->setHtml(html);
}

void MainWindow::setLabelingMode(bool on) { label_menu_->setLabelingMode(on); }

bool MainWindow::showPanel(const QString& name) {
  auto* dock = findChild<QDockWidget*>(name + "_dock");
  if (!dock) {
    errors_.report(tr("Panels"), tr("%1: unknown panel (evaluation, tuning, plots, inspector)").arg(name));
    return false;
  }
  dock->show();
  return true;
}

void MainWindow::focusColourViewOnHand() {
  QApplication::processEvents();  // lay out first: the zoom depends on the view's size
  color_view_->zoomToMarkers();
  focus3dOnHand();
}

void MainWindow::focus3dOnHand() {
  // The fingertips of the inspected results, else of the ground truth.
  const int index = session_->currentFrameIndex();
  std::vector<Eigen::Vector3d> tips;
  if (const FrameResult* r = shownResult(index))
    tips.assign(r->tips_m.begin(), r->tips_m.end());
  else if (const GroundTruthFrame* gt = session_->groundTruthFrame(index))
    tips.assign(gt->tips_m.begin(), gt->tips_m.end());
  if (tips.empty()) return;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (const auto& t : tips) centre += t / static_cast<double>(tips.size());
  cloud_view_->focusOn(centre, 0.22);
}

void MainWindow::showSequence() {
  const SequenceInfo& info = session_->info();
  timeline_->setFrameCount(session_->frameCount(), info.fps);
  if (!camera_restored_) cloud_view_->resetCameraOnNextCloud();
  camera_restored_ = false;  // a restored camera serves the first sequence only
  setWindowTitle(tr("hoi workbench - %1").arg(session_->sequenceSpec()));
  if (!session_->groundTruthWarning().isEmpty())
    errors_.report(tr("Ground truth"), session_->groundTruthWarning());
  if (!session_->labelsWarning().isEmpty()) errors_.report(tr("Labels not loaded"), session_->labelsWarning());
  if (labeling_->isActive() && !session_->canLabel()) setLabelingMode(false);
}

void MainWindow::showFrame(int index) {
  const Frame& frame = session_->currentFrame();
  const auto& options = session_->preprocessOptions();
  depth_view_->setImage(session_->currentDepthImage());
  color_view_->setImage(session_->currentColorImage());
  // Colour the cloud by the models at the shown pose: the inspected results, else the ground truth.
  // The view asks for the labels of the points it draws; the models it refers to live as long as this
  // frame's display (results and sequences that replace them show the frame again).
  PointCloudView::PointLabeller labeller;
  if (view_menu_->segmentsCloud()) {
    const FrameResult* r = shownResult(index);
    const GroundTruthFrame* gt = session_->groundTruthFrame(index);
    const auto& hand = session_->handModel();
    if (hand && (r || (gt && gt->has_theta))) {
      Eigen::Isometry3d W = Eigen::Isometry3d::Identity();
      if (r) W = r->object_pose; else W.matrix() = gt->object_pose;
      labeller = [hand = &*hand, posed = hand->pose(r ? r->theta : gt->theta), object = session_->physicsObject(),
                  W](const DepthPointCloud& shown) { return segmentByModels(shown, hand, &posed, object, W); };
    }
  }
  cloud_view_->setCloud(session_->sharedCurrentCloud(), options.min_depth_m, options.max_depth_m, std::move(labeller));
  showGroundTruth(index);
  timeline_->setCurrentFrame(index);
  statusBar()->showMessage(tr("frame %1 of %2   %3 points   t = %4 s")
                               .arg(index)
                               .arg(session_->frameCount())
                               .arg(session_->currentCloud().size())
                               .arg(frame.timestamp_s, 0, 'f', 3));
}

const FrameResult* MainWindow::shownResult(int index) const {
  if (const FrameResult* tuned = session_->tunedFrame(); tuned && tuned->index == index) return tuned;
  const int mode = session_->inspectedMode();
  return mode >= 0 ? session_->fullResultFrame(static_cast<size_t>(mode), index) : nullptr;
}

void MainWindow::showGroundTruth(int index) {
  showMarkers2d();
  const GroundTruthFrame* gt = session_->groundTruthFrame(index);
  // A shown result draws its own hand, object and tips (showPhysics): tessellate once, not twice.
  if (gt && shownResult(index)) {
    showPhysics(index);
    return;
  }
  if (!gt) {
    cloud_view_->clearOverlays();
    showPhysics(index);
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
  showPhysics(index);
}

void MainWindow::showMarkers2d() {
  const int index = session_->currentFrameIndex();
  ImageMarkerInputs inputs;
  for (size_t k = 0; k < session_->runs().size(); ++k)
    inputs.runs.push_back({session_->runs()[k].summary.mode, session_->resultFrame(k, index)});
  inputs.truth = session_->groundTruthFrame(index);
  inputs.depth_camera = session_->info().cameras.depth;
  inputs.labelling = labeling_->isActive();
  ImageMarkers markers = imageMarkersOf(inputs);
  for (const auto& m : labeling_->markers(index)) markers.colour.push_back(m);
  color_view_->setMarkers(std::move(markers.colour));
  depth_view_->setMarkers(std::move(markers.depth));
}

void MainWindow::saveLayout() const {
  QSettings settings("hoi", "workbench");
  settings.setValue("geometry", saveGeometry());
  settings.setValue("state", saveState());
  QVariantList camera;
  for (double v : cloud_view_->cameraState()) camera << v;
  settings.setValue("camera", camera);
  settings.setValue("layers/cones", cloud_view_->physicsLayers().cones);
}

void MainWindow::restoreLayout() {
  QSettings settings("hoi", "workbench");
  if (settings.contains("geometry")) restoreGeometry(settings.value("geometry").toByteArray());
  if (settings.contains("state")) restoreState(settings.value("state").toByteArray());
  std::vector<double> camera;
  for (const QVariant& v : settings.value("camera").toList()) camera.push_back(v.toDouble());
  if (camera.size() == 9) {
    cloud_view_->setCameraState(camera);
    camera_restored_ = true;
  }
}

void MainWindow::closeEvent(QCloseEvent* event) {
  if (interactive_) saveLayout();
  QMainWindow::closeEvent(event);
}

}  // namespace hoi
