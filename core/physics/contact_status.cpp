#include "physics/contact_status.h"

#include <cmath>
#include <limits>

#include "geometry/rigid_transform.h"
#include "base/error.h"

namespace hoi {

std::array<TipContactCandidate, kFingerCount> computeContactStatus(const HandModel& hand, const PosedHand& posed,
                                                                    const ObjectShape& object,
                                                                    const Eigen::Isometry3d& object_pose,
                                                                    const ContactStatusOptions& options) {
  validateRigid(object_pose, "object_pose");
  const Eigen::Isometry3d to_canonical = object_pose.inverse();
  std::array<TipContactCandidate, kFingerCount> out;
  for (int f = 0; f < kFingerCount; ++f) {
    const auto samples = hand.sampleFingertipSurface(posed, f, options.tip_surface_samples);
    double best = std::numeric_limits<double>::infinity();
    Eigen::Vector3d best_local = Eigen::Vector3d::Zero();
    for (const auto& s : samples) {
      const Eigen::Vector3d local = to_canonical * s;
      const double d = object.signedDistance(local);
      if (d < best) {
        best = d;
        best_local = local;
      }
    }
    // Refine along the sphere: the exact nearest point lies towards the surface from the centre.
    const Eigen::Vector3d centre_local = to_canonical * posed.centres[hand.fingertipSphere(f)];
    const double radius = hand.spheres()[hand.fingertipSphere(f)].radius;
    const Eigen::Vector3d towards = -object.normal(centre_local);
    const Eigen::Vector3d exact_local = centre_local + radius * towards;
    const double exact = object.signedDistance(exact_local);
    if (exact < best) {
      best = exact;
      best_local = exact_local;
    }
    TipContactCandidate& c = out[f];
    const Eigen::Vector3d outward = object.normal(best_local);
    const Eigen::Vector3d projected = best_local - best * outward;
    c.tip_point = object_pose * best_local;
    c.surface_point = object_pose * projected;
    c.push_normal = -(object_pose.linear() * object.normal(projected));
    c.distance_m = std::max(0.0, best);
  }
  return out;
}

Eigen::Vector3d refinedTipPosition(const TipContactCandidate& candidate, double distance_after_m) {
  const Eigen::Vector3d off_surface = candidate.tip_point - candidate.surface_point;
  const double length = off_surface.norm();
  if (!(candidate.distance_m > 0.0) || !(length > 1e-9)) return candidate.surface_point - distance_after_m * candidate.push_normal;
  return candidate.surface_point + distance_after_m * (off_surface / length);
}

ObjectDynamics computeObjectDynamics(const Eigen::Isometry3d& w_t2, const Eigen::Isometry3d& w_t1,
                                     const Eigen::Isometry3d& w_t, double dt, const MassProperties& mass,
                                     const ObjectDynamicsOptions& options, const Eigen::Vector3d& gravity_direction) {
  validateRigid(w_t2, "object_pose[t-2]");
  validateRigid(w_t1, "object_pose[t-1]");
  validateRigid(w_t, "object_pose[t]");
  if (!(dt > 0.0) || !std::isfinite(dt)) throw InputError("dt", "frame interval must be positive");
  if (!gravity_direction.allFinite() || std::abs(gravity_direction.norm() - 1.0) > 1e-6)
    throw InputError("gravity direction", "must be a unit vector in the camera frame");
  ObjectDynamics d;
  const Eigen::Vector3d c2 = w_t2 * mass.centre_of_mass, c1 = w_t1 * mass.centre_of_mass, c0 = w_t * mass.centre_of_mass;
  d.centre_of_mass = c0;
  d.linear_velocity = (3.0 * c0 - 4.0 * c1 + c2) / (2.0 * dt);
  d.linear_acceleration = (c0 - 2.0 * c1 + c2) / (dt * dt);
  auto spin = [dt](const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {  // angular velocity from a to b
    const Eigen::AngleAxisd delta(b.linear() * a.linear().transpose());
    return Eigen::Vector3d(delta.axis() * delta.angle() / dt);
  };
  const Eigen::Vector3d w_late = spin(w_t1, w_t), w_early = spin(w_t2, w_t1);  // at t-1/2 and t-3/2
  d.angular_velocity = 1.5 * w_late - 0.5 * w_early;
  d.angular_acceleration = (w_late - w_early) / dt;
  const Eigen::Matrix3d R = w_t.linear();
  d.inertia_world = R * mass.inertia * R.transpose();
  const Eigen::Vector3d g = options.gravity_m_s2 * gravity_direction;
  d.required_force = mass.mass_kg * (d.linear_acceleration - g);  // Eq. 6: sum F + m g - m a = 0
  d.required_torque = d.inertia_world * d.angular_acceleration +
                      d.angular_velocity.cross(d.inertia_world * d.angular_velocity);  // Eq. 8
  return d;
}

}  // namespace hoi
