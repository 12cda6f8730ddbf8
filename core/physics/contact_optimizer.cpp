#include "physics/contact_optimizer.h"

#include <ceres/ceres.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "io/error.h"
#include "physics/nonnegative_quadratic.h"

namespace hoi {
namespace {

constexpr int kCoefficientCount = 4 * kFingerCount;
using CoefficientMatrix = Eigen::Matrix<double, kCoefficientCount, kCoefficientCount>;
using CoefficientVector = Eigen::Matrix<double, kCoefficientCount, 1>;

// E_f and E_m (Eqs. 6-8) are linear in the cone coefficients: the root of their weighted sum is
// |J f - b|, column e of tip i being sqrt(w_f) x_e over sqrt(w_m) (p_i - c_o) x x_e.
struct WrenchSystem {
  Eigen::Matrix<double, 6, kCoefficientCount> J;
  Eigen::Matrix<double, 6, 1> b;
};

WrenchSystem wrenchSystem(const std::array<FrictionConeBasis, kFingerCount>& cones,
                          const std::array<Eigen::Vector3d, kFingerCount>& levers, const ObjectDynamics& dynamics,
                          const ContactOptimizerOptions& options) {
  const double sqrt_wf = std::sqrt(options.weight_force), sqrt_wm = std::sqrt(options.weight_torque);
  WrenchSystem w;
  for (int i = 0; i < kFingerCount; ++i)
    for (int e = 0; e < 4; ++e) {
      w.J.block<3, 1>(0, 4 * i + e) = sqrt_wf * cones[i].col(e);
      w.J.block<3, 1>(3, 4 * i + e) = sqrt_wm * levers[i].cross(cones[i].col(e));
    }
  w.b << sqrt_wf * dynamics.required_force, sqrt_wm * dynamics.required_torque;
  return w;
}

// d~ at its minimum for a tip's forces. Only E_tac and E_smo (Eqs. 10-11) depend on d~, and for
// given forces they are a quadratic in it, w_tac |f|^2 d~^2 + w_smo (d~ - d)^2, least at
// d~ = w_smo d / (w_smo + w_tac |f|^2). That lies in [0, d]: d~ >= 0 holds by itself, and no tip is
// moved further from the surface than the kinematics put it. A tip that pushes nothing keeps d.
double distanceAtMinimum(double kinematic_distance, double force_squared_norm, const ContactOptimizerOptions& o) {
  const double denominator = o.weight_smooth + o.weight_tactile * force_squared_norm;
  return denominator > 0.0 ? o.weight_smooth * kinematic_distance / denominator : kinematic_distance;
}

// Eq. 5 for the cone coefficients f, each d~ at its minimum.
double reducedEnergy(const WrenchSystem& wrench, const Eigen::VectorXd& f, const std::array<double, kFingerCount>& d,
                     const ContactOptimizerOptions& o) {
  double energy = (wrench.J * f - wrench.b).squaredNorm();
  for (int i = 0; i < kFingerCount; ++i) {
    const double s = f.segment<4>(4 * i).squaredNorm();
    const double d_tilde = distanceAtMinimum(d[i], s, o);
    energy += o.weight_regularization * s + o.weight_tactile * d_tilde * d_tilde * s +
              o.weight_smooth * (d_tilde - d[i]) * (d_tilde - d[i]);
  }
  return energy;
}

// The exact minimiser over f >= 0 of E_f + E_m + sum_i ridge_i |f_i|^2, the tips outside `pushing`
// held at f_i = 0. JtJ and Jtb: the wrench system's normal equations.
Eigen::VectorXd leastForces(const CoefficientMatrix& JtJ, const CoefficientVector& Jtb,
                            const std::array<double, kFingerCount>& ridge, const std::array<bool, kFingerCount>& pushing) {
  CoefficientMatrix H = JtJ;
  std::vector<bool> free(kCoefficientCount);
  for (int i = 0; i < kFingerCount; ++i)
    for (int e = 0; e < 4; ++e) {
      H(4 * i + e, 4 * i + e) += ridge[i];
      free[4 * i + e] = pushing[i];
    }
  return minimizeNonNegativeQuadratic(H, Jtb, free);
}

// Ceres residuals of the same energy, for the Levenberg-Marquardt finish. WrenchResidual: Eqs. 6-8.
class WrenchResidual : public ceres::SizedCostFunction<6, 4, 4, 4, 4, 4> {
 public:
  explicit WrenchResidual(const WrenchSystem& system) : system_(system) {}

  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    Eigen::Map<Eigen::Matrix<double, 6, 1>> r(residuals);
    r = -system_.b;
    for (int i = 0; i < kFingerCount; ++i)
      r += system_.J.block<6, 4>(0, 4 * i) * Eigen::Map<const Eigen::Vector4d>(parameters[i]);
    if (jacobians)
      for (int i = 0; i < kFingerCount; ++i)
        if (jacobians[i]) {
          Eigen::Map<Eigen::Matrix<double, 6, 4, Eigen::RowMajor>> block(jacobians[i]);
          block = system_.J.block<6, 4>(0, 4 * i);
        }
    return true;
  }

