#pragma once
// The object's motion field W(x) of the paper (Sec. 3): the static model in its canonical space,
// moved by a rigid transformation composed with a local non-rigid deformation, after DynamicFusion
// (Newcombe et al. 2015). The deformation is an embedded deformation graph (Sumner et al. 2007):
// nodes g_j sampled on the canonical surface, each with a rotation R_j and a translation t_j,
//   D(x) = x + sum_j w_j(x) [R_j (x - g_j) + g_j + t_j - x],   W(x) = W_rigid D(x),
// blended linearly over the node_neighbours nearest nodes with w_j ~ exp(-|x - g_j|^2 / (2 s^2)),
// s = node_spacing_m. docs/method.md, "Non-rigid objects", states the solve term by term:
//   E = w_data E_data + w_rigid E_rigid + w_pen E_pen + w_rest E_rest
//  E_data   point-to-plane: the warped camera-facing model samples against their nearest object
//           points of the frame, along the warped normal (m, Huber), plus a weaker point-to-point
//           part that holds the surface where the planes leave it free to slide along itself;
//  E_rigid  as-rigid-as-possible: node j's transform moves each graph neighbour k where k's own
//           transform moves it (m);
//  E_pen    the warped samples may not enter the hand's spheres (m);
//  E_rest   each node's transform against the identity (m): W_rigid carries the rigid motion, and
//           nodes no data holds drift back to rest instead of away.
// Each term is normalised by its count, as the hand ICP's are. Gauss-Newton with Levenberg
// damping on analytic Jacobians; the normal equations are block-sparse (6 unknowns a node) and
// solved by conjugate gradients preconditioned with their 6x6 diagonal blocks.
#include <array>
#include <string>
#include <vector>
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "geometry/triangle_mesh.h"

namespace hoi {

class StateWriter;
class StateReader;

struct NonRigidOptions {
  bool nonrigid = false;               // off: the object is rigid (W = W_rigid), as before
  double node_spacing_m = 0.012;       // graph nodes on the canonical surface this far apart (and s)
  int node_neighbours = 4;             // nodes that blend a point's warp
  int graph_neighbours = 6;            // edges of E_rigid per node
  int max_iterations = 5;
  int cg_iterations = 10;              // preconditioned conjugate gradient steps of one Gauss-Newton step
  int max_points = 1500;               // model samples used, spread evenly over the surface
  double data_weight = 1.0;
  double huber_m = 0.002;
  double point_to_point_weight = 0.1;  // of the data term's point-to-point part, relative to point-to-plane
  double max_correspondence_m = 0.01;  // a sample without an object point this near has no data
  double min_facing_cosine = 0.34;     // samples facing the camera less (beyond 70 degrees) have none
  double rigidity_weight = 1.0;
  double rest_weight = 0.1;           // E_rest: a node's transform against none (per node)
  double penetration_weight = 1.0;
  double damping = 1e-4;               // Levenberg lambda, relative to the diagonal (plus its mean)
  // While the model is fused, its surface is extracted and the graph grown onto it every this many
  // frames (extraction costs tens of milliseconds); the model's new parts are rigid until then.
  int graph_grow_frames = 10;
  static constexpr const char* kParameterStage = "object";  // its parameters are object.*
  template <class Self, class Fields> static void describe(Self& self, Fields& f) {
    f.flag("nonrigid", self.nonrigid, "Stage I: track the object with a deformation graph on top of its rigid motion");
    f.real("node_spacing_m", self.node_spacing_m, 0.002, 0.2, "Stage I: deformation graph node spacing on the canonical surface (m)");
    f.integer("node_neighbours", self.node_neighbours, 1, 8, "Stage I: graph nodes that blend a point's deformation");
    f.integer("graph_neighbours", self.graph_neighbours, 1, 16, "Stage I: neighbours of a node in the as-rigid-as-possible term");
    f.integer("nonrigid_iterations", self.max_iterations, 0, 100, "Stage I: Gauss-Newton iterations of the deformation solve");
    f.integer("nonrigid_cg_iterations", self.cg_iterations, 1, 10000,
              "Stage I: conjugate gradient steps of one Gauss-Newton step of the deformation solve");
    f.integer("nonrigid_points", self.max_points, 10, 1000000, "Stage I: model samples the deformation solve uses");
    f.real("nonrigid_data_weight", self.data_weight, 0.0, 1e6, "Stage I: weight of the deformation's point-to-plane term");
    f.real("nonrigid_huber_m", self.huber_m, 1e-5, 0.1, "Stage I: robust scale of the deformation's data term (m)");
    f.real("nonrigid_point_to_point_weight", self.point_to_point_weight, 0.0, 1e6,
           "Stage I: weight of the deformation's point-to-point data, relative to point-to-plane (holds sliding)");
    f.real("nonrigid_max_correspondence_m", self.max_correspondence_m, 1e-4, 0.2,
           "Stage I: a model sample farther than this from every object point has no data (m)");
    f.real("nonrigid_min_facing_cosine", self.min_facing_cosine, -1.0, 1.0,
           "Stage I: model samples whose normal faces the camera less than this cosine take no data");
    f.real("rigidity_weight", self.rigidity_weight, 0.0, 1e8, "Stage I: weight of the deformation's as-rigid-as-possible term");
    f.real("rest_weight", self.rest_weight, 0.0, 1e8,
           "Stage I: weight of the deformation's pull towards none, where no data holds it");
    f.real("nonrigid_penetration_weight", self.penetration_weight, 0.0, 1e8,
           "Stage I: weight of the hand's non-penetration in the deformation solve");
    f.real("nonrigid_damping", self.damping, 1e-9, 1e6, "Stage I: Levenberg damping of the deformation solve, relative to the diagonal");
    f.integer("graph_grow_frames", self.graph_grow_frames, 1, 100000,
              "Stage I: while fusing, the deformation graph grows onto the extracted surface every this many frames");
  }
  void validate() const;  // throws InputError naming "object.<field>"
};

struct DeformationNode {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // g_j, canonical (m)
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  // R_j
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();   // t_j (m)
  std::vector<int> neighbours;                             // graph edges (E_rigid)
};

// The nodes that blend one point's deformation and their normalised weights.
struct NodeBlend {
  static constexpr int kMaxNodes = 8;
  int count = 0;
  std::array<int, kMaxNodes> node{};
  std::array<double, kMaxNodes> weight{};
};

// Points bucketed in a dense grid of cells over their bounding box: visitNear(x) visits every point
// in the 27 cells around x, which holds all within one cell size of it. A cloud too wide for some
// 2M cells gets larger cells (the visit still holds all within the size asked for).
class CellIndex {
 public:
  void build(const std::vector<Eigen::Vector3d>& points, double cell_m);
  template <class Visit>
  void visitNear(const Eigen::Vector3d& x, Visit visit) const {
    if (members_.empty()) return;
    const Eigen::Vector3i c = cellOf(x);
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const Eigen::Vector3i n = c + Eigen::Vector3i(dx, dy, dz);
          if ((n.array() < 0).any() || (n.array() >= size_.array()).any()) continue;
          const int cell = n.x() + size_.x() * (n.y() + size_.y() * n.z());
          for (int m = start_[cell]; m < start_[cell + 1]; ++m) visit(members_[m]);
        }
  }

