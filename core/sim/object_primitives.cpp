#include "sim/object_primitives.h"

#include <algorithm>
#include <cmath>

#include "base/error.h"

namespace hoi {
namespace {

using Vec3 = Eigen::Vector3d;

// A surface of revolution about the local z axis through the profile points (radius, z), from the
// bottom pole to the top pole; both ends closed by the profile's own zero radii.
TriangleMesh revolve(const std::vector<Eigen::Vector2d>& profile, int segments) {
  TriangleMesh mesh;
  const int rings = static_cast<int>(profile.size());
  for (int r = 0; r < rings; ++r)
    for (int s = 0; s < segments; ++s) {
      const double a = 2.0 * M_PI * s / segments;
      mesh.vertices.emplace_back(profile[r].x() * std::cos(a), profile[r].x() * std::sin(a), profile[r].y());
    }
  const auto id = [&](int r, int s) { return r * segments + (s % segments); };
  for (int r = 0; r + 1 < rings; ++r)
    for (int s = 0; s < segments; ++s) {
      // Counter-clockwise seen from outside: up the profile, then round the axis.
      mesh.faces.push_back({id(r, s), id(r, s + 1), id(r + 1, s + 1)});
      mesh.faces.push_back({id(r, s), id(r + 1, s + 1), id(r + 1, s)});
    }
  // Degenerate faces at the poles (zero radius) are harmless for rendering but not for normals.
  mesh.faces.erase(std::remove_if(mesh.faces.begin(), mesh.faces.end(),
                                  [&](const std::array<int, 3>& f) {
                                    const Vec3 n = (mesh.vertices[f[1]] - mesh.vertices[f[0]])
                                                       .cross(mesh.vertices[f[2]] - mesh.vertices[f[0]]);
                                    return n.norm() < 1e-14;
                                  }),
                   mesh.faces.end());
  return mesh;
}

TriangleMesh boxMesh(const Vec3& h) {
  TriangleMesh m;
  for (int i = 0; i < 8; ++i) m.vertices.emplace_back((i & 1 ? 1 : -1) * h.x(), (i & 2 ? 1 : -1) * h.y(), (i & 4 ? 1 : -1) * h.z());
  m.faces = {{0, 2, 3}, {0, 3, 1}, {4, 5, 7}, {4, 7, 6}, {0, 1, 5}, {0, 5, 4},
             {2, 6, 7}, {2, 7, 3}, {0, 4, 6}, {0, 6, 2}, {1, 3, 7}, {1, 7, 5}};
  return m;
}

class PrimitiveUnionShape : public ObjectShape {
 public:
  PrimitiveUnionShape(std::vector<ShapePrimitive> primitives, std::string name)
      : primitives_(std::move(primitives)), name_(std::move(name)) {
    for (const ShapePrimitive& p : primitives_) mesh_.append(tessellatePrimitive(p));
  }
  std::string name() const override { return name_; }
  double signedDistance(const Vec3& p) const override {
    double d = std::numeric_limits<double>::infinity();
    for (const ShapePrimitive& primitive : primitives_) d = std::min(d, primitiveSignedDistance(primitive, p));
    return d;
  }
  const TriangleMesh& mesh() const override { return mesh_; }

 private:
  std::vector<ShapePrimitive> primitives_;
  std::string name_;
  TriangleMesh mesh_;
};

}  // namespace

double primitiveSignedDistance(const ShapePrimitive& primitive, const Vec3& point) {
  const Vec3 p = primitive.pose.inverse() * point;
  const Vec3& s = primitive.size_m;
  switch (primitive.kind) {
    case ShapePrimitive::Kind::kBox: {
      const Vec3 q = p.cwiseAbs() - s;
      return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
    }
    case ShapePrimitive::Kind::kCylinder: {
      const Eigen::Vector2d q(std::hypot(p.x(), p.y()) - s.x(), std::abs(p.z()) - s.y());
      return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
    }
    case ShapePrimitive::Kind::kSphere:
      return p.norm() - s.x();
    case ShapePrimitive::Kind::kCapsule: {
      const double z = std::clamp(p.z(), -s.y(), s.y());
      return (p - Vec3(0, 0, z)).norm() - s.x();
    }
  }
  return std::numeric_limits<double>::infinity();
}

TriangleMesh tessellatePrimitive(const ShapePrimitive& primitive, int segments) {
  if (segments < 6) throw InputError("segments", "must be at least 6");
  const Vec3& s = primitive.size_m;
  TriangleMesh mesh;
  switch (primitive.kind) {
    case ShapePrimitive::Kind::kBox:
      mesh = boxMesh(s);
      break;
    case ShapePrimitive::Kind::kCylinder:
      mesh = revolve({{0.0, -s.y()}, {s.x(), -s.y()}, {s.x(), s.y()}, {0.0, s.y()}}, segments);
      break;
    case ShapePrimitive::Kind::kSphere:
    case ShapePrimitive::Kind::kCapsule: {
      const double half = primitive.kind == ShapePrimitive::Kind::kSphere ? 0.0 : s.y();
      std::vector<Eigen::Vector2d> profile;
      const int quarter = std::max(3, segments / 4);
      for (int k = 0; k <= quarter; ++k) {  // bottom cap
        const double a = -M_PI / 2 + (M_PI / 2) * k / quarter;
        profile.emplace_back(s.x() * std::cos(a), -half + s.x() * std::sin(a));
      }
      for (int k = 0; k <= quarter; ++k) {  // top cap
        const double a = (M_PI / 2) * k / quarter;
        profile.emplace_back(s.x() * std::cos(a), half + s.x() * std::sin(a));
      }
      mesh = revolve(profile, segments);
      break;
    }
  }
  for (Vec3& v : mesh.vertices) v = primitive.pose * v;
  return mesh;
}

std::unique_ptr<ObjectShape> makePrimitiveUnionShape(std::vector<ShapePrimitive> primitives, std::string name) {
  if (primitives.empty()) throw InputError("object " + name, "has no primitives");
  for (const ShapePrimitive& p : primitives)
    if (!p.size_m.allFinite() || p.size_m.x() <= 0.0 ||
        (p.kind != ShapePrimitive::Kind::kSphere && p.size_m.y() <= 0.0) ||
        (p.kind == ShapePrimitive::Kind::kBox && p.size_m.z() <= 0.0))
      throw InputError("object " + name, "a primitive has no volume", "give every primitive positive sizes");
  return std::make_unique<PrimitiveUnionShape>(std::move(primitives), std::move(name));
}

}  // namespace hoi
