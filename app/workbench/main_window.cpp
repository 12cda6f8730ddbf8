#include "workbench/main_window.h"

#include <QAction>
#include <QActionGroup>
#include <QDockWidget>
#include <QCloseEvent>
#include <QSettings>
#include <QTextBrowser>
#include <QToolBar>
#include <QApplication>
#include <QFileDialog>
#include <QMenuBar>
#include <QAbstractSpinBox>
#include <QKeyEvent>
#include <QLineEdit>
#include <QSplitter>
#include <QStatusBar>
#include <QVBoxLayout>
#include <algorithm>

#include "eval/coco_keypoints.h"
#include "eval/frame_events.h"
#include "eval/metric_plots.h"
#include "hand/hand_mesh.h"
#include "base/json_io.h"
#include <nlohmann/json.hpp>
#include "widgets/evaluation_panel.h"
#include "widgets/image_conversion.h"
#include "widgets/image_view.h"
#include "widgets/inspector_text.h"
#include "widgets/labeling_controller.h"
#include "widgets/point_cloud_view.h"
#include "widgets/session.h"
#include "widgets/timeline_widget.h"
#include "widgets/plots_panel.h"
#include "widgets/finger_palette.h"
#include "widgets/tuning_panel.h"
#include "workbench/capture_controller.h"
#include "workbench/error_reporter.h"
#include "workbench/export_controller.h"
#include "workbench/file_controller.h"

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
  buildMenus();
  buildLabelMenu();
  QMenu* view_menu = menuBar()->findChild<QMenu*>("view_menu");
  view_menu->addAction(evaluation_dock->toggleViewAction());
  view_menu->addAction(inspector_dock->toggleViewAction());
  view_menu->addAction(tuning_dock->toggleViewAction());
  view_menu->addAction(plots_dock->toggleViewAction());
  buildLayerMenu(view_menu);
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
  connect(labeling_, &LabelingController::selectedTipChanged, this, [this](int tip) {
    for (int t = 0; t < static_cast<int>(tip_actions_.size()); ++t) tip_actions_[t]->setChecked(t == tip);
    showMarkers2d();
  });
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

void MainWindow::buildMenus() {
  QMenu* file = menuBar()->addMenu(tr("&File"));
  files_->fillFileMenu(file);
  QMenu* capture = menuBar()->addMenu(tr("&Capture"));
  capture_->fillMenu(capture);
  QMenu* view = menuBar()->addMenu(tr("&View"));
  view->setObjectName("view_menu");
  exporter_->fillMenu(view, [this] { return timeline_->currentFrame(); });
  QAction* segment = view->addAction(tr("Colour the cloud by segmentation"), this, [this](bool on) {
    segment_cloud_ = on;
    if (session_->hasSequence()) showFrame(session_->currentFrameIndex());
  });
  segment->setCheckable(true);
  segment->setChecked(true);
  view->addAction(tr("Focus 3D on the hand"), this, [this] {
    focus3dOnHand();
    cloud_view_->renderNow();
  });
  view->addAction(tr("Reset 3D camera"), this, [this] {
    cloud_view_->resetCamera();
    cloud_view_->renderNow();
  });
}

void MainWindow::buildLabelMenu() {
  QMenu* labels = menuBar()->addMenu(tr("&Labels"));
  labeling_action_ = labels->addAction(tr("&Labelling mode"), this, [this](bool on) { setLabelingMode(on); });
  labeling_action_->setCheckable(true);
  labeling_action_->setShortcut(QKeySequence(Qt::CTRL + Qt::Key_L));
  labels->addAction(tr("&Undo"), this, [this] { labeling_->undo(); }, QKeySequence::Undo);
  labels->addAction(tr("&Redo"), this, [this] { labeling_->redo(); }, QKeySequence(Qt::CTRL + Qt::SHIFT + Qt::Key_Z));
  labels->addSeparator();
  // Single keys work in labelling mode (the text after a tab is only shown as the hint).
  labels->addAction(tr("Copy previous frame\tC"), this, [this] { labeling_->copyPreviousFrame(); });
  labels->addAction(tr("Interpolate between keyframes\tI"), this, [this] { labeling_->interpolateHere(); });
  labels->addAction(tr("Toggle occluded\tO"), this, [this] { labeling_->toggleOccluded(); });
  labels->addAction(tr("Delete fingertip\tDel"), this, [this] { labeling_->removeSelected(); });
  labels->addAction(tr("Next unlabelled frame\tU"), this, [this] { labeling_->goToNextUnlabelledFrame(); });
  labels->addAction(tr("Zoom on the hand\tF"), this, [this] { focusColourViewOnHand(); });
  labels->addSeparator();
  files_->fillLabelFileActions(labels);

  auto* tips = addToolBar(tr("Fingertip"));
  tips->setObjectName("fingertip_toolbar");
  auto* group = new QActionGroup(this);
  for (int t = 0; t < kFingerCount; ++t) {
    QAction* action = tips->addAction(QString("%1 %2").arg(t + 1).arg(QString::fromStdString(fingerNames()[t])));
    action->setCheckable(true);
    action->setChecked(t == 0);
    group->addAction(action);
    connect(action, &QAction::triggered, this, [this, t] { labeling_->selectTip(t); });
    tip_actions_.push_back(action);
  }
  tips->setEnabled(false);
}

