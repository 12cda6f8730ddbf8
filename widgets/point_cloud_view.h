#pragma once
// VTK 3D view of the current frame: the depth point cloud, the hand and object surfaces, the
// fingertips and the physics, each drawn by its layer (widgets/view_layers.h). VTK stays out of this
// header so that including it is cheap.
#include <QPointF>
#include <QWidget>
#include <memory>

#include <array>
#include <functional>
#include <string>
#include <vector>

#include "geometry/triangle_mesh.h"
#include "tracking/depth_preprocessing.h"
#include "tracking/model_segmentation.h"
#include "widgets/physics_overlay.h"

class QWindow;

namespace hoi {

class DeformationGraph;

// What the 3D view draws of a deformed object (object.nonrigid).
struct DeformationLayers {
  bool graph = true;    // the graph's nodes and edges
  bool colours = true;  // the surface coloured by how far the deformation moved it
};

// Rows for text labels at anchors on screen (display pixels, y up), each label `widths_px` wide and
// centred on its anchor: in order of the anchors' height, a label that would cover one already
// placed moves up a row (row_px) until it covers none. Returns each label's vertical offset (>= 0).
std::vector<double> stackedLabelOffsets(const std::vector<QPointF>& anchors_px, const std::vector<double>& widths_px,
                                        double row_px);
// The x of a centred label `width_px` wide at anchor_x, moved inwards so that the whole label lies in
// a view `view_width_px` wide (4 px margins); a label wider than the view is centred in it.
double labelCentreInView(double anchor_x, double width_px, double view_width_px);

class PointCloudView : public QWidget {
  Q_OBJECT
 public:
  explicit PointCloudView(QWidget* parent = nullptr);
  ~PointCloudView() override;

  // Labels of the points the view is about to draw (one a point, in order): hand points are drawn in
  // skin colour, object points blue and the rest shaded by depth, dimmed. Called for the thinned cloud
  // it draws, so that only shown points are segmented; it may be called again (for the full detail)
  // until the next setCloud(), so it must not refer to anything that dies before.
  using PointLabeller = std::function<std::vector<PointLabel>(const DepthPointCloud& shown)>;
  // Replaces the displayed cloud (kept, not copied, for the redraw in full detail); colours by depth
  // between near_m and far_m, or by `labeller`. A null cloud shows nothing.
  void setCloud(std::shared_ptr<const DepthPointCloud> cloud, double near_m, double far_m, PointLabeller labeller = {});
  // At most this many points are drawn (a checkerboard of the pixel grid, or every k-th pixel of every
  // k-th row, above it; default 40000), and while scrubbing or playing (clouds less than 250 ms apart)
  // at most `while_scrubbing` (default 10000; 0: no reduction) until the frames stop; 0: all.
  void setPointBudget(int max_points, int while_scrubbing = 10000);
  // True while the view is drawn with the scrubbing budget and without anti-aliasing (the full detail
  // follows 250 ms after the last frame); showFullDetail() draws it now (screenshots and exports do).
  bool showsReducedDetail() const;
  void showFullDetail();
  // Overlays (world = depth-camera frame). An empty mesh hides the layer.
  void setHandSurface(const TriangleMesh& mesh, const std::vector<Eigen::Vector3d>& normals);
  // With a deformation (object.nonrigid; may be null) `mesh` is the canonical model: it is drawn
  // through D, W = pose D, coloured by displacement, with the graph's nodes and edges.
  void setObjectSurface(const TriangleMesh& mesh, const Eigen::Isometry3d& pose,
                        const DeformationGraph* deformation = nullptr);
  void setDeformationLayers(const DeformationLayers& layers);
  DeformationLayers deformationLayers() const;  // as the layers hold them
  // The deformation graph's nodes and edges drawn, and the surface's largest displacement (mm; 0
  // for a rigid object), for tests.
  int deformationNodeCount() const;
  int deformationEdgeCount() const;
  double shownDeformationMm() const;
  // Fingertip markers, thumb..pinky, each drawn as a small sphere in its finger's colour.
  void setFingertips(const std::vector<Eigen::Vector3d>& tips);
  void clearOverlays();
  // The physics of the shown frame: friction cones (four edges and a rim, radius mu x height), force
  // arrows scaled by magnitude and coloured by their margin to the cone boundary (green inside, red
  // on it), distance segments before (grey) and after (white) with their values, normal force and
  // confidence labels, the centre of mass with gravity (yellow) and the residual force (magenta) and
  // torque (cyan). An overlay without contacts hides the layer.
  void setPhysicsOverlay(const PhysicsOverlay& overlay);
  void setPhysicsLayers(const PhysicsLayers& layers);
  const PhysicsLayers& physicsLayers() const;
  const PhysicsOverlay& physicsOverlay() const;
  // Metres of arrow per newton.
  void setForceScale(double metres_per_newton);
  // The finger whose contact is drawn nearest to widget position `at` (within 20 px), or -1.
  int pickContact(const QPoint& at) const;
  // Where a world point is drawn, in widget coordinates.
  QPointF projectToWidget(const Eigen::Vector3d& world) const;
  // The native window the view draws into (it receives the mouse events).
  QWindow* viewWindow() const;
  // Number of line cells of the physics layer (for tests).
  int physicsLineCount() const;

 signals:
  void contactPicked(int finger);

 protected:
  bool eventFilter(QObject* watched, QEvent* event) override;

 public:

  // Camera at the sensor looking along +z (y down), turned by `azimuth_deg` about the cloud.
  void resetCamera(double azimuth_deg = 20.0);
  // Orbit centre at `point`, the camera `distance_m` from it on the sensor's side, turned by azimuth.
  void focusOn(const Eigen::Vector3d& point, double distance_m = 0.25, double azimuth_deg = 25.0);
  // The 3D camera as 9 numbers (position, focal point, view up), to persist it; setCameraState
  // ignores a list of another length.
  std::vector<double> cameraState() const;
  void setCameraState(const std::vector<double>& state);
  // The 3D view alone as an image.
  QImage renderToImage();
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
