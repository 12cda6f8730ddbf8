#include "physics/contact_optimizer.h"

#include <ceres/ceres.h>

#include <algorithm>
#include <cmath>

#include "io/error.h"

namespace hoi {
namespace {

// E_f and E_m (Eqs. 6-8) over the five tips' cone coefficients. Both are linear in the f_i, so the
// residual is J f - b with a constant J: column e of tip i is sqrt(w_f) x_e over sqrt(w_m) (p_i - c_o) x x_e.
class WrenchResidual : public ceres::SizedCostFunction<6, 4, 4, 4, 4, 4> {
 public:
  WrenchResidual(const std::array<FrictionConeBasis, kFingerCount>& cones,
                 const std::array<Eigen::Vector3d, kFingerCount>& levers, const Eigen::Vector3d& required_force,
                 const Eigen::Vector3d& required_torque, double sqrt_wf, double sqrt_wm) {
    for (int i = 0; i < kFingerCount; ++i)
      for (int e = 0; e < 4; ++e) {
        jacobian_[i].block<3, 1>(0, e) = sqrt_wf * cones[i].col(e);
        jacobian_[i].block<3, 1>(3, e) = sqrt_wm * levers[i].cross(cones[i].col(e));
      }
    target_ << sqrt_wf * required_force, sqrt_wm * required_torque;
  }

  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    Eigen::Map<Eigen::Matrix<double, 6, 1>> r(residuals);
    r = -target_;
    for (int i = 0; i < kFingerCount; ++i) r += jacobian_[i] * Eigen::Map<const Eigen::Vector4d>(parameters[i]);
    if (jacobians)
      for (int i = 0; i < kFingerCount; ++i)
        if (jacobians[i]) {
          Eigen::Map<Eigen::Matrix<double, 6, 4, Eigen::RowMajor>> block(jacobians[i]);
          block = jacobian_[i];
        }
    return true;
  }

 private:
  std::array<Eigen::Matrix<double, 6, 4>, kFingerCount> jacobian_;
  Eigen::Matrix<double, 6, 1> target_;
};

// E_reg and E_tac (Eqs. 9-10) of one tip: sqrt(w_reg) f and sqrt(w_tac) d~ f.
class TipForceResidual : public ceres::SizedCostFunction<8, 4, 1> {
 public:
  TipForceResidual(double sqrt_wreg, double sqrt_wtac) : sqrt_wreg_(sqrt_wreg), sqrt_wtac_(sqrt_wtac) {}

  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    const double* f = parameters[0];
    const double d = parameters[1][0];
    for (int e = 0; e < 4; ++e) {
      residuals[e] = sqrt_wreg_ * f[e];
      residuals[4 + e] = sqrt_wtac_ * d * f[e];
    }
    if (jacobians && jacobians[0]) {
      Eigen::Map<Eigen::Matrix<double, 8, 4, Eigen::RowMajor>> J(jacobians[0]);
      J.setZero();
      J.topRows<4>().diagonal().setConstant(sqrt_wreg_);
      J.bottomRows<4>().diagonal().setConstant(sqrt_wtac_ * d);
    }
    if (jacobians && jacobians[1]) {
      for (int e = 0; e < 4; ++e) {
        jacobians[1][e] = 0.0;
        jacobians[1][4 + e] = sqrt_wtac_ * f[e];
      }
    }
    return true;
  }

 private:
  double sqrt_wreg_, sqrt_wtac_;
};

// E_smo (Eq. 11): sqrt(w_smo) (d~ - d), distances in the energy's unit.
class SmoothResidual : public ceres::SizedCostFunction<1, 1> {
 public:
  SmoothResidual(double sqrt_wsmo, double kinematic_distance) : sqrt_wsmo_(sqrt_wsmo), kinematic_distance_(kinematic_distance) {}

  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    residuals[0] = sqrt_wsmo_ * (parameters[0][0] - kinematic_distance_);
    if (jacobians && jacobians[0]) jacobians[0][0] = sqrt_wsmo_;
    return true;
  }

 private:
  double sqrt_wsmo_, kinematic_distance_;
};

}  // namespace

