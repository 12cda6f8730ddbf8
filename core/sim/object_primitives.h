#pragma once
// Objects of the independent benchmark as unions of primitives (boxes, cylinders, spheres,
// capsules) in the object's canonical frame. The same list builds MuJoCo's collision geoms
// (sim/interaction_simulation), the true object's signed distance for the metrics and the mesh that
// is rendered, so that what is simulated, what is seen and what is scored are one shape.
#include <Eigen/Geometry>
#include <memory>
#include <string>
#include <vector>

#include "object/object_shape.h"
#include "geometry/triangle_mesh.h"

namespace hoi {

struct ShapePrimitive {
  enum class Kind { kBox, kCylinder, kSphere, kCapsule };
  Kind kind = Kind::kBox;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  // object frame from primitive frame
  // Box: half extents. Cylinder and capsule: (radius, half length along the local z, unused).
  // Sphere: (radius, unused, unused). Metres.
  Eigen::Vector3d size_m = Eigen::Vector3d::Zero();
};

// Exact signed distance of one primitive (negative inside), at a point of the object frame.
double primitiveSignedDistance(const ShapePrimitive& primitive, const Eigen::Vector3d& p);
// A closed, outward-wound tessellation of one primitive, in the object frame.
TriangleMesh tessellatePrimitive(const ShapePrimitive& primitive, int segments = 24);

// The union: signed distance = min over the primitives (exact outside, and on the surface), mesh =
// the primitives' tessellations side by side (rendered correctly under a z-buffer).
std::unique_ptr<ObjectShape> makePrimitiveUnionShape(std::vector<ShapePrimitive> primitives, std::string name);

}  // namespace hoi
