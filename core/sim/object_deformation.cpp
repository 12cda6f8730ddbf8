#include "sim/object_deformation.h"

#include <algorithm>
#include <cmath>

#include "sim/interaction_simulation.h"

namespace hoi {
namespace {

using Vec3 = Eigen::Vector3d;

double smoothstep(double u) {
  u = std::clamp(u, 0.0, 1.0);
  return u * u * (3.0 - 2.0 * u);
}

// Any unit vector across `axis`.
Vec3 across(const Vec3& axis) {
  const Vec3 trial = std::abs(axis.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  return (trial - trial.dot(axis) * axis).normalized();
}

}  // namespace

const char* objectDeformationKindName(ObjectDeformationSpec::Kind kind) {
  switch (kind) {
    case ObjectDeformationSpec::Kind::kBend: return "bend";
    case ObjectDeformationSpec::Kind::kDent: return "dent";
    case ObjectDeformationSpec::Kind::kNone: break;
  }
  return "none";
}

TriangleMesh deformableRestMesh(const TriangleMesh& simulated_mesh) { return subdivideToEdgeLength(simulated_mesh, 0.004); }

ObjectDeformationField::ObjectDeformationField(const ObjectDeformationSpec& spec, const SimulatedInteraction& sim,
                                               const Vec3& camera_in_world)
    : spec_(spec) {
  if (!spec_.active() || sim.frames.empty()) return;
  const TriangleMesh& mesh = sim.object->mesh();
  Vec3 lo = Vec3::Constant(1e9), hi = Vec3::Constant(-1e9);
  for (const Vec3& v : mesh.vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  const Vec3 extent = hi - lo;
  int longest = 0;
  extent.maxCoeff(&longest);
  long_axis_ = Vec3::Unit(longest);
  int second = (longest + 1) % 3;
  if (extent((longest + 2) % 3) > extent(second)) second = (longest + 2) % 3;
  swing_direction_ = Vec3::Unit(second);

  // Where the fingertips hold the object, in its canonical frame: the field leaves it alone.
  Vec3 sum = Vec3::Zero();
  int contacts = 0;
  std::vector<Vec3> contact_points;
  for (const SimulatedFrame& f : sim.frames)
    for (int t = 0; t < kFingerCount; ++t)
      if (f.tip_touching[t]) {
        contact_points.push_back(f.object_pose.inverse() * f.tip_contact_point_m[t]);
        sum += contact_points.back();
        ++contacts;
      }
  grasp_centre_ = contacts > 0 ? Vec3(sum / contacts) : Vec3(0.5 * (lo + hi));
  // The free part is the one beyond the grasp from the object's middle.
  if ((0.5 * (lo + hi) - grasp_centre_).dot(long_axis_) < 0.0) long_axis_ = -long_axis_;
  double grasp_reach = 0.0;  // along the bar, the farthest contact from the grasp's centre
  for (const Vec3& p : contact_points) grasp_reach = std::max(grasp_reach, std::abs((p - grasp_centre_).dot(long_axis_)));
  bend_start_m_ = grasp_reach + 0.012;

  if (spec_.kind == ObjectDeformationSpec::Kind::kDent) {
    // The body: the vertices farthest from the axis (through the box's centre); the dent at the
    // middle of their height, on the side that faces the camera at the first frame.
    const Vec3 centre = 0.5 * (lo + hi);
    const auto radial = [&](const Vec3& v) {
      const Vec3 d = v - centre;
      return Vec3(d - d.dot(long_axis_) * long_axis_);
    };
    double widest = 0.0;
    for (const Vec3& v : mesh.vertices) widest = std::max(widest, radial(v).norm());
    double axial_sum = 0.0;
    int body = 0;
    for (const Vec3& v : mesh.vertices)
      if (radial(v).norm() > 0.9 * widest) {
        axial_sum += (v - centre).dot(long_axis_);
        ++body;
      }
    const double axial_mid = body > 0 ? axial_sum / body : 0.0;
    const Vec3 camera = sim.frames.front().object_pose.inverse() * camera_in_world;
    Vec3 towards = radial(camera);
    towards = towards.norm() > 1e-9 ? Vec3(towards.normalized()) : across(long_axis_);
    dent_direction_ = towards;
    dent_centre_ = centre + axial_mid * long_axis_ + widest * towards;
    double best = -1e9;
    for (const Vec3& v : mesh.vertices)
      if (std::abs((v - centre).dot(long_axis_) - axial_mid) < 0.006 && radial(v).dot(towards) > best) {
        best = radial(v).dot(towards);
        dent_centre_ = v;
      }
  }

  const double rest_height = sim.frames.front().object_pose.translation().y();  // world +y is down
  const double fps = sim.spec.fps > 0 ? sim.spec.fps : 30.0;
  for (const SimulatedFrame& f : sim.frames) {
    const double lifted = rest_height - f.object_pose.translation().y();
    strength_.push_back(smoothstep(lifted / spec_.lift_ramp_m));
    swing_.push_back(std::sin(2.0 * M_PI * f.index / fps / spec_.wobble_period_s));
  }
}

double ObjectDeformationField::strength(int frame) const {
  return frame >= 0 && frame < static_cast<int>(strength_.size()) ? strength_[frame] : 0.0;
}

Vec3 ObjectDeformationField::apply(const Vec3& x, int frame) const {
  const double strength = this->strength(frame);
  if (strength <= 0.0) return x;
  if (spec_.kind == ObjectDeformationSpec::Kind::kDent) {
    const double r2 = (x - dent_centre_).squaredNorm(), s2 = spec_.width_m * spec_.width_m;
    return x - spec_.amplitude * strength * std::exp(-0.5 * r2 / s2) * dent_direction_;
  }
  // bend: beyond the hinge the free part turns about the line across the bar, its end towards the
  // swing direction (the angle setting in over width_m).
  const double beyond = (x - grasp_centre_).dot(long_axis_) - bend_start_m_;
  if (beyond <= 0.0) return x;
  const double angle = spec_.amplitude * strength * swing_[frame] * smoothstep(beyond / spec_.width_m);
  const Vec3 hinge = grasp_centre_ + bend_start_m_ * long_axis_;
  const Eigen::AngleAxisd turn(angle, long_axis_.cross(swing_direction_));
  return hinge + turn * (x - hinge);
}

TriangleMesh ObjectDeformationField::deformedMesh(const TriangleMesh& rest, int frame) const {
  TriangleMesh out = rest;
  if (!active()) return out;
  for (Vec3& v : out.vertices) v = apply(v, frame);
  return out;
}

}  // namespace hoi
