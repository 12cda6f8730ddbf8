#pragma once
// The layers of PointCloudView, after 3D Slicer's displayable managers: each kind of thing the 3D
// view draws owns its VTK pipeline (data, mapper, actor) and adds its props to the view's renderer.
// Private to the view (VTK stays out of point_cloud_view.h).
#include <vtkActor.h>
#include <vtkCallbackCommand.h>
#include <vtkGlyph3D.h>
#include <vtkLookupTable.h>
#include <vtkNew.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkRenderer.h>
#include <vtkScalarBarActor.h>
#include <vtkTextActor.h>

#include <Eigen/Geometry>
#include <array>
#include <functional>
#include <vector>

#include "geometry/triangle_mesh.h"
#include "object/deformation_graph.h"
#include "tracking/depth_preprocessing.h"
#include "tracking/model_segmentation.h"
#include "widgets/physics_overlay.h"

namespace hoi {

// The depth points, thinned evenly over the pixel grid to a budget (display only), coloured by
// segmentation label (hand skin, object blue, the rest dimmed) or else by depth and facing.
class CloudLayer {
 public:
  using Labeller = std::function<std::vector<PointLabel>(const DepthPointCloud& shown)>;
  explicit CloudLayer(vtkRenderer* renderer);
  // budget_points 0: every point.
  void fill(const DepthPointCloud& source, int budget_points, const Labeller& labeller, double near_m, double far_m);
  vtkPoints* points() const { return cloud_->GetPoints(); }
  int pointCount() const { return static_cast<int>(cloud_->GetNumberOfPoints()); }

 private:
  vtkNew<vtkPolyData> cloud_;
  vtkNew<vtkPolyDataMapper> mapper_;
  vtkNew<vtkActor> actor_;
};

// The tracked hand's sphere-mesh surface (skin, translucent). From frame to frame the tessellation
// keeps its triangles, so only the points move.
class HandSurfaceLayer {
 public:
  explicit HandSurfaceLayer(vtkRenderer* renderer);
  void setMesh(const TriangleMesh& mesh, const std::vector<Eigen::Vector3d>& normals);

 private:
  vtkNew<vtkPolyData> surface_;
  vtkNew<vtkPolyDataMapper> mapper_;
  vtkNew<vtkActor> actor_;
};

// The object's model (blue, translucent), filled once per mesh in its own frame and moved by its pose;
// a fused surface above 20000 triangles is drawn simplified on a 5 mm grid. With a deformation
// (object.nonrigid) the mesh is the canonical one: its drawn vertices go through D, coloured by how
// far D moved them (0 blue .. kDisplacementColourMaxMm red, with a scale bar) while coloured().
class ObjectSurfaceLayer {
 public:
  static constexpr double kDisplacementColourMaxMm = 10.0;
  explicit ObjectSurfaceLayer(vtkRenderer* renderer);
  void setMesh(const TriangleMesh& mesh, const Eigen::Isometry3d& pose, const DeformationGraph* deformation);
  // Whether a deformed surface is coloured by displacement (and the scale bar shown).
  void setColoured(bool colour);
  bool coloured() const { return coloured_; }
  // The largest displacement drawn (mm; 0 without a deformation), for tests.
  double largestDisplacementMm() const { return largest_displacement_mm_; }
  vtkLookupTable* displacementColours() const { return colours_; }

 private:
  vtkNew<vtkPolyData> surface_;
  vtkNew<vtkPolyDataMapper> mapper_;
  vtkNew<vtkActor> actor_;
  vtkNew<vtkPoints> canonical_points_;  // the drawn vertices before D
  vtkNew<vtkLookupTable> colours_;
  vtkNew<vtkScalarBarActor> scale_bar_;
  std::array<double, 8> fingerprint_{};  // sizes, first and last vertex of the mesh held
  bool warped_ = false;
  bool coloured_ = true;
  double largest_displacement_mm_ = 0.0;
};

// object.nonrigid: the deformation graph's nodes where D takes them (small spheres coloured as the
// surface's displacement) and its as-rigid-as-possible edges (grey lines), moved by W_rigid.
class DeformationGraphLayer {
 public:
  DeformationGraphLayer(vtkRenderer* renderer, vtkLookupTable* colours);
  // Null or an empty graph hides the layer.
  void setGraph(const DeformationGraph* graph, const Eigen::Isometry3d& pose);
  void setVisible(bool visible);
  bool visible() const { return visible_; }
  int nodeCount() const { return static_cast<int>(nodes_->GetNumberOfPoints()); }
  int edgeCount() const { return static_cast<int>(edges_->GetNumberOfLines()); }

 private:
  vtkNew<vtkPolyData> nodes_;
  vtkNew<vtkGlyph3D> glyphs_;
  vtkNew<vtkActor> nodes_actor_;
  vtkNew<vtkPolyData> edges_;
  vtkNew<vtkActor> edges_actor_;
  bool visible_ = true;
};

// Fingertip markers, thumb..pinky: small spheres in the fingers' colours.
class FingertipLayer {
 public:
  explicit FingertipLayer(vtkRenderer* renderer);
  void setTips(const std::vector<Eigen::Vector3d>& tips);

 private:
  vtkNew<vtkPolyData> tips_;
  vtkNew<vtkGlyph3D> glyphs_;
  vtkNew<vtkActor> actor_;
};

// The physics (physicsGeometry): coloured lines, spheres at arrow heads, and one text label per
// finger, laid out in rows before each render so that neighbouring contacts' labels do not overlap.
class PhysicsLayer {
 public:
  explicit PhysicsLayer(vtkRenderer* renderer);
  ~PhysicsLayer();
  PhysicsLayer(const PhysicsLayer&) = delete;
  PhysicsLayer& operator=(const PhysicsLayer&) = delete;
  void show(const PhysicsGeometry& geometry);
  int lineCount() const { return static_cast<int>(lines_->GetNumberOfLines()); }

 private:
  void layoutLabels();
  vtkRenderer* renderer_;
  vtkNew<vtkPolyData> lines_;
  vtkNew<vtkActor> lines_actor_;
  vtkNew<vtkPolyData> points_;
  vtkNew<vtkGlyph3D> glyphs_;
  vtkNew<vtkActor> points_actor_;
  std::array<vtkNew<vtkTextActor>, 5> labels_;
  std::array<Eigen::Vector3d, 5> label_anchors_;  // world points the labels belong to
  vtkNew<vtkCallbackCommand> label_layout_;
  unsigned long observer_ = 0;
};

}  // namespace hoi
