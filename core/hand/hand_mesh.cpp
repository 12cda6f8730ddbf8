#include "hand/hand_mesh.h"

#include <cmath>

namespace hoi {
namespace {
using Vec3 = Eigen::Vector3d;

void addIcosphere(HandSurfaceMesh& out, const Vec3& centre, double radius, int subdivisions) {
  const TriangleMesh sphere = makeIcosphere(centre, radius, subdivisions);
  const int base = static_cast<int>(out.mesh.vertices.size());
  for (const auto& v : sphere.vertices) {
    out.mesh.vertices.push_back(v);
    out.normals.push_back((v - centre) / radius);
  }
  for (const auto& f : sphere.faces) out.mesh.faces.push_back({f[0] + base, f[1] + base, f[2] + base});
}

// The lateral surface of the round cone between two spheres: the frustum tangent to both.
void addTangentFrustum(HandSurfaceMesh& out, const Vec3& c1, double r1, const Vec3& c2, double r2, int segments) {
  const Vec3 axis_vec = c2 - c1;
  const double d = axis_vec.norm();
  if (d <= std::abs(r1 - r2) + 1e-9) return;  // one sphere holds the other: no lateral surface
  const Vec3 u = axis_vec / d;
  const double sin_a = (r1 - r2) / d, cos_a = std::sqrt(1.0 - sin_a * sin_a);
  const Vec3 e1 = u.unitOrthogonal(), e2 = u.cross(e1);
  const int base = static_cast<int>(out.mesh.vertices.size());
  for (int ring = 0; ring < 2; ++ring) {
    const Vec3 c = ring == 0 ? c1 : c2;
    const double r = ring == 0 ? r1 : r2;
    for (int s = 0; s < segments; ++s) {
      const double a = 2.0 * M_PI * s / segments;
      const Vec3 radial = std::cos(a) * e1 + std::sin(a) * e2;
      const Vec3 n = cos_a * radial + sin_a * u;  // outward normal of the tangent cone
      out.mesh.vertices.push_back(c + r * n);
      out.normals.push_back(n);
    }
  }
  for (int s = 0; s < segments; ++s) {
    const int s1 = (s + 1) % segments;
    out.mesh.faces.push_back({base + s, base + s1, base + segments + s1});
    out.mesh.faces.push_back({base + s, base + segments + s1, base + segments + s});
  }
}

// The two triangles tangent to three spheres (the flat faces of a wedge).
void addWedgeFaces(HandSurfaceMesh& out, const Vec3 c[3], const double r[3]) {
  for (double side : {1.0, -1.0}) {
    Vec3 n;
    if (!wedgeTangentNormal(c, r, side, &n)) return;
    const int base = static_cast<int>(out.mesh.vertices.size());
    for (int k = 0; k < 3; ++k) {
      out.mesh.vertices.push_back(c[k] + r[k] * n);
      out.normals.push_back(n);
    }
    // Wind so that the geometric normal agrees with n.
    const Vec3 g = (out.mesh.vertices[base + 1] - out.mesh.vertices[base]).cross(out.mesh.vertices[base + 2] - out.mesh.vertices[base]);
    if (g.dot(n) >= 0) out.mesh.faces.push_back({base, base + 1, base + 2});
    else out.mesh.faces.push_back({base, base + 2, base + 1});
  }
}

}  // namespace

HandSurfaceMesh tessellateHand(const HandModel& hand, const PosedHand& posed, int sphere_subdivisions, int ring_segments) {
  HandSurfaceMesh out;
  for (size_t s = 0; s < hand.spheres().size(); ++s)
    addIcosphere(out, posed.centres[s], hand.spheres()[s].radius, sphere_subdivisions);
  for (const HandBlock& block : hand.blocks()) {
    const int n = block.isWedge() ? 3 : 2;
    for (int k = 0; k < n; ++k) {
      const int a = block.spheres[k], b = block.spheres[(k + 1) % n];
      if (n == 2 && k == 1) break;
      addTangentFrustum(out, posed.centres[a], hand.spheres()[a].radius, posed.centres[b], hand.spheres()[b].radius,
                        ring_segments);
    }
    if (block.isWedge()) {
      const Vec3 c[3] = {posed.centres[block.spheres[0]], posed.centres[block.spheres[1]], posed.centres[block.spheres[2]]};
      const double r[3] = {hand.spheres()[block.spheres[0]].radius, hand.spheres()[block.spheres[1]].radius,
                           hand.spheres()[block.spheres[2]].radius};
      addWedgeFaces(out, c, r);
    }
  }
  return out;
}

}  // namespace hoi
