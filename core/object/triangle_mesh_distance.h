#pragma once
// Exact point-to-mesh distance for object meshes of thousands to hundreds of thousands of faces:
// a bounding-volume hierarchy (axis-aligned boxes) over the faces finds the nearest one in
// O(log faces); the sign comes from the angle-weighted pseudo-normal of the nearest feature (face,
// edge or vertex; Baerentzen and Aanaes, "Signed distance computation using the angle weighted
// pseudonormal", 2005), which is exact for a closed, consistently wound mesh that does not cross
// itself. A mesh that is not (an open edge, an edge of three faces, a flipped face, or parts whose
// bounding boxes overlap, as in a union of primitives appended together) keeps the robust sign of
// the generalised winding number, summed over all faces (O(faces) a query).
#include <Eigen/Core>
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "geometry/triangle_mesh.h"

namespace hoi {

// Which part of a triangle (a, b, c) holds the point nearest a query.
enum class TriangleFeature { kVertexA, kVertexB, kVertexC, kEdgeAB, kEdgeBC, kEdgeCA, kInterior };

struct TrianglePoint {
  Eigen::Vector3d point;
  TriangleFeature feature;
};
// The point of triangle (a, b, c) nearest p (Ericson, Real-Time Collision Detection 5.1.5).
TrianglePoint closestPointOnTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                     const Eigen::Vector3d& c);

// True when every edge joins exactly two faces that traverse it in opposite directions and the
// mesh's connected parts have disjoint bounding boxes: the meshes whose sign the pseudo-normals give.
// The mesh must be valid (TriangleMesh::validate).
bool hasClosedConsistentSurface(const TriangleMesh& mesh);

class TriangleMeshDistance {
 public:
  // Copies what it needs of the mesh; throws InputError naming `source` for an invalid mesh.
  // closed_surface: hasClosedConsistentSurface(mesh) when the caller has checked it already (the
  // check is a third of the build's time), else it is checked here.
  TriangleMeshDistance(const TriangleMesh& mesh, const std::string& source,
                       std::optional<bool> closed_surface = std::nullopt);

  struct Nearest {
    Eigen::Vector3d point = Eigen::Vector3d::Zero();  // on the surface
    double distance = 0.0;                             // unsigned, metres
    int face = -1;
    TriangleFeature feature = TriangleFeature::kInterior;  // of that face
  };
  // For a p that is not finite: face -1 and an infinite distance.
  Nearest nearest(const Eigen::Vector3d& p) const;
  // Negative inside; infinite for a p that is not finite.
  double signedDistance(const Eigen::Vector3d& p) const;
  // hasClosedConsistentSurface: the sign is the pseudo-normal's, else the winding number's.
  bool signFromPseudoNormals() const { return pseudo_normal_sign_; }
  // The generalised winding number of p (1 inside a closed outward mesh, 0 outside), O(faces).
  double windingNumber(const Eigen::Vector3d& p) const;

 private:
  struct Node {
    Eigen::Vector3d lo, hi;
    int first = 0, count = 0;  // a leaf: faces order_[first, first + count)
    int left = -1, right = -1;  // an inner node: children
  };
  int build(int first, int count, const std::vector<Eigen::Vector3d>& centroids);

  std::vector<Eigen::Vector3d> vertices_;
  std::vector<std::array<int, 3>> faces_;
  std::vector<int> order_;  // face indices, grouped by leaf
  std::vector<Node> nodes_;
  bool pseudo_normal_sign_ = false;
  // Pseudo-normals (unnormalised sums are enough for a sign).
  std::vector<Eigen::Vector3d> face_normals_;
  std::vector<std::array<int, 3>> face_edges_;  // edges ab, bc, ca of each face
  std::vector<Eigen::Vector3d> edge_normals_;
  std::vector<Eigen::Vector3d> vertex_normals_;
};

}  // namespace hoi