 private:
  WrenchSystem system_;
};

// Eqs. 9-11 of one tip with d~ at its minimum: sqrt(w_reg) f over d h(|f|^2) f, with
// h(s) = sqrt(w_smo w_tac / (w_smo + w_tac s)), whose square sum is E_reg + E_tac + E_smo there.
class TipForceResidual : public ceres::SizedCostFunction<8, 4> {
 public:
  TipForceResidual(const ContactOptimizerOptions& o, double kinematic_distance)
      : sqrt_wreg_(std::sqrt(o.weight_regularization)),
        wtac_(o.weight_tactile),
        wsmo_(o.weight_smooth),
        kinematic_distance_(kinematic_distance) {}

  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    const Eigen::Map<const Eigen::Vector4d> f(parameters[0]);
    const double product = wsmo_ * wtac_;
    const double a = wsmo_ + wtac_ * f.squaredNorm();
    const double h = product > 0.0 ? std::sqrt(product / a) : 0.0;
    Eigen::Map<Eigen::Matrix<double, 8, 1>> r(residuals);
    r.head<4>() = sqrt_wreg_ * f;
    r.tail<4>() = kinematic_distance_ * h * f;
    if (jacobians && jacobians[0]) {
      Eigen::Map<Eigen::Matrix<double, 8, 4, Eigen::RowMajor>> J(jacobians[0]);
      J.topRows<4>() = sqrt_wreg_ * Eigen::Matrix4d::Identity();
      // d(h f)/df = h (I - (w_tac / a) f f^T)
      const double shrink = product > 0.0 ? wtac_ / a : 0.0;
      J.bottomRows<4>() = kinematic_distance_ * h * (Eigen::Matrix4d::Identity() - shrink * f * f.transpose());
    }
    return true;
  }

 private:
  double sqrt_wreg_, wtac_, wsmo_, kinematic_distance_;
};

// Levenberg-Marquardt on Eq. 5 (d~ eliminated), bounds f >= 0, from f. Returns its iterations.
int finishWithLevenbergMarquardt(const WrenchSystem& wrench, const std::array<double, kFingerCount>& d,
                                 const std::array<bool, kFingerCount>& eligible, const ContactOptimizerOptions& options,
                                 std::array<Eigen::Vector4d, kFingerCount>& f) {
  ceres::Problem problem;
  problem.AddResidualBlock(new WrenchResidual(wrench), nullptr, f[0].data(), f[1].data(), f[2].data(), f[3].data(),
                           f[4].data());
  for (int i = 0; i < kFingerCount; ++i) {
    problem.AddResidualBlock(new TipForceResidual(options, d[i]), nullptr, f[i].data());
    for (int e = 0; e < 4; ++e) problem.SetParameterLowerBound(f[i].data(), e, 0.0);  // f_i >= 0
    if (!eligible[i]) problem.SetParameterBlockConstant(f[i].data());
  }
  ceres::Solver::Options solver;
  solver.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  solver.linear_solver_type = ceres::DENSE_NORMAL_CHOLESKY;
  solver.max_num_iterations = options.max_iterations;
  solver.num_threads = 1;
  solver.logging_type = ceres::SILENT;
  solver.function_tolerance = 1e-10;
  solver.gradient_tolerance = 1e-12;
  solver.parameter_tolerance = 1e-10;
  ceres::Solver::Summary summary;
  ceres::Solve(solver, &problem, &summary);
  return static_cast<int>(summary.iterations.size());
}

}  // namespace

