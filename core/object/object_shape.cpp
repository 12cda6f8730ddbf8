#include "object/object_shape.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <random>
#include <tuple>

#include "base/error.h"
#include "object/triangle_mesh_distance.h"

namespace hoi {
namespace {

using Vec3 = Eigen::Vector3d;
using Vec2 = Eigen::Vector2d;

// Moves mesh vertices onto the zero level set of the shape (a few Newton steps along the normal).
void projectOntoSurface(const ObjectShape& shape, TriangleMesh& mesh) {
  for (auto& v : mesh.vertices)
    for (int i = 0; i < 4; ++i) v = shape.closestPoint(v);
}

// A subdivided cube [-1, 1]^3 with shared vertices, outward winding, n x n quads a face.
TriangleMesh subdividedCube(int n) {
  TriangleMesh mesh;
  std::map<std::tuple<int, int, int>, int> index;
  auto vertex = [&](int a, int b, int c) {
    const auto key = std::make_tuple(a, b, c);
    const auto it = index.find(key);
    if (it != index.end()) return it->second;
    mesh.vertices.emplace_back(2.0 * a / n - 1.0, 2.0 * b / n - 1.0, 2.0 * c / n - 1.0);
    return index[key] = static_cast<int>(mesh.vertices.size()) - 1;
  };
  for (int axis = 0; axis < 3; ++axis)
    for (int side = 0; side < 2; ++side)
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
          int q[4];
          const int corners[4][2] = {{i, j}, {i + 1, j}, {i + 1, j + 1}, {i, j + 1}};
          for (int k = 0; k < 4; ++k) {
            int c[3];
            c[axis] = side * n;
            c[(axis + 1) % 3] = corners[k][0];
            c[(axis + 2) % 3] = corners[k][1];
            q[k] = vertex(c[0], c[1], c[2]);
          }
          // (axis+1, axis+2) is right-handed with axis: counter-clockwise seen from +axis.
          if (side == 1) {
            mesh.faces.push_back({q[0], q[1], q[2]});
            mesh.faces.push_back({q[0], q[2], q[3]});
          } else {
            mesh.faces.push_back({q[0], q[2], q[1]});
            mesh.faces.push_back({q[0], q[3], q[2]});
          }
        }
  return mesh;
}

// Surface of revolution about +z of a profile (rho, z) running from the bottom pole to the top.
TriangleMesh revolveProfile(const std::vector<Vec2>& profile, int segments) {
  TriangleMesh mesh;
  std::vector<std::vector<int>> rings;
  for (const auto& p : profile) {
    std::vector<int> ring;
    const int count = p.x() < 1e-12 ? 1 : segments;
    for (int s = 0; s < count; ++s) {
      const double a = 2.0 * M_PI * s / segments;
      mesh.vertices.emplace_back(p.x() * std::cos(a), p.x() * std::sin(a), p.y());
      ring.push_back(static_cast<int>(mesh.vertices.size()) - 1);
    }
    rings.push_back(ring);
  }
  for (size_t r = 0; r + 1 < rings.size(); ++r) {
    const auto& lo = rings[r];
    const auto& hi = rings[r + 1];
    for (int s = 0; s < segments; ++s) {
      const int s1 = (s + 1) % segments;
      auto at = [&](const std::vector<int>& ring, int k) { return ring.size() == 1 ? ring[0] : ring[k]; };
      // Outward for a profile that goes up the outside: (lo_s, lo_s1, hi_s1), (lo_s, hi_s1, hi_s).
      if (lo.size() > 1) mesh.faces.push_back({at(lo, s), at(lo, s1), at(hi, s1)});
      if (hi.size() > 1) mesh.faces.push_back({at(lo, s), at(hi, s1), at(hi, s)});
      if (lo.size() == 1 && hi.size() == 1) break;
    }
  }
  return mesh;
}

// Torus about the y axis through `centre`: major radius R, minor radius r.
TriangleMesh torusMesh(const Vec3& centre, double R, double r, int major_segments, int minor_segments) {
  TriangleMesh mesh;
  for (int i = 0; i < major_segments; ++i) {
    const double u = 2.0 * M_PI * i / major_segments;
    const Vec3 dir(std::cos(u), 0.0, std::sin(u));
    for (int j = 0; j < minor_segments; ++j) {
      const double v = 2.0 * M_PI * j / minor_segments;
      mesh.vertices.push_back(centre + (R + r * std::cos(v)) * dir + Vec3(0, r * std::sin(v), 0));
    }
  }
  for (int i = 0; i < major_segments; ++i)
    for (int j = 0; j < minor_segments; ++j) {
      const int i1 = (i + 1) % major_segments, j1 = (j + 1) % minor_segments;
      const int a = i * minor_segments + j, b = i1 * minor_segments + j, c = i1 * minor_segments + j1,
                d = i * minor_segments + j1;
      mesh.faces.push_back({a, c, b});
      mesh.faces.push_back({a, d, c});
    }
  return mesh;
}

class BoxShape : public ObjectShape {
 public:
  BoxShape(const Vec3& half, double edge_radius) : half_(half), radius_(edge_radius) {
    if (!(half.minCoeff() > 0.0)) throw InputError("box.half_extents_m", "must be positive");
    if (edge_radius < 0.0 || edge_radius > half.minCoeff())
      throw InputError("box.edge_radius_m", "must be in [0, smallest half extent]");
    mesh_ = subdividedCube(12);
    for (auto& v : mesh_.vertices) v = v.cwiseProduct(half_);
    projectOntoSurface(*this, mesh_);
  }
  std::string name() const override { return "box"; }
  double signedDistance(const Vec3& p) const override {
    const Vec3 q = p.cwiseAbs() - (half_ - Vec3::Constant(radius_));
    return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0) - radius_;
  }
  const TriangleMesh& mesh() const override { return mesh_; }

