#include "physics/contact_optimizer.h"

#include <ceres/ceres.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "base/error.h"
#include "physics/nonnegative_quadratic.h"

namespace hoi {
namespace {

// The contacts of one solve: the five tips, then the supports. The matrices have a fixed capacity
// (no heap for them).
constexpr int kMaxContacts = kFingerCount + kMaxSupportContacts;
constexpr int kMaxCoefficients = 4 * kMaxContacts;
static_assert(kMaxCoefficients <= kMaxNonNegativeUnknowns, "the exact force solve takes every coefficient");
using CoefficientMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxCoefficients, kMaxCoefficients>;
using CoefficientVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxCoefficients, 1>;
using WrenchMatrix = Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, kMaxCoefficients>;

// A support is a contact at distance 0 that never moves: E_tac and E_smo (Eqs. 10-11) vanish for it
// and E_reg (Eq. 9) weighs its force like a tip's.
struct ContactSet {
  std::vector<FrictionConeBasis> cones;
  std::vector<Eigen::Vector3d> levers;  // p_i - c_o
  std::vector<double> d;                // kinematic distances, in the energy's unit (supports 0)
  std::vector<bool> eligible;           // free to push
  int size() const { return static_cast<int>(d.size()); }
  int coefficients() const { return 4 * size(); }
};

// E_f and E_m (Eqs. 6-8) are linear in the cone coefficients: the root of their weighted sum is
// |J f - b|, column e of contact i being sqrt(w_f) x_e over sqrt(w_m) (p_i - c_o) x x_e.
struct WrenchSystem {
  WrenchMatrix J;
  Eigen::Matrix<double, 6, 1> b;
};

WrenchSystem wrenchSystem(const ContactSet& contacts, const ObjectDynamics& dynamics, const ContactOptimizerOptions& options) {
  const double sqrt_wf = std::sqrt(options.weight_force), sqrt_wm = std::sqrt(options.weight_torque);
  WrenchSystem w;
  w.J.resize(6, contacts.coefficients());
  for (int i = 0; i < contacts.size(); ++i)
    for (int e = 0; e < 4; ++e) {
      w.J.block<3, 1>(0, 4 * i + e) = sqrt_wf * contacts.cones[i].col(e);
      w.J.block<3, 1>(3, 4 * i + e) = sqrt_wm * contacts.levers[i].cross(contacts.cones[i].col(e));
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
double reducedEnergy(const WrenchSystem& wrench, const CoefficientVector& f, const ContactSet& contacts,
                     const ContactOptimizerOptions& o) {
  double energy = (wrench.J * f - wrench.b).squaredNorm();
  for (int i = 0; i < contacts.size(); ++i) {
    const double s = f.segment<4>(4 * i).squaredNorm(), d = contacts.d[i];
    const double d_tilde = distanceAtMinimum(d, s, o);
    energy += o.weight_regularization * s + o.weight_tactile * d_tilde * d_tilde * s +
              o.weight_smooth * (d_tilde - d) * (d_tilde - d);
  }
  return energy;
}

// The exact minimiser over f >= 0 of E_f + E_m + sum_i ridge_i |f_i|^2, the contacts outside
// `pushing` held at f_i = 0. JtJ and Jtb: the wrench system's normal equations.
CoefficientVector leastForces(const CoefficientMatrix& JtJ, const CoefficientVector& Jtb, const std::vector<double>& ridge,
                              const std::vector<bool>& pushing) {
  CoefficientMatrix H = JtJ;
  std::vector<bool> free(static_cast<size_t>(JtJ.rows()));
  for (size_t i = 0; i < ridge.size(); ++i)
    for (int e = 0; e < 4; ++e) {
      H(4 * i + e, 4 * i + e) += ridge[i];
      free[4 * i + e] = pushing[i];
    }
  return minimizeNonNegativeQuadratic(H, Jtb, free);
}

// Ceres residuals of the same energy, for Levenberg-Marquardt. WrenchResidual: Eqs. 6-8, one
// parameter block of 4 cone coefficients per contact.
class WrenchResidual : public ceres::CostFunction {
 public:
  explicit WrenchResidual(const WrenchSystem& system) : system_(system) {
    set_num_residuals(6);
    for (int i = 0; i < system.J.cols() / 4; ++i) mutable_parameter_block_sizes()->push_back(4);
  }

  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    const int contacts = static_cast<int>(system_.J.cols() / 4);
    Eigen::Map<Eigen::Matrix<double, 6, 1>> r(residuals);
    r = -system_.b;
    for (int i = 0; i < contacts; ++i)
      r += system_.J.block<6, 4>(0, 4 * i) * Eigen::Map<const Eigen::Vector4d>(parameters[i]);
    if (jacobians)
      for (int i = 0; i < contacts; ++i)
        if (jacobians[i]) {
          Eigen::Map<Eigen::Matrix<double, 6, 4, Eigen::RowMajor>> block(jacobians[i]);
          block = system_.J.block<6, 4>(0, 4 * i);
        }
    return true;
  }

 private:
  WrenchSystem system_;
};

// Eqs. 9-11 of one contact with d~ at its minimum: sqrt(w_reg) f over d h(|f|^2) f, with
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
int finishWithLevenbergMarquardt(const WrenchSystem& wrench, const ContactSet& contacts,
                                 const ContactOptimizerOptions& options, std::vector<Eigen::Vector4d>& f) {
  ceres::Problem problem;
  std::vector<double*> blocks;
  for (auto& fi : f) blocks.push_back(fi.data());
  problem.AddResidualBlock(new WrenchResidual(wrench), nullptr, blocks);
  for (int i = 0; i < contacts.size(); ++i) {
    problem.AddResidualBlock(new TipForceResidual(options, contacts.d[i]), nullptr, f[i].data());
    for (int e = 0; e < 4; ++e) problem.SetParameterLowerBound(f[i].data(), e, 0.0);  // f_i >= 0
    if (!contacts.eligible[i]) problem.SetParameterBlockConstant(f[i].data());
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
                                           const std::array<bool, kFingerCount>* left_out,
                                           const std::vector<SupportContact>& supports) {
  for (int i = 0; i < kFingerCount; ++i)
    if (!candidates[i].surface_point.allFinite() || !candidates[i].push_normal.allFinite() ||
        !std::isfinite(candidates[i].distance_m))
      throw InputError("contact candidate " + fingerNames()[i], "is NaN", "check the hand pose and object pose");
  if (!dynamics.required_force.allFinite() || !dynamics.required_torque.allFinite())
    throw InputError("object dynamics", "is NaN", "check the object poses");
  if (static_cast<int>(supports.size()) > kMaxSupportContacts)
    throw InputError("support contacts", std::to_string(supports.size()) + " given",
                     "pass at most " + std::to_string(kMaxSupportContacts));
  for (const SupportContact& s : supports)
    if (!s.point_m.allFinite() || !s.push_normal.allFinite() || !(s.push_normal.norm() > 0.5))
      throw InputError("support contact", "is NaN or has no normal", "check the support plane and the object pose");

  const double unit = options.distance_unit_m;
  ContactSet contacts;
  for (int i = 0; i < kFingerCount; ++i) {
    contacts.cones.push_back(frictionConeBasis(candidates[i].push_normal, options.friction_mu));
    contacts.levers.push_back(candidates[i].surface_point - dynamics.centre_of_mass);
    contacts.d.push_back(candidates[i].distance_m / unit);
    contacts.eligible.push_back(candidates[i].distance_m <= options.max_candidate_distance_m &&
                                !(left_out && (*left_out)[i]));
  }
  for (const SupportContact& s : supports) {
    contacts.cones.push_back(frictionConeBasis(s.push_normal, options.friction_mu));
    contacts.levers.push_back(s.point_m - dynamics.centre_of_mass);
    contacts.d.push_back(0.0);
    contacts.eligible.push_back(true);
  }
  const int n = contacts.size();
  const WrenchSystem wrench = wrenchSystem(contacts, dynamics, options);
  const CoefficientMatrix JtJ = wrench.J.transpose() * wrench.J;
  const CoefficientVector Jtb = wrench.J.transpose() * wrench.b;

  std::vector<double> ridge(static_cast<size_t>(n), options.weight_regularization);
  CoefficientVector f = CoefficientVector::Zero(contacts.coefficients());
  double energy = reducedEnergy(wrench, f, contacts, options);
  int iterations = 0;
  if (options.contact_set_search) {
    // 1. The best contact set. Eq. 5 is not convex: a tip either comes into contact (d~ near 0, at a
    // cost of up to w_smo d^2) or stays where it is and pushes nothing, and a local method keeps
    // whichever it starts with. For every set of the tips more than one unit off the surface (the
    // nearer ones and the supports always take part: each costs at most w_smo), the exact least
    // forces with that set in contact (ridge w_reg), scored by Eq. 5 itself.
    std::vector<int> off_surface;
    std::vector<bool> touching(static_cast<size_t>(n));
    for (int i = 0; i < n; ++i) {
      touching[i] = contacts.eligible[i] && contacts.d[i] <= 1.0;
      if (contacts.eligible[i] && !touching[i]) off_surface.push_back(i);
    }
    for (unsigned set = 0; set < (1u << off_surface.size()); ++set) {
      std::vector<bool> pushing = touching;
      for (std::size_t k = 0; k < off_surface.size(); ++k) pushing[off_surface[k]] = (set >> k) & 1u;
      const CoefficientVector forces = leastForces(JtJ, Jtb, ridge, pushing);
      const double forces_energy = reducedEnergy(wrench, forces, contacts, options);
      if (forces_energy < energy) {
        energy = forces_energy;
        f = forces;
      }
    }
  } else {
    // 1. The paper's solve: Levenberg-Marquardt from the kinematic state, f = 0 (and so d~ = d). It
    // keeps the contacts the kinematics suggest: a tip far off the surface meets a ridge of
    // w_tac d^2 and pushes little.
    std::vector<Eigen::Vector4d> start(static_cast<size_t>(n), Eigen::Vector4d::Zero());
    iterations = finishWithLevenbergMarquardt(wrench, contacts, options, start);
    for (int i = 0; i < n; ++i) f.segment<4>(4 * i) = start[i].cwiseMax(0.0);
    energy = reducedEnergy(wrench, f, contacts, options);
  }

  // 2. Alternate the exact d~ for the forces and the exact forces for the d~ (E_tac is then a ridge
  // w_tac d~_i^2 on tip i). Each step majorises and minimises Eq. 5, so the energy falls
  // monotonically to a stationary point.
  bool settled = false;
  int alternations = 0;
  while (!settled && alternations < options.max_alternations) {
    ++alternations;
    for (int i = 0; i < n; ++i) {
      const double distance = distanceAtMinimum(contacts.d[i], f.segment<4>(4 * i).squaredNorm(), options);
      ridge[i] = options.weight_regularization + options.weight_tactile * distance * distance;
    }
    const CoefficientVector next = leastForces(JtJ, Jtb, ridge, contacts.eligible);
    const double next_energy = reducedEnergy(wrench, next, contacts, options);
    settled = !(next_energy < energy - 1e-10 * (1.0 + energy));
    if (next_energy < energy) {
      energy = next_energy;
      f = next;
    }
  }

  // 3. Levenberg-Marquardt only where the alternations stopped short. Started on a stationary point
  // its bound-projected steps find nothing and cost 0.4 ms, and away from one they crawl
  // (docs/method.md, "Solving Eq. 5").
  std::vector<Eigen::Vector4d> forces(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) forces[i] = f.segment<4>(4 * i);
  if (!settled) iterations += finishWithLevenbergMarquardt(wrench, contacts, options, forces);

  ContactOptimizationResult result;
  result.alternations = alternations;
  result.iterations = iterations;
  Eigen::Vector3d total_force = Eigen::Vector3d::Zero(), total_torque = Eigen::Vector3d::Zero();
  for (int i = 0; i < n; ++i) {
    OptimizedContact c;
    c.cone = contacts.cones[i];
    c.cone_coefficients = forces[i].cwiseMax(0.0);
    c.force = c.cone * c.cone_coefficients;
    const double d_tilde = distanceAtMinimum(contacts.d[i], c.cone_coefficients.squaredNorm(), options);
    if (i < kFingerCount) {
      c.normal_force_n = candidates[i].push_normal.dot(c.force);
      c.distance_before_m = candidates[i].distance_m;
      c.distance_after_m = d_tilde * unit;
      c.refined_tip = refinedTipPosition(candidates[i], c.distance_after_m);
      result.contacts[i] = c;
    } else {
      const SupportContact& s = supports[i - kFingerCount];
      c.normal_force_n = s.push_normal.normalized().dot(c.force);
      c.refined_tip = s.point_m;
      result.supports.push_back(c);
    }
    total_force += c.force;
    total_torque += contacts.levers[i].cross(c.force);
    result.energies.regularization += options.weight_regularization * c.cone_coefficients.squaredNorm();
    result.energies.tactile += options.weight_tactile * d_tilde * d_tilde * c.cone_coefficients.squaredNorm();
    result.energies.smooth += options.weight_smooth * (d_tilde - contacts.d[i]) * (d_tilde - contacts.d[i]);
  }
  result.residual_force = total_force - dynamics.required_force;
  result.residual_torque = total_torque - dynamics.required_torque;
  result.energies.force = options.weight_force * result.residual_force.squaredNorm();
  result.energies.torque = options.weight_torque * result.residual_torque.squaredNorm();
  return result;
}

std::array<TipChoice, kFingerCount> explainContactChoice(const std::array<TipContactCandidate, kFingerCount>& candidates,
                                                         const ObjectDynamics& dynamics, const ContactOptimizerOptions& options,
                                                         const std::vector<SupportContact>& supports) {
  const ContactEnergies solution = optimizeContacts(candidates, dynamics, options, nullptr, supports).energies;
  std::array<TipChoice, kFingerCount> choices;
  for (int i = 0; i < kFingerCount; ++i) {
    std::array<bool, kFingerCount> left_out{};
    left_out[i] = true;
    choices[i].with_tip = solution;
    choices[i].without_tip = optimizeContacts(candidates, dynamics, options, &left_out, supports).energies;
  }
  return choices;
}

}  // namespace hoi
