#include "physics/tip_ik.h"

#include <ceres/ceres.h>

#include <cmath>

#include "base/error.h"
#include "base/option_fields.h"
#include "object/object_shape.h"

namespace hoi {
namespace {

constexpr int kWristDofs = fingerDofBase(0);             // wrist translation, rotation, abduction, flexion
constexpr int kFingerDofs = kHandDofCount - kWristDofs;  // four a finger

// Residuals: for each active finger, (centre_f(theta) - target_f); then the weighted departure
// from the reference, sqrt(w) (theta - theta_ref), one per DOF (w by kind: wrist translation, wrist
// rotation and joints, finger abduction, finger flexion); with a SphereClearance, one hinge residual a
// sphere for its penetration into the object. Two parameter blocks, theta[0..7]
// (the wrist) and theta[8..27] (the fingers), so the wrist can be held.
class TipIkCost : public ceres::CostFunction {
 public:
  TipIkCost(const HandModel& hand, const HandPose& reference,
            const std::array<std::optional<Eigen::Vector3d>, kFingerCount>& targets, const TipIkOptions& options,
            const std::array<double, kHandDofCount>* dof_confidence, const SphereClearance* clearance)
      : hand_(hand), reference_(reference), targets_(targets), clearance_(clearance) {
    for (int f = 0; f < kFingerCount; ++f)
      if (targets[f]) active_.push_back(f);
    for (int i = 0; i < kHandDofCount; ++i) {
      const double weight = i < 3                       ? options.regularization_trans_weight
                            : i < kWristDofs            ? options.regularization_wrist_rad_weight
                            : (i - kWristDofs) % 4 == 0 ? options.regularization_abduction_rad_weight
                                                        : options.regularization_rad_weight;
      const double seen = dof_confidence && i >= kWristDofs ? options.seen_joint_rad_weight * (*dof_confidence)[i] : 0.0;
      sqrt_weight_[i] = std::sqrt(weight + seen);
    }
    const int clearance_rows = clearance ? static_cast<int>(hand.spheres().size()) : 0;
    if (clearance) clearance_sqrt_weight_ = std::sqrt(clearance->weight);
    set_num_residuals(static_cast<int>(3 * active_.size()) + kHandDofCount + clearance_rows);
    mutable_parameter_block_sizes()->push_back(kWristDofs);
    mutable_parameter_block_sizes()->push_back(kFingerDofs);
  }

  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    HandPose theta;
    theta.head<kWristDofs>() = Eigen::Map<const Eigen::Matrix<double, kWristDofs, 1>>(parameters[0]);
    theta.tail<kFingerDofs>() = Eigen::Map<const Eigen::Matrix<double, kFingerDofs, 1>>(parameters[1]);
    if (!theta.allFinite()) return false;
    const PosedHand posed = hand_.pose(theta);
    const int rows = num_residuals();
    const bool want_jacobians = jacobians && (jacobians[0] || jacobians[1]);
    Eigen::Matrix<double, Eigen::Dynamic, kHandDofCount> J;
    if (want_jacobians) J.setZero(rows, kHandDofCount);
    for (size_t k = 0; k < active_.size(); ++k) {
      const int f = active_[k];
      const Eigen::Vector3d centre = posed.centres[hand_.fingertipSphere(f)];
      Eigen::Map<Eigen::Vector3d>(residuals + 3 * k) = centre - *targets_[f];
      if (want_jacobians)
        J.block<3, kHandDofCount>(3 * k, 0) = hand_.pointJacobian(posed, hand_.fingertipJoint(f), centre);
    }
    const int base = static_cast<int>(3 * active_.size());
    for (int i = 0; i < kHandDofCount; ++i) {
      residuals[base + i] = sqrt_weight_[i] * (theta[i] - reference_[i]);
      if (want_jacobians) J(base + i, i) = sqrt_weight_[i];
    }
    if (clearance_) {
      const int first = base + kHandDofCount;
      for (size_t k = 0; k < posed.centres.size(); ++k) {
        const Eigen::Vector3d& c = posed.centres[k];
        const HandSphere& sphere = hand_.spheres()[k];
        const double depth = sphere.radius - clearance_->object->signedDistance(c);
        residuals[first + k] = depth > 0.0 ? clearance_sqrt_weight_ * depth : 0.0;
        if (want_jacobians && depth > 0.0)  // d(r - sd(c)) = -n(c)^T dc
          J.row(first + k) = -clearance_sqrt_weight_ * clearance_->object->normal(c).transpose() *
                             hand_.pointJacobian(posed, sphere.joint, c);
      }
    }
    using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
    if (jacobians && jacobians[0])
      Eigen::Map<RowMajor>(jacobians[0], rows, kWristDofs) = J.leftCols<kWristDofs>();
    if (jacobians && jacobians[1])
      Eigen::Map<RowMajor>(jacobians[1], rows, kFingerDofs) = J.rightCols<kFingerDofs>();
    return true;
  }

 private:
  const HandModel& hand_;
  HandPose reference_;
  std::array<std::optional<Eigen::Vector3d>, kFingerCount> targets_;
  std::vector<int> active_;
  double sqrt_weight_[kHandDofCount];
  const SphereClearance* clearance_;
  double clearance_sqrt_weight_ = 0.0;
};

}  // namespace

