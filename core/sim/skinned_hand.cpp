#include "sim/skinned_hand.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <string>

#include "base/error.h"

namespace hoi {
namespace {

using Vec3 = Eigen::Vector3d;
using Iso = Eigen::Isometry3d;
using Weights = std::vector<std::pair<int, double>>;

double smoothstep(double t) {
  t = std::clamp(t, 0.0, 1.0);
  return t * t * (3.0 - 2.0 * t);
}

// Weights of a point `d` past a joint between the `before` and `after` bones, blended over +-width.
Weights blendAcross(int before, int after, double d, double width) {
  const double t = smoothstep((d + width) / (2.0 * width));
  Weights w;
  if (t < 1.0) w.push_back({before, 1.0 - t});
  if (t > 0.0) w.push_back({after, t});
  return w;
}

// Accumulates the skin: vertices, faces and per-vertex weights side by side.
struct SkinBuilder {
  SkinnedHand& skin;
  SkinnedHand::Part part = SkinnedHand::Part::kFinger;  // of the vertices added next
  int addVertex(const Vec3& p, Weights w) {
    skin.rest_mesh.vertices.push_back(p);
    skin.weights.push_back(std::move(w));
    skin.parts.push_back(part);
    return static_cast<int>(skin.rest_mesh.vertices.size()) - 1;
  }
  void addFace(int a, int b, int c) { skin.rest_mesh.faces.push_back({a, b, c}); }
};

// One cross-section of a tube: centre, the two semi-axis directions (across, back-to-palm), their
// lengths, and the weights its vertices share.
struct Ring {
  Vec3 centre, across, depth;
  double across_m = 0.0, depth_m = 0.0;
  Weights weights;
};

// A closed tube through `rings` (the first and last collapse to a pole each when their semi-axes
// are zero). Outward winding for rings running along across x depth.
void addTube(SkinBuilder& b, const std::vector<Ring>& rings, int segments) {
  std::vector<std::vector<int>> index(rings.size());
  for (size_t r = 0; r < rings.size(); ++r) {
    const Ring& ring = rings[r];
    const bool pole = ring.across_m <= 0.0 && ring.depth_m <= 0.0;
    const int count = pole ? 1 : segments;
    for (int k = 0; k < count; ++k) {
      const double a = 2.0 * M_PI * k / segments;
      index[r].push_back(b.addVertex(ring.centre + ring.across_m * std::cos(a) * ring.across +
                                         ring.depth_m * std::sin(a) * ring.depth,
                                     ring.weights));
    }
  }
  for (size_t r = 0; r + 1 < rings.size(); ++r) {
    const std::vector<int>& p = index[r];
    const std::vector<int>& q = index[r + 1];
    for (int k = 0; k < segments; ++k) {
      const int k1 = (k + 1) % segments;
      if (p.size() == 1 && q.size() == 1) continue;
      if (p.size() == 1) {
        b.addFace(p[0], q[k1], q[k]);
      } else if (q.size() == 1) {
        b.addFace(p[k], p[k1], q[0]);
      } else {
        b.addFace(p[k], p[k1], q[k1]);
        b.addFace(p[k], q[k1], q[k]);
      }
    }
  }
}

// Rings of a tube through stations (centre, axis, radius, weights; scale < 1 shrinks a ring, 0 makes
// it a pole); a rounded cap (a quarter ellipse of the end radius) closes the start and the end
// unless the stations close them themselves.
struct Station {
  Vec3 centre, axis, across;  // axis along the tube; across perpendicular to it
  double radius_m = 0.0;                 // the caps' length along the axis
  double across_m = 0.0, depth_m = 0.0;  // the semi-axes when > 0, else radius_m (1 +- flatness)
  double scale = 1.0;
  Weights weights;
};
std::vector<Ring> roundedTube(const std::vector<Station>& stations, double flatness, int cap_rings, bool cap_start,
                              bool cap_end) {
  const auto ringAt = [&](const Station& s, const Vec3& centre, double scale) {
    Ring r;
    r.centre = centre;
    r.across = s.across;
    r.depth = s.axis.cross(s.across).normalized();
    r.across_m = scale * (s.across_m > 0.0 ? s.across_m : s.radius_m * (1.0 + flatness));
    r.depth_m = scale * (s.depth_m > 0.0 ? s.depth_m : s.radius_m * (1.0 - flatness));
    r.weights = s.weights;
    return r;
  };
  std::vector<Ring> rings;
  const Station& first = stations.front();
  const Station& last = stations.back();
  for (int c = cap_rings; cap_start && c >= 1; --c) {  // from the pole behind the first station
    const double phi = 0.5 * M_PI * c / cap_rings;
    rings.push_back(ringAt(first, first.centre - first.axis * first.radius_m * std::sin(phi), std::cos(phi)));
  }
  for (const Station& s : stations) rings.push_back(ringAt(s, s.centre, s.scale));
  for (int c = 1; cap_end && c <= cap_rings; ++c) {
    const double phi = 0.5 * M_PI * c / cap_rings;
    rings.push_back(ringAt(last, last.centre + last.axis * last.radius_m * std::sin(phi), std::cos(phi)));
  }
  return rings;
}

// A capsule geom's segment (from its start to its end along the local z) in the chain's frame at theta = 0.
struct Segment {
  Vec3 a, b;
  double radius_m;
  int joint;
};
Segment restSegment(const SimHandGeom& g, const PosedHand& rest) {
  const Iso frame = rest.joint_frames[g.joint] * g.shape.pose;
  return {frame * Vec3(0, 0, -g.shape.size_m.y()), frame * Vec3(0, 0, g.shape.size_m.y()), g.shape.size_m.x(), g.joint};
}

// The part of `v` perpendicular to the unit `axis`, normalised (a fallback when they are parallel).
Vec3 perpendicular(const Vec3& v, const Vec3& axis) {
  Vec3 p = v - v.dot(axis) * axis;
  if (p.norm() < 1e-6) p = axis.unitOrthogonal();
  return p.normalized();
}

}  // namespace

void SkinnedHandOptions::validate() const {
  if (!(finger_flatness >= 0.0 && finger_flatness < 0.5))
    throw InputError("skin.finger_flatness", "must be in [0, 0.5)");
  if (!(forearm_flatness >= 0.0 && forearm_flatness < 0.5))
    throw InputError("skin.forearm_flatness", "must be in [0, 0.5)");
  if (!(forearm_taper >= 0.0 && forearm_taper <= 1.0)) throw InputError("skin.forearm_taper", "must be in [0, 1]");
  if (!(joint_blend_radii > 0.0 && joint_blend_radii <= 3.0))
    throw InputError("skin.joint_blend_radii", "must be in (0, 3]");
  if (ring_segments < 6 || ring_segments > 64) throw InputError("skin.ring_segments", "must be in [6, 64]");
  if (!(ring_spacing_m >= 0.0005 && ring_spacing_m <= 0.02))
    throw InputError("skin.ring_spacing_m", "must be in [0.0005, 0.02] m");
}

TriangleMesh SkinnedHand::posed(const PosedHand& posed) const {
  std::vector<Iso> skinning(rest_joint_frames.size());
  for (size_t j = 0; j < skinning.size(); ++j) skinning[j] = posed.joint_frames[j] * rest_joint_frames[j].inverse();
  TriangleMesh mesh;
  mesh.faces = rest_mesh.faces;
  mesh.vertices.resize(rest_mesh.vertices.size());
  for (size_t v = 0; v < rest_mesh.vertices.size(); ++v) {
    Vec3 p = Vec3::Zero();
    for (const auto& [joint, weight] : weights[v]) p += weight * (skinning[joint] * rest_mesh.vertices[v]);
    mesh.vertices[v] = p;
  }
  return mesh;
}

SkinnedHand buildSkinnedHand(const HandModel& hand, const std::vector<SimHandGeom>& geoms,
                             const SkinnedHandOptions& options) {
  options.validate();
  using Kind = ShapePrimitive::Kind;
  const PosedHand rest = hand.pose(HandPose::Zero());
  SkinnedHand skin;
  skin.rest_joint_frames = rest.joint_frames;
  SkinBuilder builder{skin};
  const auto& joints = hand.joints();
  int palm = -1;
  for (size_t j = 0; j < joints.size(); ++j)
    if (joints[j].name == "wrist_flexion") palm = static_cast<int>(j);
  if (palm < 0) throw InputError("hand", "has no wrist_flexion joint", "build the skin on the project's hand chain");

  // Fingers: each finger's capsules in chain order make one tube from a cap in the palm to the tip.
  std::map<int, std::vector<Segment>> fingers;  // by finger (0 thumb .. 4 pinky)
  for (const SimHandGeom& g : geoms) {
    if (g.shape.kind != Kind::kCapsule || !g.collides) continue;
    for (int f = 0; f < kFingerCount; ++f)
      if (joints[g.joint].name.rfind(fingerNames()[f] + "_", 0) == 0) fingers[f].push_back(restSegment(g, rest));
  }
  const int cap_rings = std::max(3, options.ring_segments / 4);
  for (auto& [finger, segments] : fingers) {
    std::sort(segments.begin(), segments.end(), [](const Segment& x, const Segment& y) { return x.joint < y.joint; });
    // Joints along the finger at arc lengths s_k; each segment's bone; stations every ring_spacing.
    std::vector<double> start_s = {0.0};
    for (const Segment& s : segments) start_s.push_back(start_s.back() + (s.b - s.a).norm());
    const double length = start_s.back();
    std::vector<Station> stations;
    const int count = std::max(2, static_cast<int>(std::ceil(length / options.ring_spacing_m)) + 1);
    for (int i = 0; i < count; ++i) {
      const double s = length * i / (count - 1);
      size_t k = 0;
      while (k + 1 < segments.size() && s > start_s[k + 1]) ++k;
      const Segment& seg = segments[k];
      const double t = std::clamp((s - start_s[k]) / std::max(1e-9, start_s[k + 1] - start_s[k]), 0.0, 1.0);
      Station st;
      st.centre = seg.a + t * (seg.b - seg.a);
      st.axis = (seg.b - seg.a).normalized();
      st.radius_m = seg.radius_m;
      // Across the finger: the bone frame's x (the flexion axis), perpendicular to the finger.
      st.across = perpendicular(rest.joint_frames[seg.joint].linear().col(0), st.axis);
      // The weights: blended with the previous bone (the palm before the first) near the segment's
      // start, with the next one near its end; the radius blends alike.
      const double width_start = options.joint_blend_radii * seg.radius_m;
      const double d_start = s - start_s[k], d_end = start_s[k + 1] - s;
      const int before = k == 0 ? palm : segments[k - 1].joint;
      if (d_start < width_start) {
        st.weights = blendAcross(before, seg.joint, d_start, width_start);
        if (k > 0) st.radius_m = 0.5 * (segments[k - 1].radius_m + seg.radius_m) + 0.5 * (d_start / width_start) * (seg.radius_m - segments[k - 1].radius_m);
      } else if (k + 1 < segments.size() && d_end < width_start) {
        const Segment& next = segments[k + 1];
        st.weights = blendAcross(seg.joint, next.joint, -d_end, width_start);
        st.radius_m = 0.5 * (seg.radius_m + next.radius_m) + 0.5 * (d_end / width_start) * (seg.radius_m - next.radius_m);
      } else {
        st.weights = {{seg.joint, 1.0}};
      }
      stations.push_back(st);
    }
    // The cap behind the first joint sits in the palm: its weights blend on towards the palm.
    std::vector<Station> base;
    for (int c = cap_rings; c >= 1; --c) {
      const double phi = 0.5 * M_PI * c / cap_rings;
      Station st = stations.front();
      const double d = -st.radius_m * std::sin(phi);
      st.centre += d * st.axis;
      st.scale = std::cos(phi);
      st.weights = blendAcross(palm, segments.front().joint, d, options.joint_blend_radii * st.radius_m);
      base.push_back(st);
    }
    stations.insert(stations.begin(), base.begin(), base.end());
    addTube(builder, roundedTube(stations, options.finger_flatness, cap_rings, false, true), options.ring_segments);
  }

  for (const SimHandGeom& g : geoms) {
    if (g.shape.kind == Kind::kBox && g.joint == palm) {
      builder.part = SkinnedHand::Part::kPalm;
      // The palm: a box with edges rounded by 0.9 of its half thickness, blended with the forearm
      // (half at the wrist's edge, the palm's -y, none 15 mm from it).
      const Iso frame = rest.joint_frames[palm] * g.shape.pose;
      const Vec3 h = g.shape.size_m;
      const double rounding = 0.9 * std::min({h.x(), h.y(), h.z()});
      const Vec3 inner = h - Vec3::Constant(rounding);
      const int forearm = joints[palm].parent >= 0 ? joints[palm].parent : palm;
      const int n = 12;
      const auto corner = [&](const Vec3& q) {  // q on the unit cube's surface
        const Vec3 x = q.cwiseProduct(h);
        const Vec3 clamped = x.cwiseMax(-inner).cwiseMin(inner);
        const Vec3 local = clamped + rounding * (x - clamped).normalized();
        const double from_wrist = local.y() + h.y();
        return builder.addVertex(frame * local, blendAcross(forearm, palm, from_wrist, 0.015));
      };
      for (int axis = 0; axis < 3; ++axis)
        for (int sign = -1; sign <= 1; sign += 2) {
          const int u_axis = (axis + 1) % 3, v_axis = (axis + 2) % 3;
          std::vector<int> grid((n + 1) * (n + 1));
          for (int i = 0; i <= n; ++i)
            for (int j = 0; j <= n; ++j) {
              Vec3 q = Vec3::Zero();
              q[axis] = sign;
              q[u_axis] = -1.0 + 2.0 * i / n;
              q[v_axis] = -1.0 + 2.0 * j / n;
              grid[i * (n + 1) + j] = corner(q);
            }
          for (int i = 0; i < n; ++i)
            for (int j = 0; j < n; ++j) {
              const int a = grid[i * (n + 1) + j], b = grid[(i + 1) * (n + 1) + j];
              const int c = grid[(i + 1) * (n + 1) + j + 1], d = grid[i * (n + 1) + j + 1];
              // u x v = +axis: counter-clockwise seen from outside for sign +1.
              if (sign > 0) {
                builder.addFace(a, b, c);
                builder.addFace(a, c, d);
              } else {
                builder.addFace(a, c, b);
                builder.addFace(a, d, c);
              }
            }
        }
    } else if (g.shape.kind == Kind::kSphere) {
      // The thenar: an ellipsoid, longer along the thumb, that moves halfway with the palm.
      builder.part = SkinnedHand::Part::kThenar;
      const Iso frame = rest.joint_frames[g.joint] * g.shape.pose;
      const double r = g.shape.size_m.x();
      std::vector<Station> stations;
      for (int i = 0; i <= 4; ++i) {
        Station st;
        st.axis = rest.joint_frames[g.joint].linear().col(1);
        st.across = perpendicular(rest.joint_frames[g.joint].linear().col(0), st.axis);
        st.centre = frame * Vec3::Zero() + st.axis * r * (-0.3 + 0.15 * i);
        st.radius_m = r * (i == 2 ? 1.0 : 0.95);
        st.weights = {{g.joint, 0.5}, {palm, 0.5}};
        stations.push_back(st);
      }
      addTube(builder, roundedTube(stations, 0.1, cap_rings, true, true), options.ring_segments);
    } else if (g.shape.kind == Kind::kCapsule && !g.collides) {
      // The forearm: flattened, wider towards the elbow, narrowing to the palm's width and
      // thickness at the wrist; its wrist end, 1 cm into the palm, blends with the palm.
      builder.part = SkinnedHand::Part::kForearm;
      const Segment seg = restSegment(g, rest);  // a: 2 cm into the palm, b: the elbow's end (see buildSimHandGeoms)
      const Vec3 axis = (seg.b - seg.a).normalized();  // from the wrist up the arm
      const double length = (seg.b - seg.a).norm();
      const Vec3 across = perpendicular(rest.joint_frames[palm].linear().col(0), axis);
      Vec3 palm_half = Vec3::Constant(seg.radius_m);  // the palm box's half extents
      for (const SimHandGeom& p : geoms)
        if (p.shape.kind == Kind::kBox && p.joint == palm) palm_half = p.shape.size_m;
      const double wrist_across = 0.7 * palm_half.x(), wrist_depth = 1.15 * palm_half.z();
      std::vector<Station> stations;
      const double spacing = 4.0 * options.ring_spacing_m;
      const double start = 0.01;
      const int count = std::max(2, static_cast<int>(std::ceil((length - start) / spacing)) + 1);
      for (int i = 0; i < count; ++i) {
        const double s = start + (length - start) * i / (count - 1);
        const double up_arm = s - 0.02;  // from the wrist joint
        Station st;
        st.centre = seg.a + s * axis;
        st.axis = -axis;  // the tube runs from the elbow to the wrist, as the fingers run to their tips
        st.across = across;
        const double grown = seg.radius_m * (1.0 + options.forearm_taper * std::max(0.0, up_arm) / length);
        const double t = smoothstep(up_arm / 0.07);
        st.across_m = wrist_across + t * (grown * (1.0 + options.forearm_flatness) - wrist_across);
        st.depth_m = wrist_depth + t * (grown * (1.0 - options.forearm_flatness) - wrist_depth);
        st.radius_m = 0.5 * (st.across_m + st.depth_m);
        st.weights = blendAcross(palm, g.joint, up_arm, 0.02);
        stations.push_back(st);
      }
      std::reverse(stations.begin(), stations.end());
      addTube(builder, roundedTube(stations, options.forearm_flatness, cap_rings, true, true), 2 * options.ring_segments);
    }
  }
  return skin;
}

}  // namespace hoi
