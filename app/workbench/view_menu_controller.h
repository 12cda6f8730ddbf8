#pragma once
// The View menu beyond images out (ExportController): how the cloud is coloured, the 3D camera, the
// panels' docks, the 3D layers of the physics (PhysicsLayers, per finger) and which loaded run the
// 3D view and the inspector show.
#include <QObject>
#include <functional>
#include <vector>

class QDockWidget;
class QMenu;

namespace hoi {

class PointCloudView;
class Session;

class ViewMenuController : public QObject {
  Q_OBJECT
 public:
  ViewMenuController(Session* session, PointCloudView* cloud_view, QObject* parent);
  // Adds the entries to `view`; `focus_on_hand` points the 3D camera at the hand shown.
  void fillMenu(QMenu* view, const std::vector<QDockWidget*>& docks, std::function<void()> focus_on_hand);
  // Whether the cloud is coloured by the segmentation of the models at the shown pose.
  bool segmentsCloud() const { return segment_cloud_; }

 signals:
  void cloudColouringChanged();

 private:
  void fillLayerMenu(QMenu* view);
  void fillInspectModeMenu(QMenu* view);

  Session* session_;
  PointCloudView* cloud_view_;
  bool segment_cloud_ = true;
};

}  // namespace hoi