void TipIkOptions::validate() const {
  checkOptionRanges(*this);
  if (!(function_tolerance > 0.0) || !std::isfinite(function_tolerance))
    throw InputError("ik.function_tolerance", "must be positive");
}

TipIkResult solveTipIk(const HandModel& hand, const HandPose& initial, const HandPose& reference,
                       const std::array<std::optional<Eigen::Vector3d>, kFingerCount>& targets,
                       const TipIkOptions& options, const std::array<double, kHandDofCount>* dof_confidence,
                       const SphereClearance* clearance) {
  if (!initial.allFinite()) throw InputError("ik initial theta", "contains NaN or infinity");
  if (!reference.allFinite()) throw InputError("ik reference theta", "contains NaN or infinity");
  for (int f = 0; f < kFingerCount; ++f)
    if (targets[f] && !targets[f]->allFinite())
      throw InputError("ik target of " + fingerNames()[f], "contains NaN or infinity");
  if (clearance && (!clearance->object || !(clearance->weight >= 0) || !std::isfinite(clearance->weight)))
    throw InputError("ik sphere clearance", "needs an object and a finite weight >= 0");
  TipIkResult result;
  result.theta = hand.limits().clamp(initial);
  ceres::Problem::Options problem_options;
  problem_options.cost_function_ownership = ceres::TAKE_OWNERSHIP;
  ceres::Problem problem(problem_options);
  double* wrist = result.theta.data();
  double* fingers = result.theta.data() + kWristDofs;
  problem.AddResidualBlock(new TipIkCost(hand, reference, targets, options, dof_confidence, clearance), nullptr, wrist,
                           fingers);
  for (int i = 0; i < kHandDofCount; ++i) {
    double* block = i < kWristDofs ? wrist : fingers;
    const int at = i < kWristDofs ? i : i - kWristDofs;
    if (hand.limits().lower[i] > -100.0) problem.SetParameterLowerBound(block, at, hand.limits().lower[i]);
    if (hand.limits().upper[i] < 100.0) problem.SetParameterUpperBound(block, at, hand.limits().upper[i]);
  }
  if (options.hold_wrist) problem.SetParameterBlockConstant(wrist);
  ceres::Solver::Options solver;
  solver.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  solver.linear_solver_type = ceres::DENSE_NORMAL_CHOLESKY;
  solver.max_num_iterations = options.max_iterations;
  solver.function_tolerance = options.function_tolerance;
  solver.gradient_tolerance = 1e-14;
  solver.parameter_tolerance = 1e-12;
  solver.num_threads = 1;
  solver.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(solver, &problem, &summary);
  result.iterations = static_cast<int>(summary.iterations.size());
  result.converged = summary.termination_type == ceres::CONVERGENCE;
  const PosedHand posed = hand.pose(result.theta);
  for (int f = 0; f < kFingerCount; ++f)
    if (targets[f])
      result.max_target_error_m =
          std::max(result.max_target_error_m, (posed.centres[hand.fingertipSphere(f)] - *targets[f]).norm());
  return result;
}

HandPose initialPoseFromFingertips(const HandModel& hand, const std::array<Eigen::Vector3d, kFingerCount>& tips_m) {
  for (const auto& t : tips_m)
    if (!t.allFinite()) throw InputError("ground truth fingertips", "hold NaN or infinity", "pass --init-pose POSE.json (hoi-pose/1)");
  HandPose theta = hand.restPose();
  const PosedHand rest = hand.pose(theta);
  Eigen::Vector3d rest_centre = Eigen::Vector3d::Zero(), tips_centre = Eigen::Vector3d::Zero();
  for (int f = 0; f < kFingerCount; ++f) {
    rest_centre += rest.centres[hand.fingertipSphere(f)] / kFingerCount;
    tips_centre += tips_m[f] / kFingerCount;
  }
  theta.head<3>() += tips_centre - rest_centre;
  std::array<std::optional<Eigen::Vector3d>, kFingerCount> targets;
  for (int f = 0; f < kFingerCount; ++f) targets[f] = tips_m[f];
  TipIkOptions free_wrist;
  free_wrist.regularization_trans_weight = 1e-6;
  free_wrist.regularization_wrist_rad_weight = 1e-6;
  free_wrist.regularization_abduction_rad_weight = free_wrist.regularization_rad_weight;
  free_wrist.max_iterations = 100;
  free_wrist.hold_wrist = false;
  for (int round = 0; round < 3; ++round) theta = solveTipIk(hand, theta, theta, targets, free_wrist).theta;
  return theta;
}

TipIkOptions graspPlacementIkOptions(int max_iterations) {
  TipIkOptions options;
  options.regularization_rad_weight = 1e-7;
  options.regularization_trans_weight = 1e-7;
  options.regularization_wrist_rad_weight = 1e-7;
  options.regularization_abduction_rad_weight = 1e-7;
  options.max_iterations = max_iterations;
  options.hold_wrist = false;
  return options;
}

TipIkOptions fingersOnlyIkOptions(int max_iterations) {
  TipIkOptions options;
  options.regularization_rad_weight = 1e-6;
  options.regularization_abduction_rad_weight = 1e-6;
  options.max_iterations = max_iterations;
  options.hold_wrist = true;
  return options;
}

}  // namespace hoi