void MainWindow::buildLayerMenu(QMenu* view) {
  QMenu* layers = view->addMenu(tr("3D &layers"));
  layers->setObjectName("layers_menu");
  const auto toggle = [&](const QString& name, const QString& object_name, bool PhysicsLayers::*field) {
    QAction* action = layers->addAction(name);
    action->setObjectName(object_name);
    action->setCheckable(true);
    action->setChecked(cloud_view_->physicsLayers().*field);
    connect(action, &QAction::toggled, this, [this, field](bool on) {
      PhysicsLayers l = cloud_view_->physicsLayers();
      l.*field = on;
      cloud_view_->setPhysicsLayers(l);
      cloud_view_->renderNow();
    });
  };
  toggle(tr("Friction cones"), "layer_cones", &PhysicsLayers::cones);
  toggle(tr("Contact forces"), "layer_forces", &PhysicsLayers::forces);
  toggle(tr("Distances before / after"), "layer_distances", &PhysicsLayers::distances);
  toggle(tr("Labels (F_N, d, confidence)"), "layer_labels", &PhysicsLayers::labels);
  toggle(tr("Centre of mass, gravity, residuals"), "layer_dynamics", &PhysicsLayers::dynamics);
  toggle(tr("Ghost of the previous frames' forces"), "layer_ghost", &PhysicsLayers::ghost);
  layers->addSeparator();
  for (int f = 0; f < kFingerCount; ++f) {
    QAction* action = layers->addAction(QString::fromStdString(fingerNames()[f]));
    action->setObjectName(QString("layer_finger_%1").arg(f));
    action->setCheckable(true);
    action->setChecked(true);
    connect(action, &QAction::toggled, this, [this, f](bool on) {
      PhysicsLayers l = cloud_view_->physicsLayers();
      l.fingers[f] = on;
      cloud_view_->setPhysicsLayers(l);
      cloud_view_->renderNow();
    });
  }
  QMenu* modes = view->addMenu(tr("&Inspect mode"));
  connect(modes, &QMenu::aboutToShow, this, [this, modes] {
    modes->clear();
    for (size_t k = 0; k < session_->runs().size(); ++k) {
      QAction* a = modes->addAction(QString::fromStdString(session_->runs()[k].summary.mode));
      a->setCheckable(true);
      a->setChecked(static_cast<int>(k) == session_->inspectedMode());
      connect(a, &QAction::triggered, this, [this, k] { session_->setInspectedMode(static_cast<int>(k)); });
    }
  });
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
  if (!session_->shownObjectMesh().empty()) cloud_view_->setObjectSurface(session_->shownObjectMesh(), r->object_pose);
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

void MainWindow::setLabelingMode(bool on) {
  if (on && !session_->canLabel()) {
    errors_.report(tr("Labelling"), tr("Labels are placed on colour images: open a sequence with a colour stream first."));
    on = false;
  }
  labeling_->setActive(on);
  labeling_action_->setChecked(on);
  depth_view_->setVisible(!on);  // the colour image gets the room while labelling
  if (auto* splitter = findChild<QSplitter*>("view_splitter"))
    splitter->setSizes(on ? QList<int>{0, 760, 520} : QList<int>{400, 400, 480});
  findChild<QToolBar*>("fingertip_toolbar")->setEnabled(on);
  if (on) {
    color_view_->setFocus();
    statusBar()->showMessage(tr("Labelling: click places %1; drag moves, arrows nudge, 1-5 select, O occluded, "
                                "Del delete, C copy, I interpolate, A/D frames, U next unlabelled, F zoom on the hand, "
                                "wheel zoom, right-drag pan")
                                 .arg(QString::fromStdString(fingerNames()[labeling_->selectedTip()])));
  }
  showMarkers2d();
}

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
  if (segment_cloud_) {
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
  std::vector<ImageView::Marker> color_markers, depth_markers;
  const bool labelling = labeling_->isActive();
  // Fingertips of each loaded mode: small, in the mode's plot colour.
  for (size_t k = 0; k < session_->runs().size(); ++k) {
    const ResultFrameSummary* r = session_->resultFrame(k, index);
    if (!r) continue;
    const auto c = seriesColour(k);
    for (int f = 0; f < kFingerCount; ++f) {
      ImageView::Marker m;
      m.pixel = QPointF(r->tips_px[f].x(), r->tips_px[f].y());
      m.colour = QColor(c[0], c[1], c[2]);
      m.radius = 3.0;
      if (f == 0) m.label = QString::fromStdString(session_->runs()[k].summary.mode);
      color_markers.push_back(m);
      const Eigen::Vector2d d = session_->info().cameras.depth.project(r->tips_m[f]);
      depth_markers.push_back({QPointF(d.x(), d.y()), m.colour, QString(), false, -1, Qt::SolidLine, false, 2.5});
    }
  }
  if (const GroundTruthFrame* gt = session_->groundTruthFrame(index)) {
    const SequenceInfo& info = session_->info();
    for (int f = 0; f < kFingerCount; ++f) {
      ImageView::Marker m;
      m.pixel = QPointF(gt->tips_px[f].x(), gt->tips_px[f].y());
      m.colour = fingerColour(f);
      m.hollow = !gt->tips_visible[f];
      m.label = labelling ? QString() : QString::fromStdString(fingerNames()[f]);
      m.radius = labelling ? 2.5 : 4.0;  // dimmed behind the labels while labelling
      color_markers.push_back(m);
      const Eigen::Vector2d d = info.cameras.depth.project(gt->tips_m[f]);
      depth_markers.push_back({QPointF(d.x(), d.y()), fingerColour(f), QString(), !gt->tips_visible[f]});
    }
  }
  for (const auto& m : labeling_->markers(index)) color_markers.push_back(m);
  color_view_->setMarkers(color_markers);
  depth_view_->setMarkers(depth_markers);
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