 private:
  Vec3 half_;
  double radius_;
  TriangleMesh mesh_;
};

// Signed distance to a closed 2D polygon (profile + axis), distance measured to the profile only.
class BottleShape : public ObjectShape {
 public:
  BottleShape(double R, double H, double rn, double hn) {
    if (!(R > 0 && H > 0 && rn > 0 && hn > 0 && rn < R))
      throw InputError("bottle", "needs positive sizes and a neck narrower than the body");
    const double base_round = 0.2 * R;   // rounded bottom edge
    const double shoulder = 0.9 * (R - rn);  // shoulder height
    auto arc = [&](const Vec2& centre, double radius, double a0, double a1, int steps) {
      for (int i = 0; i <= steps; ++i) {
        const double a = a0 + (a1 - a0) * i / steps;
        profile_.push_back(centre + radius * Vec2(std::cos(a), std::sin(a)));
      }
    };
    profile_.push_back(Vec2(0.0, 0.0));
    arc(Vec2(R - base_round, base_round), base_round, -M_PI / 2, 0.0, 6);
    // Body wall, then a smooth S-shaped shoulder (cosine blend) into the neck.
    for (int i = 1; i <= 8; ++i) profile_.push_back(Vec2(R, base_round + (H - base_round) * i / 8.0));
    for (int i = 1; i <= 16; ++i) {
      const double s = i / 16.0;
      profile_.push_back(Vec2(rn + (R - rn) * 0.5 * (1.0 + std::cos(M_PI * s)), H + shoulder * s));
    }
    const double top = H + shoulder + hn;
    for (int i = 1; i <= 4; ++i) profile_.push_back(Vec2(rn, H + shoulder + hn * i / 4.0));
    profile_.push_back(Vec2(0.6 * rn, top));
    profile_.push_back(Vec2(0.0, top));
    mesh_ = revolveProfile(profile_, 48);
  }
  std::string name() const override { return "bottle"; }
  double signedDistance(const Vec3& p) const override {
    const Vec2 q(std::hypot(p.x(), p.y()), p.z());
    double best = std::numeric_limits<double>::infinity();
    bool inside = false;
    for (size_t i = 0; i + 1 < profile_.size(); ++i) {
      const Vec2 a = profile_[i], b = profile_[i + 1];
      const Vec2 ab = b - a;
      const double t = std::clamp((q - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
      best = std::min(best, (q - (a + t * ab)).norm());
      // Crossing test of the closed polygon (profile, then the axis back down).
      if ((a.y() > q.y()) != (b.y() > q.y()) && q.x() < a.x() + (q.y() - a.y()) / (b.y() - a.y()) * (b.x() - a.x()))
        inside = !inside;
    }
    // The axis segment closes the polygon: a crossing test ray towards +rho never meets it.
    return inside ? -best : best;
  }
  const TriangleMesh& mesh() const override { return mesh_; }

 private:
  std::vector<Vec2> profile_;
  TriangleMesh mesh_;
};

class ToyShape : public ObjectShape {
 public:
  explicit ToyShape(double s) : s_(s) {
    if (!(s > 0.2 && s < 5.0)) throw InputError("toy.scale", "must be in (0.2, 5)");
    TriangleMesh parts[3] = {makeIcosphere(body_c(), body_r(), 3), makeIcosphere(head_c(), head_r(), 3),
                             torusMesh(ring_c(), ring_R(), ring_r(), 32, 12)};
    // Keep only triangles that are not buried inside another part.
    for (int k = 0; k < 3; ++k) {
      TriangleMesh kept;
      kept.vertices = parts[k].vertices;
      for (const auto& f : parts[k].faces) {
        const Vec3 c = (kept.vertices[f[0]] + kept.vertices[f[1]] + kept.vertices[f[2]]) / 3.0;
        bool buried = false;
        for (int other = 0; other < 3; ++other)
          if (other != k && partDistance(other, c) < -1e-4) buried = true;
        if (!buried) kept.faces.push_back(f);
      }
      mesh_.append(kept);
    }
    // Drop vertices no face uses, so that Eq. 4 sees the visible surface only.
    std::vector<int> remap(mesh_.vertices.size(), -1);
    TriangleMesh compact;
    for (auto& f : mesh_.faces)
      for (int& v : f) {
        if (remap[v] < 0) {
          remap[v] = static_cast<int>(compact.vertices.size());
          compact.vertices.push_back(mesh_.vertices[v]);
        }
        v = remap[v];
      }
    compact.faces = mesh_.faces;
    mesh_ = compact;
    projectOntoSurface(*this, mesh_);  // vertices at the seams onto the union's surface
  }
  std::string name() const override { return "toy"; }
  double signedDistance(const Vec3& p) const override {
    return std::min({partDistance(0, p), partDistance(1, p), partDistance(2, p)});
  }
  const TriangleMesh& mesh() const override { return mesh_; }

 private:
  Vec3 body_c() const { return s_ * Vec3(0, 0, 0.035); }
  double body_r() const { return s_ * 0.035; }
  Vec3 head_c() const { return s_ * Vec3(0, 0, 0.088); }
  double head_r() const { return s_ * 0.024; }
  // A ring handle on the side of the body, about the y axis: its hole makes the toy non-convex.
  Vec3 ring_c() const { return s_ * Vec3(0.052, 0.0, 0.040); }
  double ring_R() const { return s_ * 0.022; }
  double ring_r() const { return s_ * 0.007; }
  double partDistance(int part, const Vec3& p) const {
    switch (part) {
      case 0: return (p - body_c()).norm() - body_r();
      case 1: return (p - head_c()).norm() - head_r();
      default: {
        const Vec3 q = p - ring_c();
        const double planar = std::hypot(q.x(), q.z()) - ring_R();
        return std::hypot(planar, q.y()) - ring_r();
      }
    }
  }
  double s_;
  TriangleMesh mesh_;
};

// A triangle mesh: the exact distance through a hierarchy of its faces (object/triangle_mesh_distance).
class MeshShape : public ObjectShape {
 public:
  MeshShape(TriangleMesh mesh, std::string name, std::optional<bool> closed_surface = std::nullopt)
      : mesh_(std::move(mesh)), name_(std::move(name)), distance_(mesh_, name_, closed_surface) {}
  std::string name() const override { return name_; }
  double signedDistance(const Vec3& p) const override { return distance_.signedDistance(p); }
  const TriangleMesh& mesh() const override { return mesh_; }

 private:
  TriangleMesh mesh_;
  std::string name_;
  TriangleMeshDistance distance_;
};

}  // namespace

const char* distanceQueryName(DistanceQuery::Kind kind) {
  switch (kind) {
    case DistanceQuery::kNearestVertex: return "nearest_vertex";
    case DistanceQuery::kGrid: return "grid";
    default: return "exact";
  }
}

Vec3 ObjectShape::normal(const Vec3& p) const {
  const double h = 1e-6;
  Vec3 g;
  for (int a = 0; a < 3; ++a) {
    Vec3 e = Vec3::Zero();
    e[a] = h;
    g[a] = signedDistance(p + e) - signedDistance(p - e);
  }
  const double n = g.norm();
  return n > 0 ? Vec3(g / n) : Vec3::UnitZ();
}

Vec3 ObjectShape::closestPoint(const Vec3& p) const { return p - signedDistance(p) * normal(p); }

std::vector<Vec3> ObjectShape::sampleSurface(int count, unsigned seed) const {
  const TriangleMesh& m = mesh();
  std::vector<double> cumulative;
  double total = 0.0;
  for (const auto& f : m.faces) {
    total += 0.5 * (m.vertices[f[1]] - m.vertices[f[0]]).cross(m.vertices[f[2]] - m.vertices[f[0]]).norm();
    cumulative.push_back(total);
  }
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<Vec3> out;
  out.reserve(count);
  for (int i = 0; i < count; ++i) {
    const size_t f = std::min(cumulative.size() - 1,
                              size_t(std::lower_bound(cumulative.begin(), cumulative.end(), unit(rng) * total) -
                                     cumulative.begin()));
    double u = unit(rng), v = unit(rng);
    if (u + v > 1.0) { u = 1.0 - u; v = 1.0 - v; }
    const auto& face = m.faces[f];
    const Vec3 p = m.vertices[face[0]] + u * (m.vertices[face[1]] - m.vertices[face[0]]) +
                   v * (m.vertices[face[2]] - m.vertices[face[0]]);
    out.push_back(closestPoint(p));
  }
  return out;
}

double ObjectShape::boundingRadius() const {
  double r = 0.0;
  for (const auto& v : mesh().vertices) r = std::max(r, v.norm());
  return r;
}

std::unique_ptr<ObjectShape> makeBox(const Vec3& half_extents_m, double edge_radius_m) {
  return std::make_unique<BoxShape>(half_extents_m, edge_radius_m);
}
std::unique_ptr<ObjectShape> makeBottle(double R, double H, double rn, double hn) {
  return std::make_unique<BottleShape>(R, H, rn, hn);
}
std::unique_ptr<ObjectShape> makeToy(double scale) { return std::make_unique<ToyShape>(scale); }
std::unique_ptr<ObjectShape> makeMeshShape(TriangleMesh mesh, std::string name) {
  return std::make_unique<MeshShape>(std::move(mesh), std::move(name));
}
std::unique_ptr<ObjectShape> makeClosedMeshShape(TriangleMesh& mesh, const std::string& name) {
  mesh.validate(name);
  if (!hasClosedConsistentSurface(mesh)) return nullptr;
  return std::make_unique<MeshShape>(std::move(mesh), name, true);
}
std::unique_ptr<ObjectShape> makeObjectByName(const std::string& name) {
  if (name == "box") return makeBox(Vec3(0.04, 0.035, 0.035));
  if (name == "bottle") return makeBottle();
  if (name == "toy") return makeToy();
  throw InputError("object", "unknown object \"" + name + "\"", "use box, bottle or toy");
}

}  // namespace hoi
