#include "eval/physical_metrics.h"

#include <gtest/gtest.h>

#include <cmath>

#include "geometry/rigid_transform.h"
#include "base/error.h"

namespace hoi {
namespace {

constexpr double kPi = 3.14159265358979323846;

GroundTruth staticTruth(int count, const Eigen::Isometry3d& object_pose) {
  GroundTruth truth;
  for (int i = 0; i < count; ++i) {
    GroundTruthFrame f;
    f.index = i;
    f.object_pose = object_pose.matrix();
    for (int t = 0; t < kFingerCount; ++t) f.tips_m[t] = Eigen::Vector3d(0.01 * t, 0.0, 0.4);
    truth.frames.push_back(f);
  }
  return truth;
}

ResultFrameSummary resultFrame(int index, const Eigen::Isometry3d& object_pose) {
  ResultFrameSummary r;
  r.index = index;
  r.object_pose = object_pose;
  for (int t = 0; t < kFingerCount; ++t) r.tips_m[t] = Eigen::Vector3d(0.01 * t, 0.0, 0.4);
  return r;
}

TEST(PhysicalMetrics, ObjectPoseErrorIsTheMeanTranslationAndTurnAgainstTheTruth) {
  const Eigen::Isometry3d truth_pose =
      rigidFromAxisAngle(Eigen::Vector3d(0.2, 0.1, 0.0), Eigen::Vector3d(0.0, 0.0, 0.5));
  ResultSummary results;
  results.mode = "bl";
  Eigen::Isometry3d off = truth_pose;
  off.linear() = rigidFromAxisAngle(Eigen::Vector3d(0.0, 0.0, 2.0 * kPi / 180.0), Eigen::Vector3d::Zero()).linear() *
                 truth_pose.linear();
  off.translation() += Eigen::Vector3d(0.003, 0.0, 0.004);  // 5 mm
  results.frames = {resultFrame(0, off), resultFrame(1, truth_pose)};
  const PhysicalMetrics m = evaluatePhysicalAccuracy(results, staticTruth(2, truth_pose), nullptr, nullptr);
  EXPECT_EQ(m.frames, 2);
  ASSERT_TRUE(m.object_translation_error_mm && m.object_rotation_error_deg);
  EXPECT_NEAR(*m.object_translation_error_mm, 2.5, 1e-9);
  EXPECT_NEAR(*m.object_rotation_error_deg, 1.0, 1e-9);
  // No physics frame, no object or hand: those metrics are absent, not zero.
  EXPECT_EQ(m.physics_frames, 0);
  EXPECT_FALSE(m.median_residual_force_n);
  EXPECT_FALSE(m.mean_penetration_mm);
}

TEST(PhysicalMetrics, ResidualsAreTheMedianOverThePhysicsFramesOnly) {
  ResultSummary results;
  results.mode = "full";
  const double forces[] = {0.1, 0.3, 0.2, 5.0};
  for (int i = 0; i < 4; ++i) {
    ResultFrameSummary r = resultFrame(i, Eigen::Isometry3d::Identity());
    r.physics_active = i < 3;  // the 5 N of frame 3 is not the physics'
    r.residual_force_n = Eigen::Vector3d(0.0, forces[i], 0.0);
    r.residual_torque_nm = Eigen::Vector3d(0.01 * (i + 1), 0.0, 0.0);
    results.frames.push_back(r);
  }
  const PhysicalMetrics m =
      evaluatePhysicalAccuracy(results, staticTruth(4, Eigen::Isometry3d::Identity()), nullptr, nullptr);
  EXPECT_EQ(m.physics_frames, 3);
  ASSERT_TRUE(m.median_residual_force_n && m.median_residual_torque_nm);
  EXPECT_NEAR(*m.median_residual_force_n, 0.2, 1e-12);
  EXPECT_NEAR(*m.median_residual_torque_nm, 0.02, 1e-12);
}

TEST(PhysicalMetrics, PenetrationIsTheDeepestSphereInsideTheTrueObjectAtTheTruePose) {
  const HandModel hand = HandModel::makeDefaultRightHand();
  const HandPose theta = hand.restPose();
  const PosedHand posed = hand.pose(theta);
  // A thin plate just beyond the index tip, across the finger's last bone, so that the tip sphere
  // sinks 3 mm into it and nothing else reaches it.
  const int tip = hand.fingertipSphere(1);
  const Eigen::Vector3d centre = posed.centres[tip];
  const Eigen::Vector3d along = (centre - posed.joint_frames[hand.fingertipJoint(1)].translation()).normalized();
  const double radius = hand.spheres()[tip].radius;
  const auto plate = makeBox(Eigen::Vector3d(0.01, 0.01, 0.002), 0.001);
  Eigen::Isometry3d touching = Eigen::Isometry3d::Identity();
  touching.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), along).toRotationMatrix();
  touching.translation() = centre + along * (radius - 0.003 + 0.002);
  Eigen::Isometry3d away = touching;
  away.translation() += 0.2 * along;

