#pragma once
// Rigid object models in their canonical frame (metres): signed distance, closest point and normal
// queries, a triangle mesh for rendering and mass properties, and surface sampling.
#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "geometry/triangle_mesh.h"

namespace hoi {

struct DistanceQuery {
  enum Kind { kExact, kNearestVertex, kGrid } kind = kExact;
  double grid_spacing_m = 0.0;  // kGrid: the grid's node spacing and how far it reaches beyond the mesh
  double grid_margin_m = 0.0;
};
// "exact", "nearest_vertex", "grid" (results files).
const char* distanceQueryName(DistanceQuery::Kind kind);

class ObjectShape {
 public:
  virtual ~ObjectShape() = default;
  virtual std::string name() const = 0;
  // Signed distance in metres, negative inside.
  virtual double signedDistance(const Eigen::Vector3d& p) const = 0;
  // A closed triangle mesh of the surface (for rendering, sampling and Eq. 4).
  virtual const TriangleMesh& mesh() const = 0;
  // How signedDistance is answered: exactly, by the fused model's nearest vertex
  // (object/fused_object_shape.h), or from a grid sampled from it (object/distance_grid.h). Results
  // files record it, so that a run's frames are re-solved against the same distance.
  virtual DistanceQuery distanceQuery() const { return {}; }
  bool distanceIsExact() const { return distanceQuery().kind == DistanceQuery::kExact; }

  // Outward unit normal: the normalised gradient of the distance (central differences).
  Eigen::Vector3d normal(const Eigen::Vector3d& p) const;
  // The surface point nearest p: p - d(p) n(p).
  Eigen::Vector3d closestPoint(const Eigen::Vector3d& p) const;
  // `count` points on the surface, area-uniform, from a seeded generator.
  std::vector<Eigen::Vector3d> sampleSurface(int count, unsigned seed) const;
  // Radius of a sphere about the origin that holds the whole object.
  double boundingRadius() const;
};

// Box with rounded edges (edge radius <= the smallest half extent).
std::unique_ptr<ObjectShape> makeBox(const Eigen::Vector3d& half_extents_m, double edge_radius_m = 0.004);
// Bottle: a cylinder body that narrows through a rounded shoulder into a neck, standing on z = 0
// along +z (the profile is revolved, so distance and mesh are exact for the same shape).
std::unique_ptr<ObjectShape> makeBottle(double body_radius_m = 0.035, double body_height_m = 0.12,
                                        double neck_radius_m = 0.014, double neck_height_m = 0.045);
// Toy: a non-convex composite (a body sphere, a head sphere and a ring handle).
std::unique_ptr<ObjectShape> makeToy(double scale = 1.0);
// A triangle mesh (e.g. from loadTriangleMesh), its exact distance in O(log faces) a query. The sign
// is exact for a closed, consistently wound mesh; other meshes take the winding number (O(faces)).
// Throws InputError naming `name` for NaN vertices or bad indices.
std::unique_ptr<ObjectShape> makeMeshShape(TriangleMesh mesh, std::string name);
// The same only for a mesh whose surface is closed and consistently wound (hasClosedConsistentSurface,
// checked once), whose queries are all O(log faces); nullptr for another, and `mesh` left as it was.
std::unique_ptr<ObjectShape> makeClosedMeshShape(TriangleMesh& mesh, const std::string& name);
// By name: "box", "bottle", "toy". Throws InputError for others.
std::unique_ptr<ObjectShape> makeObjectByName(const std::string& name);

}  // namespace hoi