 private:
  Eigen::Vector3i cellOf(const Eigen::Vector3d& x) const {
    // Clamped to one cell beyond the grid on each side, so that far points visit nothing.
    const Eigen::Vector3d c = ((x - origin_) / cell_).array().floor().max(-2.0).min((size_.cast<double>().array() + 1.0));
    return c.cast<int>();
  }
  double cell_ = 1.0;
  Eigen::Vector3d origin_ = Eigen::Vector3d::Zero();
  Eigen::Vector3i size_ = Eigen::Vector3i::Zero();
  std::vector<int> start_, members_;
};

// One frame's deformation as a results file carries it (docs/formats.md, "object_deformation"):
// the nodes' canonical positions g_j and transforms (R_j, t_j) and what blends them. The graph's
// edges and index are not part of it: DeformationGraph(snapshot) rebuilds them.
struct DeformationSnapshot {
  double node_spacing_m = 0.012;
  int node_neighbours = 4;
  int graph_neighbours = 6;
  std::vector<DeformationNode> nodes;  // neighbours left empty
  // The options the blend and the edges take from it, validated: throws InputError naming `where`
  // for a spacing or a neighbour count out of range.
  NonRigidOptions blendOptions(const std::string& where) const;
};

class DeformationGraph {
 public:
  DeformationGraph() = default;
  // The graph of a snapshot, its edges rebuilt from the node positions. Throws InputError naming
  // `where` for a spacing or neighbour count out of range, or a node that is not finite or whose
  // rotation is not one.
  DeformationGraph(const DeformationSnapshot& snapshot, const std::string& where);
  // Nodes on `surface_points` (canonical): greedily, each point farther than the spacing from every
  // node so far becomes one; identity transforms. Validates the options.
  DeformationGraph(const std::vector<Eigen::Vector3d>& surface_points, const NonRigidOptions& options);

