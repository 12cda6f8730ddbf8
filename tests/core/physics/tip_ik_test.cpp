#include "physics/tip_ik.h"

#include <gtest/gtest.h>

#include <random>

#include "io/error.h"

namespace hoi {
namespace {

TEST(TipIk, ReachesReachableTargetsWithinLimits) {
  const HandModel hand = HandModel::makeDefaultRightHand();
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int trial = 0; trial < 5; ++trial) {
    HandPose goal = hand.restPose();
    for (int f = 0; f < kFingerCount; ++f)
      for (int k = 0; k < 4; ++k) {
        const int i = fingerDofBase(f) + k;
        goal[i] = hand.limits().lower[i] + (hand.limits().upper[i] - hand.limits().lower[i]) * (0.2 + 0.6 * unit(rng));
      }
    const PosedHand posed = hand.pose(goal);
    std::array<std::optional<Eigen::Vector3d>, kFingerCount> targets;
    for (int f = 0; f < kFingerCount; ++f) targets[f] = posed.centres[hand.fingertipSphere(f)];
    // Start within 0.15 rad of the goal, as the IK starts from theta_kin near its solution.
    HandPose start = goal;
    for (int i = 6; i < kHandDofCount; ++i) start[i] += 0.3 * (unit(rng) - 0.5);
    start = hand.limits().clamp(start);
    TipIkOptions options;
    options.max_iterations = 100;
    options.regularization_rad_weight = 1e-8;  // reach the targets, not the start pose
    options.regularization_trans_weight = 1e-8;
    options.regularization_wrist_rad_weight = 1e-8;
    const TipIkResult r = solveTipIk(hand, start, start, targets, options);
    EXPECT_LT(r.max_target_error_m, 5e-4) << "trial " << trial;
    EXPECT_TRUE(hand.limits().contains(r.theta, 1e-9));
  }
}

TEST(TipIk, UnreachableTargetStopsAtTheLimit) {
  const HandModel hand = HandModel::makeDefaultRightHand();
  const HandPose start = hand.restPose();
  const PosedHand posed = hand.pose(start);
  std::array<std::optional<Eigen::Vector3d>, kFingerCount> targets;
  // Index tip pulled far backwards over the hand (towards the wrist, dorsal side): beyond extension.
  targets[1] = posed.centres[hand.fingertipSphere(1)] + Eigen::Vector3d(0.0, 0.2, 0.1);
  const TipIkResult r = solveTipIk(hand, start, start, targets, TipIkOptions());
  EXPECT_TRUE(hand.limits().contains(r.theta, 1e-9));
  EXPECT_TRUE(r.theta.allFinite());
}

TEST(TipIk, NaNInputIsAClearError) {
  const HandModel hand = HandModel::makeDefaultRightHand();
  HandPose bad = hand.restPose();
  bad[9] = std::nan("");
  std::array<std::optional<Eigen::Vector3d>, kFingerCount> none;
  EXPECT_THROW(solveTipIk(hand, bad, hand.restPose(), none), InputError);
  std::array<std::optional<Eigen::Vector3d>, kFingerCount> nan_target;
  nan_target[0] = Eigen::Vector3d(std::nan(""), 0, 0);
  EXPECT_THROW(solveTipIk(hand, hand.restPose(), hand.restPose(), nan_target), InputError);
}

}  // namespace
}  // namespace hoi
