#include "workbench/view_menu_controller.h"

#include <QAction>
#include <QDockWidget>
#include <QMenu>

#include "hand/hand_model.h"
#include "widgets/point_cloud_view.h"
#include "widgets/session.h"

namespace hoi {

ViewMenuController::ViewMenuController(Session* session, PointCloudView* cloud_view, QObject* parent)
    : QObject(parent), session_(session), cloud_view_(cloud_view) {}

void ViewMenuController::fillMenu(QMenu* view, const std::vector<QDockWidget*>& docks,
                                  std::function<void()> focus_on_hand) {
  QAction* segment = view->addAction(tr("Colour the cloud by segmentation"), this, [this](bool on) {
    segment_cloud_ = on;
    emit cloudColouringChanged();
  });
  segment->setCheckable(true);
  segment->setChecked(segment_cloud_);
  view->addAction(tr("Focus 3D on the hand"), this, [this, focus = std::move(focus_on_hand)] {
    focus();
    cloud_view_->renderNow();
  });
  view->addAction(tr("Reset 3D camera"), this, [this] {
    cloud_view_->resetCamera();
    cloud_view_->renderNow();
  });
  for (QDockWidget* dock : docks) view->addAction(dock->toggleViewAction());
  fillLayerMenu(view);
  fillInspectModeMenu(view);
}

void ViewMenuController::fillLayerMenu(QMenu* view) {
  QMenu* layers = view->addMenu(tr("3D &layers"));
  layers->setObjectName("layers_menu");
  // Each entry switches one part of the physics overlay; `set` edits it in a copy of the layers.
  const auto add = [&](const QString& name, const QString& object_name, bool checked,
                       std::function<void(PhysicsLayers&, bool)> set) {
    QAction* action = layers->addAction(name);
    action->setObjectName(object_name);
    action->setCheckable(true);
    action->setChecked(checked);
    connect(action, &QAction::toggled, this, [this, set = std::move(set)](bool on) {
      PhysicsLayers l = cloud_view_->physicsLayers();
      set(l, on);
      cloud_view_->setPhysicsLayers(l);
      cloud_view_->renderNow();
    });
  };
  const auto toggle = [&](const QString& name, const QString& object_name, bool PhysicsLayers::*field) {
    add(name, object_name, cloud_view_->physicsLayers().*field, [field](PhysicsLayers& l, bool on) { l.*field = on; });
  };
  toggle(tr("Friction cones"), "layer_cones", &PhysicsLayers::cones);
  toggle(tr("Contact forces"), "layer_forces", &PhysicsLayers::forces);
  toggle(tr("Distances before / after"), "layer_distances", &PhysicsLayers::distances);
  toggle(tr("Labels (F_N, d, confidence)"), "layer_labels", &PhysicsLayers::labels);
  toggle(tr("Centre of mass, gravity, residuals"), "layer_dynamics", &PhysicsLayers::dynamics);
  toggle(tr("Ghost of the previous frames' forces"), "layer_ghost", &PhysicsLayers::ghost);
  layers->addSeparator();
  // object.nonrigid: what is drawn of the object's deformation.
  const auto deformation_toggle = [&](const QString& name, const QString& object_name, bool DeformationLayers::*field) {
    QAction* action = layers->addAction(name);
    action->setObjectName(object_name);
    action->setCheckable(true);
    action->setChecked(cloud_view_->deformationLayers().*field);
    connect(action, &QAction::toggled, this, [this, field](bool on) {
      DeformationLayers l = cloud_view_->deformationLayers();
      l.*field = on;
      cloud_view_->setDeformationLayers(l);
      cloud_view_->renderNow();
    });
  };
  deformation_toggle(tr("Deformation graph"), "layer_deformation_graph", &DeformationLayers::graph);
  deformation_toggle(tr("Object coloured by its deformation"), "layer_deformation_colours", &DeformationLayers::colours);
  layers->addSeparator();
  for (int f = 0; f < kFingerCount; ++f)
    add(QString::fromStdString(fingerNames()[f]), QString("layer_finger_%1").arg(f), true,
        [f](PhysicsLayers& l, bool on) { l.fingers[f] = on; });
}

void ViewMenuController::fillInspectModeMenu(QMenu* view) {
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

}  // namespace hoi