ContactOptimizationResult optimizeContacts(const std::array<TipContactCandidate, kFingerCount>& candidates,
                                           const ObjectDynamics& dynamics, const ContactOptimizerOptions& options,
                                           const std::array<bool, kFingerCount>* left_out) {
  for (int i = 0; i < kFingerCount; ++i)
    if (!candidates[i].surface_point.allFinite() || !candidates[i].push_normal.allFinite() ||
        !std::isfinite(candidates[i].distance_m))
      throw InputError("contact candidate " + fingerNames()[i], "is NaN", "check the hand pose and object pose");
  if (!dynamics.required_force.allFinite() || !dynamics.required_torque.allFinite())
    throw InputError("object dynamics", "is NaN", "check the object poses");

  const double unit = options.distance_unit_m;
  std::array<FrictionConeBasis, kFingerCount> cones;
  std::array<Eigen::Vector3d, kFingerCount> levers;
  std::array<double, kFingerCount> d;  // kinematic distances, in the energy's unit
  std::array<bool, kFingerCount> eligible;
  for (int i = 0; i < kFingerCount; ++i) {
    cones[i] = frictionConeBasis(candidates[i].push_normal, options.friction_mu);
    levers[i] = candidates[i].surface_point - dynamics.centre_of_mass;
    d[i] = candidates[i].distance_m / unit;
    eligible[i] = candidates[i].distance_m <= options.max_candidate_distance_m && !(left_out && (*left_out)[i]);
  }
  const WrenchSystem wrench = wrenchSystem(cones, levers, dynamics, options);
  const CoefficientMatrix JtJ = wrench.J.transpose() * wrench.J;
  const CoefficientVector Jtb = wrench.J.transpose() * wrench.b;

  std::array<double, kFingerCount> ridge;
  ridge.fill(options.weight_regularization);
  Eigen::VectorXd f = Eigen::VectorXd::Zero(kCoefficientCount);
  double energy = reducedEnergy(wrench, f, d, options);
  int iterations = 0;
  if (options.contact_set_search) {
    // 1. The best contact set. Eq. 5 is not convex: a tip either comes into contact (d~ near 0, at a
    // cost of up to w_smo d^2) or stays where it is and pushes nothing, and a local method keeps
    // whichever it starts with. For every set of the tips more than one unit off the surface (the
    // nearer ones always take part: each costs at most w_smo), the exact least forces with that set
    // in contact (ridge w_reg), scored by Eq. 5 itself.
    std::vector<int> off_surface;
    std::array<bool, kFingerCount> touching{};
    for (int i = 0; i < kFingerCount; ++i) {
      touching[i] = eligible[i] && d[i] <= 1.0;
      if (eligible[i] && !touching[i]) off_surface.push_back(i);
    }
    for (unsigned set = 0; set < (1u << off_surface.size()); ++set) {
      std::array<bool, kFingerCount> pushing = touching;
      for (std::size_t k = 0; k < off_surface.size(); ++k) pushing[off_surface[k]] = (set >> k) & 1u;
      const Eigen::VectorXd forces = leastForces(JtJ, Jtb, ridge, pushing);
      const double forces_energy = reducedEnergy(wrench, forces, d, options);
      if (forces_energy < energy) {
        energy = forces_energy;
        f = forces;
      }
    }
  } else {
    // 1. The paper's solve: Levenberg-Marquardt from the kinematic state, f = 0 (and so d~ = d). It
    // keeps the contacts the kinematics suggest: a tip far off the surface meets a ridge of
    // w_tac d^2 and pushes little.
    std::array<Eigen::Vector4d, kFingerCount> start;
    for (auto& s : start) s.setZero();
    iterations = finishWithLevenbergMarquardt(wrench, d, eligible, options, start);
    for (int i = 0; i < kFingerCount; ++i) f.segment<4>(4 * i) = start[i].cwiseMax(0.0);
    energy = reducedEnergy(wrench, f, d, options);
  }

  // 2. Alternate the exact d~ for the forces and the exact forces for the d~ (E_tac is then a ridge
  // w_tac d~_i^2 on tip i). Each step majorises and minimises Eq. 5, so the energy falls
  // monotonically to a stationary point.
  bool settled = false;
  int alternations = 0;
  while (!settled && alternations < options.max_alternations) {
    ++alternations;
    for (int i = 0; i < kFingerCount; ++i) {
      const double distance = distanceAtMinimum(d[i], f.segment<4>(4 * i).squaredNorm(), options);
      ridge[i] = options.weight_regularization + options.weight_tactile * distance * distance;
    }
    const Eigen::VectorXd next = leastForces(JtJ, Jtb, ridge, eligible);
    const double next_energy = reducedEnergy(wrench, next, d, options);
    settled = !(next_energy < energy - 1e-10 * (1.0 + energy));
    if (next_energy < energy) {
      energy = next_energy;
      f = next;
    }
  }

  // 3. Levenberg-Marquardt only where the alternations stopped short. Started on a stationary point
  // its bound-projected steps find nothing and cost 0.4 ms, and away from one they crawl
  // (docs/method.md, "Solving Eq. 5").
  std::array<Eigen::Vector4d, kFingerCount> tip_forces;
  for (int i = 0; i < kFingerCount; ++i) tip_forces[i] = f.segment<4>(4 * i);
  if (!settled) iterations += finishWithLevenbergMarquardt(wrench, d, eligible, options, tip_forces);

  ContactOptimizationResult result;
  result.alternations = alternations;
  result.iterations = iterations;
  Eigen::Vector3d total_force = Eigen::Vector3d::Zero(), total_torque = Eigen::Vector3d::Zero();
  for (int i = 0; i < kFingerCount; ++i) {
    OptimizedContact& c = result.contacts[i];
    c.cone = cones[i];
    c.cone_coefficients = tip_forces[i].cwiseMax(0.0);
    c.force = c.cone * c.cone_coefficients;
    c.normal_force_n = candidates[i].push_normal.dot(c.force);
    const double d_tilde = distanceAtMinimum(d[i], c.cone_coefficients.squaredNorm(), options);
    c.distance_before_m = candidates[i].distance_m;
    c.distance_after_m = d_tilde * unit;
    c.refined_tip = candidates[i].surface_point - c.distance_after_m * candidates[i].push_normal;  // off the surface
    total_force += c.force;
    total_torque += levers[i].cross(c.force);
    result.energies.regularization += options.weight_regularization * c.cone_coefficients.squaredNorm();
    result.energies.tactile += options.weight_tactile * d_tilde * d_tilde * c.cone_coefficients.squaredNorm();
    result.energies.smooth += options.weight_smooth * (d_tilde - d[i]) * (d_tilde - d[i]);
  }
  result.residual_force = total_force - dynamics.required_force;
  result.residual_torque = total_torque - dynamics.required_torque;
  result.energies.force = options.weight_force * result.residual_force.squaredNorm();
  result.energies.torque = options.weight_torque * result.residual_torque.squaredNorm();
  return result;
}

std::array<TipChoice, kFingerCount> explainContactChoice(const std::array<TipContactCandidate, kFingerCount>& candidates,
                                                         const ObjectDynamics& dynamics, const ContactOptimizerOptions& options) {
  const ContactEnergies solution = optimizeContacts(candidates, dynamics, options).energies;
  std::array<TipChoice, kFingerCount> choices;
  for (int i = 0; i < kFingerCount; ++i) {
    std::array<bool, kFingerCount> left_out{};
    left_out[i] = true;
    choices[i].with_tip = solution;
    choices[i].without_tip = optimizeContacts(candidates, dynamics, options, &left_out).energies;
  }
  return choices;
}

}  // namespace hoi