  // The model grew: points farther than the spacing from every node become nodes, each starting
  // with the blended deformation of the nodes around it. Returns how many were added.
  int extend(const std::vector<Eigen::Vector3d>& surface_points);

  bool empty() const { return nodes_.empty(); }
  int nodeCount() const { return static_cast<int>(nodes_.size()); }
  const std::vector<DeformationNode>& nodes() const { return nodes_; }
  std::vector<DeformationNode>& mutableNodes() { return nodes_; }
  const NonRigidOptions& options() const { return options_; }
  DeformationSnapshot snapshot() const;

  // The weights of the nearest nodes within two spacings. Normalised to one where their sum is at
  // least exp(-1/2) (a node one spacing away); farther from the graph the sum falls below one, so
  // the deformation fades continuously to none (empty space around the object stays rigid).
  NodeBlend blend(const Eigen::Vector3d& x) const;
  Eigen::Vector3d warp(const Eigen::Vector3d& x) const;  // D(x), canonical
  Eigen::Vector3d warp(const Eigen::Vector3d& x, const NodeBlend& blend) const;
  Eigen::Vector3d warpNormal(const Eigen::Vector3d& n, const NodeBlend& blend) const;  // unit
  std::vector<NodeBlend> blends(const std::vector<Eigen::Vector3d>& points) const;
  // Every vertex through D (the faces are kept): the deformed model, still canonical. With the
  // vertices' blends (blends(mesh.vertices), valid until the graph grows) it skips their search.
  TriangleMesh warpMesh(const TriangleMesh& mesh) const;
  TriangleMesh warpMesh(const TriangleMesh& mesh, const std::vector<NodeBlend>& vertex_blends) const;
  // D(y) - D_before(y): how the surface at y moved between a graph state `before` (its nodes, from
  // nodes() at that time) and now. Nodes added since count as unmoved.
  Eigen::Vector3d motionSince(const std::vector<DeformationNode>& before, const Eigen::Vector3d& y) const;
  // |D(x) - x| at the nodes, the largest (m).
  double maxNodeDisplacementM() const;
  void resetDeformation();  // identity transforms, the nodes kept
  // The rigid motion T that best maps the nodes onto where D takes them (least squares), taken out
  // of D: afterwards D(x) = T^-1 D_before(x), so that W_rigid T D is the same motion field and D
  // holds only what bends. Returns T (canonical frame).
  Eigen::Isometry3d removeRigidPart();

  void saveState(StateWriter& out) const;
  void restoreState(StateReader& in);  // throws InputError for a corrupt state

 private:
  void addNode(const Eigen::Vector3d& position);
  void rebuildIndex();
  void connect();

  NonRigidOptions options_;
  std::vector<DeformationNode> nodes_;
  CellIndex index_;  // the nodes in cells of two spacings (the reach of a blend)
};

struct HandSphereObstacle {
  Eigen::Vector3d centre_camera = Eigen::Vector3d::Zero();  // m
  double radius_m = 0.0;
};

struct NonRigidInput {
  std::vector<Eigen::Vector3d> model_points;   // canonical surface samples
  std::vector<Eigen::Vector3d> model_normals;  // their outward normals
  std::vector<Eigen::Vector3f> live_points;    // the frame's object points, camera frame
  Eigen::Isometry3d camera_from_object = Eigen::Isometry3d::Identity();  // W_rigid
  std::vector<HandSphereObstacle> hand_spheres;  // E_pen (may be empty)
  // The model points' blends in the graph (DeformationGraph::blends), kept by a caller that solves
  // frame after frame on the same samples; empty: searched here.
  std::vector<NodeBlend> model_blends;
};

struct NonRigidResult {
  int iterations = 0;
  int correspondences = 0;   // samples with data in the last iteration
  int penetrating = 0;       // samples inside a hand sphere in the last iteration
  double energy_before = 0.0;
  double energy_after = 0.0;
  double data_rms_mm = 0.0;  // of the point-to-plane residuals after the solve
  double max_node_displacement_mm = 0.0;
};

// Updates the graph's node transforms (the previous frame's deformation is the start).
NonRigidResult solveDeformation(DeformationGraph& graph, const NonRigidInput& input, const NonRigidOptions& options);

// Up to `count` samples of `mesh`'s vertices, spread evenly, with their normals.
void sampleMeshVertices(const TriangleMesh& mesh, int count, std::vector<Eigen::Vector3d>* points,
                        std::vector<Eigen::Vector3d>* normals);

}  // namespace hoi
