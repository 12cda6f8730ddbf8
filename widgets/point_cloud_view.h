#pragma once
// VTK 3D view of the current frame's depth point cloud. VTK stays out of this header so that
// including it is cheap.
#include <QWidget>
#include <memory>

#include <array>
#include <vector>

#include "object/triangle_mesh.h"
#include "tracking/depth_preprocessing.h"

namespace hoi {

class PointCloudView : public QWidget {
  Q_OBJECT
 public:
  explicit PointCloudView(QWidget* parent = nullptr);
  ~PointCloudView() override;

  // Replaces the displayed cloud; colours by depth between near_m and far_m.
  void setCloud(const DepthPointCloud& cloud, double near_m, double far_m);
  // Overlays (world = depth-camera frame). An empty mesh hides the layer.
  void setHandSurface(const TriangleMesh& mesh, const std::vector<Eigen::Vector3d>& normals);
  void setObjectSurface(const TriangleMesh& mesh, const Eigen::Isometry3d& pose);
  // Fingertip markers, thumb..pinky, each drawn as a small sphere in its finger's colour.
  void setFingertips(const std::vector<Eigen::Vector3d>& tips);
  void clearOverlays();

  // Camera at the sensor looking along +z (y down), turned by `azimuth_deg` about the cloud.
  void resetCamera(double azimuth_deg = 20.0);
  // The next setCloud() places the camera on that cloud (for a newly opened sequence).
  void resetCameraOnNextCloud();
  // Renders now (instead of at the next paint event).
  void renderNow();
  int displayedPointCount() const;
  QSize sizeHint() const override { return {480, 360}; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hoi
