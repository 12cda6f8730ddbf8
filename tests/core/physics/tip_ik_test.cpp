#include "physics/tip_ik.h"

#include <gtest/gtest.h>

#include <random>

#include "base/error.h"
#include "object/object_shape.h"

namespace hoi {
namespace {

// The rest pose with every finger joint drawn inside the middle 60 % of its range.
HandPose randomFingerPose(const HandModel& hand, std::mt19937& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  HandPose pose = hand.restPose();
  for (int i = fingerDofBase(0); i < kHandDofCount; ++i)
    pose[i] = hand.limits().lower[i] + (hand.limits().upper[i] - hand.limits().lower[i]) * (0.2 + 0.6 * unit(rng));
  return pose;
}

// Where pose puts the fingertip sphere centres.
std::array<std::optional<Eigen::Vector3d>, kFingerCount> tipCentres(const HandModel& hand, const HandPose& pose) {
  const PosedHand posed = hand.pose(pose);
  std::array<std::optional<Eigen::Vector3d>, kFingerCount> targets;
  for (int f = 0; f < kFingerCount; ++f) targets[f] = posed.centres[hand.fingertipSphere(f)];
  return targets;
}

TEST(TipIk, ReachesReachableTargetsWithinLimits) {
  const HandModel hand = HandModel::makeDefaultRightHand();
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int trial = 0; trial < 5; ++trial) {
    const HandPose goal = randomFingerPose(hand, rng);
    const auto targets = tipCentres(hand, goal);
    // Start within 0.15 rad of the goal, as the IK starts from theta_kin near its solution.
    HandPose start = goal;
    for (int i = 6; i < kHandDofCount; ++i) start[i] += 0.3 * (unit(rng) - 0.5);
    start = hand.limits().clamp(start);
    TipIkOptions options;
    options.max_iterations = 100;
    options.regularization_rad_weight = 1e-8;  // reach the targets, not the start pose
    options.regularization_trans_weight = 1e-8;
    options.regularization_wrist_rad_weight = 1e-8;
    options.regularization_abduction_rad_weight = 1e-8;
    options.hold_wrist = false;  // the start's wrist joints are off too
    const TipIkResult r = solveTipIk(hand, start, start, targets, options);
    EXPECT_LT(r.max_target_error_m, 5e-4) << "trial " << trial;
    EXPECT_TRUE(hand.limits().contains(r.theta, 1e-9));
  }
}

// The default holds the wrist (DOFs 0-7) where the tracker put it: the fingers alone reach the
// targets, and the wrist comes back bit for bit, even when moving it would be cheaper.
TEST(TipIk, HeldWristStaysAndTheFingersReach) {
  const HandModel hand = HandModel::makeDefaultRightHand();
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const HandPose goal = randomFingerPose(hand, rng);
  auto targets = tipCentres(hand, goal);
  HandPose start = goal;
  for (int i = fingerDofBase(0); i < kHandDofCount; ++i) start[i] += 0.3 * (unit(rng) - 0.5);
  start = hand.limits().clamp(start);
  TipIkOptions options;
  options.max_iterations = 100;
  options.regularization_rad_weight = 1e-8;
  options.regularization_trans_weight = 1e-8;  // a free wrist would be cheap to move
  options.regularization_wrist_rad_weight = 1e-8;
  options.regularization_abduction_rad_weight = 1e-8;
  ASSERT_TRUE(options.hold_wrist);
  const TipIkResult held = solveTipIk(hand, start, start, targets, options);
  EXPECT_LT(held.max_target_error_m, 5e-4);
  for (int i = 0; i < fingerDofBase(0); ++i) EXPECT_EQ(held.theta[i], start[i]) << "theta[" << i << "]";
  // Targets that need the wrist to move (all tips 1 cm along x): held, the wrist still stays put.
  for (auto& t : targets) *t += Eigen::Vector3d(0.01, 0.0, 0.0);
  const TipIkResult shifted = solveTipIk(hand, start, start, targets, options);
  for (int i = 0; i < fingerDofBase(0); ++i) EXPECT_EQ(shifted.theta[i], start[i]) << "theta[" << i << "]";
  options.hold_wrist = false;
  const TipIkResult free_wrist = solveTipIk(hand, start, start, targets, options);
  EXPECT_GT((free_wrist.theta.head<3>() - start.head<3>()).norm(), 1e-3);
}

// With the abduction as stiff as the wrist (regularization_abduction_rad_weight 1e-2) the IK reaches
// with the flexions: a target in the finger's flexion plane is reached, a sideways one is mostly
// refused; with the default (as free as the flexions) the same sideways target is met.
TEST(TipIk, StiffAbductionReachesByFlexing) {
  const HandModel hand = HandModel::makeDefaultRightHand();
  const int finger = 1;  // index
  const int abduction = fingerDofBase(finger);
  HandPose start = hand.restPose();
  for (int k = 1; k <= 3; ++k) start[abduction + k] = 0.5;
  const PosedHand posed = hand.pose(start);
  const Eigen::Vector3d tip = posed.centres[hand.fingertipSphere(finger)];
  const Eigen::MatrixXd jacobian = hand.pointJacobian(posed, hand.fingertipJoint(finger), tip);
  const Eigen::Vector3d sideways = jacobian.col(abduction).normalized();
  const Eigen::Vector3d in_plane = jacobian.col(abduction + 1).normalized();
  auto solveFor = [&](const Eigen::Vector3d& target, const TipIkOptions& options) {
    std::array<std::optional<Eigen::Vector3d>, kFingerCount> targets;
    targets[finger] = target;
    return solveTipIk(hand, start, start, targets, options);
  };
  TipIkOptions stiff;
  stiff.regularization_abduction_rad_weight = 1e-2;
  const TipIkResult flexed = solveFor(tip + 0.004 * in_plane, stiff);
  EXPECT_LT(flexed.max_target_error_m, 5e-4);
  EXPECT_LT(std::abs(flexed.theta[abduction] - start[abduction]), 0.005);

  const TipIkResult refused = solveFor(tip + 0.004 * sideways, stiff);
  EXPECT_LT(std::abs(refused.theta[abduction] - start[abduction]), 0.02);
  EXPECT_GT(refused.max_target_error_m, 0.002);

  const TipIkResult met = solveFor(tip + 0.004 * sideways, TipIkOptions());
  EXPECT_LT(met.max_target_error_m, 1e-3);
  EXPECT_GT(std::abs(met.theta[abduction] - start[abduction]), 0.03);
}

// A finger DOF with depth confidence 1 takes seen_joint_rad_weight on top of its own weight: the
// other joints of the finger do the reaching, and without the confidences the same joint moves.
TEST(TipIk, ConfidentJointsStayWhereTheTrackerPutThem) {
  const HandModel hand = HandModel::makeDefaultRightHand();
  const int finger = 1;  // index
  const int mcp = fingerDofBase(finger) + 1;
  HandPose start = hand.restPose();
  for (int k = 1; k <= 3; ++k) start[fingerDofBase(finger) + k] = 0.5;
  const PosedHand posed = hand.pose(start);
  const Eigen::Vector3d tip = posed.centres[hand.fingertipSphere(finger)];
  const Eigen::Vector3d along_flexion = hand.pointJacobian(posed, hand.fingertipJoint(finger), tip).col(mcp + 1).normalized();
  std::array<std::optional<Eigen::Vector3d>, kFingerCount> targets;
  targets[finger] = tip + 0.004 * along_flexion;
  TipIkOptions options;
  options.seen_joint_rad_weight = 0.1;
  std::array<double, kHandDofCount> confidence{};
  confidence[mcp] = 1.0;
  const TipIkResult seen = solveTipIk(hand, start, start, targets, options, &confidence);
  EXPECT_LT(seen.max_target_error_m, 1e-3);
  EXPECT_LT(std::abs(seen.theta[mcp] - start[mcp]), 0.002);
  const TipIkResult unseen = solveTipIk(hand, start, start, targets, options);
  EXPECT_LT(unseen.max_target_error_m, 1e-3);
  EXPECT_GT(std::abs(unseen.theta[mcp] - start[mcp]), 0.01);
  options.seen_joint_rad_weight = -1.0;
  EXPECT_THROW(options.validate(), InputError);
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

// Deepest sphere of `pose` inside `object` (m; <= 0 when the hand is outside).
double deepestSphere(const HandModel& hand, const HandPose& pose, const ObjectShape& object) {
  const PosedHand posed = hand.pose(pose);
  double deepest = -1.0;
  for (size_t k = 0; k < posed.centres.size(); ++k)
    deepest = std::max(deepest, hand.spheres()[k].radius - object.signedDistance(posed.centres[k]));
  return deepest;
}

// The generator's grasps keep the hand outside the object (SphereClearance): a box cut 4 mm into
// the index finger's middle phalanx is left by moving the fingers, the wrist held, and the tips that
// have targets still reach them.
TEST(TipIk, SphereClearanceMovesTheFingersOutOfTheObject) {
  const HandModel hand = HandModel::makeDefaultRightHand();
  std::mt19937 rng(5);
  const HandPose pose = randomFingerPose(hand, rng);
  const PosedHand posed = hand.pose(pose);
  const int index_tip = hand.fingertipSphere(1), index_pip = index_tip - 2, index_mcp = index_tip - 3;
  const Eigen::Vector3d along = posed.centres[index_tip] - posed.centres[index_mcp];
  const Eigen::Vector3d across = posed.centres[hand.fingertipSphere(4) - 3] - posed.centres[index_mcp];
  const Eigen::Vector3d palm_side = along.cross(across).normalized();
  const double half = 0.012, radius = hand.spheres()[index_pip].radius;
  auto box = makeBox(Eigen::Vector3d::Constant(half), 0.002);
  // The box's frame is the IK's: shift the hand instead of the box.
  HandPose start = pose;
  start.head<3>() -= posed.centres[index_pip] + (half + radius - 0.004) * palm_side;
  ASSERT_GT(deepestSphere(hand, start, *box), 0.0035);

  std::array<std::optional<Eigen::Vector3d>, kFingerCount> targets;
  targets[0] = hand.pose(start).centres[hand.fingertipSphere(0)];  // the thumb stays where it is
  SphereClearance clearance;
  clearance.object = box.get();
  const TipIkResult without = solveTipIk(hand, start, start, targets, TipIkOptions());
  EXPECT_GT(deepestSphere(hand, without.theta, *box), 0.0035) << "nothing else moves the finger out";
  const TipIkResult with = solveTipIk(hand, start, start, targets, TipIkOptions(), nullptr, &clearance);
  EXPECT_LT(deepestSphere(hand, with.theta, *box), 1e-4);
  EXPECT_LT(with.max_target_error_m, 1e-4);
  EXPECT_EQ(with.theta.head<fingerDofBase(0)>(), start.head<fingerDofBase(0)>()) << "the wrist is held";
  EXPECT_TRUE(hand.limits().contains(with.theta, 1e-9));

  SphereClearance no_object;
  EXPECT_THROW(solveTipIk(hand, start, start, targets, TipIkOptions(), nullptr, &no_object), InputError);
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
