#include "physics/physics_options.h"

#include <cmath>
#include <string>

#include "io/error.h"

namespace hoi {
namespace {
void check(double v, double lo, double hi, const char* name) { requireInRange(v, lo, hi, name); }
}  // namespace

void ContactStatusOptions::validate() const { check(tip_surface_samples, 4, 4096, "contact.tip_surface_samples"); }
void ObjectDynamicsOptions::validate() const {
  check(object_mass_kg, 1e-3, 100.0, "dynamics.object_mass_kg");
  check(gravity_m_s2, 0.0, 100.0, "dynamics.gravity_m_s2");
  check(activation_motion_m, 0.0, 1.0, "dynamics.activation_motion_m");
  check(activation_rotation_rad, 0.0, 7.0, "dynamics.activation_rotation_rad");
  check(activation_window_frames, 1, 10000, "dynamics.activation_window_frames");
  check(support_tolerance_m, 0.0, 1.0, "dynamics.support_tolerance_m");
}
void ContactOptimizerOptions::validate() const {
  check(friction_mu, 0.0, 5.0, "optimizer.friction_mu");
  check(weight_force, 0.0, 1e6, "optimizer.weight_force");
  check(weight_torque, 0.0, 1e6, "optimizer.weight_torque");
  check(weight_regularization, 0.0, 1e6, "optimizer.weight_regularization");
  check(weight_tactile, 0.0, 1e6, "optimizer.weight_tactile");
  check(weight_smooth, 0.0, 1e6, "optimizer.weight_smooth");
  check(distance_unit_m, 1e-6, 1.0, "optimizer.distance_unit_m");
  check(max_candidate_distance_m, 0.0, 1.0, "optimizer.max_candidate_distance_m");
  check(max_alternations, 1, 1000, "optimizer.max_alternations");
  check(max_iterations, 1, 1000, "optimizer.max_iterations");
}
void ConfidenceOptions::validate() const {
  check(saturation_points, 1, 100000, "confidence.saturation_points");
  check(surface_band_m, 1e-5, 0.1, "confidence.surface_band_m");
}
void SlidePreventionOptions::validate() const {
  check(alpha, 0.0, 100.0, "slide.alpha");
  check(beta_m, 0.0, 1.0, "slide.beta_m");
  check(gamma, 0.0, 1.0, "slide.gamma");
}
void ContactEvaluationOptions::validate() const { check(contact_eps_m, 0.0, 0.1, "eval.contact_eps_m"); }

}  // namespace hoi
