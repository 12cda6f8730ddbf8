#include "widgets/physics_overlay.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "physics/friction_cone.h"
#include "pipeline/frame_result.h"
#include "widgets/finger_palette.h"

namespace hoi {

PhysicsOverlay physicsOverlayOf(const FrameResult& r, const PhysicsOverlayInputs& in) {
  PhysicsOverlay overlay;
  overlay.friction_mu = in.friction_mu;
  for (int f = 0; f < kFingerCount; ++f) {
    const TipResult& t = r.tips[f];
    ContactOverlay c;
    c.finger = f;
    c.candidate = r.physics_active && t.candidate.distance_m <= in.max_candidate_distance_m;
    c.surface_point = t.candidate.surface_point;
    c.outward_normal = -t.candidate.push_normal;
    c.tip_before = t.candidate.tip_point;
    c.tip_after = t.final_tip;
    c.force_n = t.optimized.force;
    c.normal_force_n = t.optimized.normal_force_n;
    c.cone_margin = frictionConeMargin(t.optimized.force, t.candidate.push_normal, in.friction_mu);
    c.distance_before_m = t.candidate.distance_m;
    c.distance_after_m = t.optimized.distance_after_m;
    c.final_distance_m = t.final_distance_m;
    c.confidence = t.confidence.confidence;
    c.slide_branch = slideBranchName(t.slide.branch);
    overlay.contacts.push_back(c);
  }
  for (const SupportResult& support : r.supports) {
    ContactOverlay c;
    c.finger = -1;
    c.candidate = true;
    c.surface_point = support.contact.point_m;
    c.outward_normal = -support.contact.push_normal;
    c.force_n = support.optimized.force;
    c.normal_force_n = support.optimized.normal_force_n;
    c.cone_margin = frictionConeMargin(support.optimized.force, support.contact.push_normal, in.friction_mu);
    overlay.supports.push_back(c);
  }
  if (in.has_object_model && r.physics_active) {  // Eq. 4 of the model the run used
    overlay.has_dynamics = true;
    overlay.centre_of_mass = r.object_pose * in.centre_of_mass_object;
    overlay.gravity_force_n = in.object_mass_kg * in.gravity_m_s2 * r.gravity_direction;
    overlay.residual_force_n = r.residual_force_n;
    overlay.residual_torque_nm = r.residual_torque_nm;
  }
  for (const FrameResult* ghost : in.ghosts)
    if (ghost)
      for (const TipResult& t : ghost->tips)
        if (t.optimized.force.norm() > 1e-6) overlay.ghost_forces.emplace_back(t.candidate.surface_point, t.optimized.force);
  return overlay;
}

namespace {

// Any unit vector orthogonal to n.
Eigen::Vector3d orthogonal(const Eigen::Vector3d& n) {
  const Eigen::Vector3d a = std::abs(n.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  return n.cross(a).normalized();
}

// Green well inside the cone, through yellow, to red on (or beyond) its boundary.
std::array<double, 4> marginColour(double margin, double mu) {
  const double s = std::clamp(margin / std::max(1e-6, std::atan(mu)), 0.0, 1.0);  // margin in radians
  return {1.0 - s, 0.35 + 0.6 * s, 0.15, 1.0};
}

constexpr std::array<double, 4> kTableColour{0.75, 0.6, 0.4, 1.0};
constexpr std::array<double, 4> kBeforeColour{0.6, 0.6, 0.6, 1.0};
constexpr std::array<double, 4> kAfterColour{1.0, 1.0, 1.0, 1.0};
constexpr std::array<double, 4> kGhostColour{0.5, 0.5, 0.7, 1.0};
constexpr std::array<double, 4> kGravityColour{0.95, 0.85, 0.2, 1.0};
constexpr std::array<double, 4> kResidualForceColour{0.95, 0.3, 0.9, 1.0};
constexpr std::array<double, 4> kResidualTorqueColour{0.3, 0.9, 0.95, 1.0};
constexpr double kConeHeightM = 0.015;
constexpr double kTorqueArrowGain = 10.0;  // N m drawn 10x longer than N, to be seen

std::array<double, 3> rgbOf(const std::array<double, 4>& rgba) { return {rgba[0], rgba[1], rgba[2]}; }

}  // namespace

PhysicsGeometry physicsGeometry(const PhysicsOverlay& overlay, const PhysicsLayers& layers, double metres_per_newton) {
  PhysicsGeometry out;
  const double s = metres_per_newton;
  const auto segment = [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b, const std::array<double, 4>& rgba) {
    out.segments.push_back({a, b, rgba});
  };
  const auto point = [&](const Eigen::Vector3d& at, const std::array<double, 4>& rgba) {
    out.points.push_back({at, rgbOf(rgba)});
  };
  // The four-edge cone of the forces a contact may apply (apex at p_i, axis along the outward
  // normal, the pusher's side, radius mu x height) and the force on the object, ending at p_i.
  const auto coneAndForce = [&](const ContactOverlay& c, const std::array<double, 4>& colour) {
    if (layers.cones && c.outward_normal.norm() > 0.5) {
      const Eigen::Vector3d n = c.outward_normal.normalized(), t1 = orthogonal(n), t2 = n.cross(t1);
      const Eigen::Vector3d centre = c.surface_point + kConeHeightM * n;
      const double radius = overlay.friction_mu * kConeHeightM;
      const Eigen::Vector3d rim[4] = {centre + radius * t1, centre + radius * t2, centre - radius * t1,
                                      centre - radius * t2};
      for (int e = 0; e < 4; ++e) {
        segment(c.surface_point, rim[e], colour);
        segment(rim[e], rim[(e + 1) % 4], colour);
      }
    }
    if (layers.forces && c.force_n.norm() > 1e-6) {
      const std::array<double, 4> margin = marginColour(c.cone_margin, overlay.friction_mu);
      segment(c.surface_point - s * c.force_n, c.surface_point, margin);
      point(c.surface_point, margin);
    }
  };
  for (const ContactOverlay& c : overlay.supports) coneAndForce(c, kTableColour);
  for (const ContactOverlay& c : overlay.contacts) {
    if (c.finger < 0 || c.finger >= kFingerCount || !layers.fingers[c.finger]) continue;
    const std::array<double, 3> rgb = fingerRgb(c.finger);
    if (layers.distances) {
      segment(c.tip_before, c.surface_point, kBeforeColour);  // d_i (kinematic)
      segment(c.tip_after, c.surface_point, kAfterColour);    // after the IK
      point(c.tip_before, kBeforeColour);
    }
    if (!c.candidate) continue;
    coneAndForce(c, {rgb[0], rgb[1], rgb[2], 1.0});
    if (layers.labels) {
      char text[160];
      std::snprintf(text, sizeof text, "%s F_N %.2f N  d %.1f -> %.1f mm  C %.2f", c.slide_branch.c_str(),
                    c.normal_force_n, 1000 * c.distance_before_m, 1000 * c.final_distance_m, c.confidence);
      out.labels.push_back({c.finger, text, c.surface_point + 0.02 * c.outward_normal, rgb});
    }
  }
  if (layers.ghost)
    for (const auto& [at, force] : overlay.ghost_forces) segment(at - s * force, at, kGhostColour);
  if (layers.dynamics && overlay.has_dynamics) {
    const Eigen::Vector3d& c = overlay.centre_of_mass;
    point(c, kAfterColour);
    segment(c, c + s * overlay.gravity_force_n, kGravityColour);
    if (overlay.residual_force_n.norm() > 1e-6) segment(c, c + s * overlay.residual_force_n, kResidualForceColour);
    if (overlay.residual_torque_nm.norm() > 1e-9)
      segment(c, c + kTorqueArrowGain * s * overlay.residual_torque_nm, kResidualTorqueColour);
  }
  return out;
}

}  // namespace hoi