ContactOptimizationResult optimizeContacts(const std::array<TipContactCandidate, kFingerCount>& candidates,
                                           const ObjectDynamics& dynamics, const ContactOptimizerOptions& options) {
  for (int i = 0; i < kFingerCount; ++i)
    if (!candidates[i].surface_point.allFinite() || !candidates[i].push_normal.allFinite() ||
        !std::isfinite(candidates[i].distance_m))
      throw InputError("contact candidate " + fingerNames()[i], "is NaN", "check the hand pose and object pose");
  if (!dynamics.required_force.allFinite() || !dynamics.required_torque.allFinite())
    throw InputError("object dynamics", "is NaN", "check the object poses");

  const double unit = options.distance_unit_m;
  std::array<FrictionConeBasis, kFingerCount> cones;
  std::array<Eigen::Vector3d, kFingerCount> levers;
  for (int i = 0; i < kFingerCount; ++i) {
    cones[i] = frictionConeBasis(candidates[i].push_normal, options.friction_mu);
    levers[i] = candidates[i].surface_point - dynamics.centre_of_mass;
  }

  std::array<Eigen::Vector4d, kFingerCount> f;
  std::array<double, kFingerCount> d;
  // Start from an even share of the required force and the kinematic distances.
  const double share = dynamics.required_force.norm() / (kFingerCount * 4.0);
  for (int i = 0; i < kFingerCount; ++i) {
    f[i].setConstant(share);
    d[i] = candidates[i].distance_m / unit;
  }
  ceres::Problem problem;
  problem.AddResidualBlock(new WrenchResidual(cones, levers, dynamics.required_force, dynamics.required_torque,
                                              std::sqrt(options.weight_force), std::sqrt(options.weight_torque)),
                           nullptr, f[0].data(), f[1].data(), f[2].data(), f[3].data(), f[4].data());
  for (int i = 0; i < kFingerCount; ++i) {
    problem.AddResidualBlock(
        new TipForceResidual(std::sqrt(options.weight_regularization), std::sqrt(options.weight_tactile)), nullptr,
        f[i].data(), &d[i]);
    problem.AddResidualBlock(new SmoothResidual(std::sqrt(options.weight_smooth), candidates[i].distance_m / unit),
                             nullptr, &d[i]);
    for (int e = 0; e < 4; ++e) problem.SetParameterLowerBound(f[i].data(), e, 0.0);  // f_i >= 0
    problem.SetParameterLowerBound(&d[i], 0, 0.0);                                      // d~_i >= 0
    if (candidates[i].distance_m > options.max_candidate_distance_m) {
      f[i].setZero();
      problem.SetParameterBlockConstant(f[i].data());
      problem.SetParameterBlockConstant(&d[i]);
    }
  }
  ceres::Solver::Options solver;
  solver.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  solver.linear_solver_type = ceres::DENSE_NORMAL_CHOLESKY;
  solver.max_num_iterations = options.max_iterations;
  solver.num_threads = 1;
  solver.logging_type = ceres::SILENT;
  solver.function_tolerance = 1e-8;
  solver.gradient_tolerance = 1e-10;
  solver.parameter_tolerance = 1e-8;
  ceres::Solver::Summary summary;
  ceres::Solve(solver, &problem, &summary);

  // Only E_tac and E_smo depend on d~, and for the final forces they are a quadratic in each d~_i:
  // w_tac d~^2 |f|^2 + w_smo (d~ - d)^2, least at d~ = w_smo d / (w_smo + w_tac |f|^2), which lies in
  // [0, d]. Take that exact minimum. The LM's last iterate can leave d~ where a tip that ends up
  // pushing nothing no longer pulls it back (w_smo is small): handletoy, perturbed-gt, cso had 172 of
  // 1342 tip-frames with d~ more than 5 mm beyond d, and the IK then pushed those fingers away.
  for (int i = 0; i < kFingerCount; ++i) {
    if (candidates[i].distance_m > options.max_candidate_distance_m) continue;
    const double f2 = f[i].cwiseMax(0.0).squaredNorm();
    const double kinematic = candidates[i].distance_m / unit;
    const double denominator = options.weight_smooth + options.weight_tactile * f2;
    d[i] = denominator > 0.0 ? options.weight_smooth * kinematic / denominator : std::clamp(d[i], 0.0, kinematic);
  }

  ContactOptimizationResult result;
  result.iterations = static_cast<int>(summary.iterations.size());
  Eigen::Vector3d total_force = Eigen::Vector3d::Zero(), total_torque = Eigen::Vector3d::Zero();
  for (int i = 0; i < kFingerCount; ++i) {
    OptimizedContact& c = result.contacts[i];
    c.cone = cones[i];
    c.cone_coefficients = f[i].cwiseMax(0.0);
    c.force = c.cone * c.cone_coefficients;
    c.normal_force_n = candidates[i].push_normal.dot(c.force);
    c.distance_before_m = candidates[i].distance_m;
    c.distance_after_m = std::max(0.0, d[i]) * unit;
    c.refined_tip = candidates[i].surface_point - c.distance_after_m * candidates[i].push_normal;  // off the surface
    total_force += c.force;
    total_torque += levers[i].cross(c.force);
    result.energies.regularization += options.weight_regularization * c.cone_coefficients.squaredNorm();
    result.energies.tactile += options.weight_tactile * std::pow(d[i], 2) * c.cone_coefficients.squaredNorm();
    result.energies.smooth += options.weight_smooth * std::pow(d[i] - candidates[i].distance_m / unit, 2);
  }
  result.residual_force = total_force - dynamics.required_force;
  result.residual_torque = total_torque - dynamics.required_torque;
  result.energies.force = options.weight_force * result.residual_force.squaredNorm();
  result.energies.torque = options.weight_torque * result.residual_torque.squaredNorm();
  return result;
}

}  // namespace hoi