  GroundTruth truth = staticTruth(2, touching);
  truth.frames[1].object_pose = away.matrix();
  ResultSummary results;
  results.mode = "cso";
  for (int i = 0; i < 2; ++i) {
    ResultFrameSummary r = resultFrame(i, Eigen::Isometry3d(truth.frames[i].object_pose));
    r.theta = theta;
    results.frames.push_back(r);
  }
  const PhysicalMetrics m = evaluatePhysicalAccuracy(results, truth, plate.get(), &hand);
  ASSERT_TRUE(m.mean_penetration_mm && m.max_penetration_mm);
  EXPECT_NEAR(*m.max_penetration_mm, 3.0, 1e-6);
  EXPECT_NEAR(*m.mean_penetration_mm, 1.5, 1e-6);  // frame 1: the plate is 20 cm away
  // Results that carry the hand they tracked with are posed on it: a hand 5 % shorter keeps its
  // index tip out of the plate.
  ResultSummary own_hand = results;
  own_hand.hand_model = hand.scaled(0.95, 1.0);
  const PhysicalMetrics shorter = evaluatePhysicalAccuracy(own_hand, truth, plate.get(), &hand);
  ASSERT_TRUE(shorter.max_penetration_mm);
  EXPECT_LT(*shorter.max_penetration_mm, 1e-9);
  // The ground truth's own figure poses its theta the same way.
  for (auto& f : truth.frames) {
    f.has_theta = true;
    f.theta = theta;
  }
  const PhysicalMetrics reference = groundTruthPhysicalAccuracy(truth, plate.get(), &hand);
  EXPECT_EQ(reference.mode, "ground truth");
  ASSERT_TRUE(reference.mean_penetration_mm);
  EXPECT_NEAR(*reference.mean_penetration_mm, 1.5, 1e-6);
  EXPECT_FALSE(reference.object_translation_error_mm);
}

TEST(PhysicalMetrics, SlideCountsLoadedTipsOfConsecutiveFramesInTheResultsOwnObjectFrame) {
  GroundTruth truth = staticTruth(5, Eigen::Isometry3d::Identity());
  for (auto& f : truth.frames) f.contacts[1].loaded = true;
  truth.frames.erase(truth.frames.begin() + 3);  // frames 0, 1, 2, 4: 2 -> 4 is no step
  ResultSummary results;
  results.mode = "full";
  for (int i : {0, 1, 2, 4}) {
    // The object moves 1 cm a frame and the index tip with it, plus 2 mm a frame along y: the slide.
    Eigen::Isometry3d W = Eigen::Isometry3d::Identity();
    W.translation() = Eigen::Vector3d(0.01 * i, 0.0, 0.0);
    ResultFrameSummary r = resultFrame(i, W);
    r.tips_m[1] += Eigen::Vector3d(0.01 * i, 0.002 * i, 0.0);
    results.frames.push_back(r);
  }
  const PhysicalMetrics m = evaluatePhysicalAccuracy(results, truth, nullptr, nullptr);
  EXPECT_EQ(m.loaded_tip_frames, 2);  // 0 -> 1, 1 -> 2
  ASSERT_TRUE(m.mean_loaded_slide_mm);
  EXPECT_NEAR(*m.mean_loaded_slide_mm, 2.0, 1e-9);
  // The truth's tips stay where they are in its (static) object frame.
  const PhysicalMetrics reference = groundTruthPhysicalAccuracy(truth, nullptr, nullptr);
  ASSERT_TRUE(reference.mean_loaded_slide_mm);
  EXPECT_NEAR(*reference.mean_loaded_slide_mm, 0.0, 1e-12);
  // Nothing loaded: no slide figure at all.
  for (auto& f : truth.frames) f.contacts[1].loaded = false;
  EXPECT_FALSE(evaluatePhysicalAccuracy(results, truth, nullptr, nullptr).mean_loaded_slide_mm);
}

TEST(PhysicalMetrics, ResultsOfAnotherSequenceAreAClearError) {
  ResultSummary results;
  results.mode = "bl";
  results.frames = {resultFrame(50, Eigen::Isometry3d::Identity())};
  try {
    evaluatePhysicalAccuracy(results, staticTruth(3, Eigen::Isometry3d::Identity()), nullptr, nullptr);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("share no frame"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace hoi
