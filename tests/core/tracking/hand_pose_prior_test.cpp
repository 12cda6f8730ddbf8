#include "tracking/hand_pose_prior.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <random>

#include "base/error.h"
#include "object/object_shape.h"
#include "synth/sr300_cameras.h"
#include "tracking/hand_icp.h"
#include "core/tracking/tracking_scene.h"

namespace hoi {
namespace {

// Hands that close all four fingers together (one synergy) and spread them a little: the index,
// middle, ring and pinky flexions are 0.5 + g with g ~ N(0, 0.3^2), every other finger DOF small noise.
std::vector<HandPose> graspingHands(int count, unsigned seed) {
  std::mt19937 random(seed);
  std::normal_distribution<double> grasp(0.0, 0.3), noise(0.0, 0.02);
  std::vector<HandPose> poses;
  for (int i = 0; i < count; ++i) {
    HandPose theta = HandPose::Zero();
    const double g = grasp(random);
    for (int dof = fingerDofBase(0); dof < kHandDofCount; ++dof) theta[dof] = noise(random);
    for (int f = 1; f < kFingerCount; ++f)
      for (int k = 1; k <= 3; ++k) theta[fingerDofBase(f) + k] += 0.5 + g;
    poses.push_back(theta);
  }
  return poses;
}

HandPosePriorOptions threeComponents() {
  HandPosePriorOptions options;
  options.components = 3;
  options.min_variance_rad2 = 1e-4;
  return options;
}

TEST(HandPosePrior, LearnsTheSynergyOfTheHandsItSaw) {
  const HandPosePrior prior = learnHandPosePrior(graspingHands(2000, 1), threeComponents(), "test hands");
  EXPECT_EQ(prior.frames(), 2000);
  // The first direction is the grasp: the twelve flexions together, each 1/sqrt(12).
  FingerPose grasp = FingerPose::Zero();
  for (int f = 1; f < kFingerCount; ++f)
    for (int k = 1; k <= 3; ++k) grasp[fingerDofBase(f) + k - fingerDofBase(0)] = 1.0 / std::sqrt(12.0);
  EXPECT_GT(std::abs(prior.components().col(0).dot(grasp)), 0.99);
  EXPECT_NEAR(prior.variancesRad2()[0], 12 * 0.09, 0.12);
  EXPECT_NEAR(prior.residualVarianceRad2(), 0.02 * 0.02, 1e-4);
  // The mean pose costs nothing, one standard deviation along the grasp costs 1, and the same
  // change in one finger alone costs far more: it breaks the synergy.
  HandPose mean = HandPose::Zero();
  mean.tail<kFingerDofCount>() = prior.meanRad();
  EXPECT_NEAR(prior.mahalanobisSquared(mean), 0.0, 1e-9);
  HandPose along = mean;
  along.tail<kFingerDofCount>() += std::sqrt(prior.variancesRad2()[0]) * prior.components().col(0);
  EXPECT_NEAR(prior.mahalanobisSquared(along), 1.0, 1e-6);
  HandPose one_finger = mean;
  one_finger[fingerDofBase(3) + 1] += 0.3;
  EXPECT_GT(prior.mahalanobisSquared(one_finger), 50.0);
}

TEST(HandPosePrior, RoundTripsThroughJsonAndNamesABadField) {
  const HandPosePrior prior = learnHandPosePrior(graspingHands(200, 2), threeComponents(), "test hands");
  const std::filesystem::path path = std::filesystem::temp_directory_path() / "hoi_pose_prior_test.json";
  prior.save(path);
  const HandPosePrior loaded = HandPosePrior::load(path);
  EXPECT_TRUE(loaded.whitening().isApprox(prior.whitening(), 1e-12));
  EXPECT_EQ(loaded.source(), "test hands");
  std::filesystem::remove(path);

  nlohmann::json bad = prior.toJson();
  bad["mean_rad"].erase(0);
  try {
    HandPosePrior::fromJson(bad, "prior.json");
    FAIL() << "a mean of 19 values was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("mean_rad"), std::string::npos) << e.what();
  }
  bad = prior.toJson();
  bad["variances_rad2"][1] = -1.0;
  EXPECT_THROW(HandPosePrior::fromJson(bad, "prior.json"), InputError);
  bad = prior.toJson();
  bad["components"][0][3] = 5.0;  // no longer orthonormal
  EXPECT_THROW(HandPosePrior::fromJson(bad, "prior.json"), InputError);
  EXPECT_THROW(learnHandPosePrior(graspingHands(3, 3), threeComponents(), "three hands"), InputError);
}

TEST(HandPosePrior, TheShippedPriorIsLearnedFromRecordedHands) {
  const HandPosePrior& prior = shippedHandPosePrior();
  EXPECT_GE(prior.frames(), 1000);
  EXPECT_NE(prior.source().find("ijcv16"), std::string::npos) << prior.source();
  // Recorded hands move their fingers: several radians of variance in all, most of it in the
  // first few directions.
  EXPECT_GT(prior.variancesRad2().sum(), 0.5);
  EXPECT_GT(prior.variancesRad2()[0], 5.0 * prior.residualVarianceRad2());
}

// The ring finger is hidden (its points taken out of the depth); the others are seen closed. The
// temporal term alone leaves the ring where it started, open; the prior closes it with the rest.
TEST(HandPosePrior, AHiddenFingerFollowsTheSeenOnesInTheHandIcp) {
  const PinholeIntrinsics camera = sr300CameraRig().depth;
  const HandModel hand = HandModel::makeDefaultRightHand();
  HandPose truth = hand.restPose();
  for (int f = 1; f < kFingerCount; ++f)
    for (int k = 1; k <= 3; ++k) truth[fingerDofBase(f) + k] = 0.6;
  const auto box = makeObjectByName("box");
  Eigen::Isometry3d away = Eigen::Isometry3d::Identity();
  away.translation() = Eigen::Vector3d(0, 0, -5);
  const test::RenderedFrame frame = test::renderTrackingScene(camera, &hand, truth, *box, away, 0.0);
  const PosedHand posed_truth = hand.pose(truth);
  const int ring = 3;
  // Whether the sphere whose surface is nearest to p moves with one of the ring finger's joints.
  const auto ringOfNearestSphere = [&](const Eigen::Vector3d& p) {
    double nearest = 1e9;
    bool of_ring = false;
    for (size_t s = 0; s < hand.spheres().size(); ++s) {
      const double d = (p - posed_truth.centres[s]).norm() - hand.spheres()[s].radius;
      if (d >= nearest) continue;
      nearest = d;
      const int dof = hand.joints()[hand.spheres()[s].joint].dof;
      of_ring = dof >= fingerDofBase(ring) && dof < fingerDofBase(ring) + 4;
    }
    return of_ring;
  };
  HandIcpInput input;
  input.intrinsics = camera;
  input.depth_m = frame.depth_m;
  for (int v = 0; v < frame.depth_m.rows; ++v)
    for (int u = 0; u < frame.depth_m.cols; ++u) {
      if (frame.classes.at<std::uint8_t>(v, u) != static_cast<int>(PixelClass::kHand)) continue;
      const Eigen::Vector3d p = camera.backProject(u, v, frame.depth_m.at<float>(v, u));
      if (ringOfNearestSphere(p)) continue;  // the ring finger is hidden
      input.points.push_back(p.cast<float>());
    }
  ASSERT_GT(input.points.size(), 500u);

  HandPose start = truth;
  for (int k = 1; k <= 3; ++k) start[fingerDofBase(ring) + k] = 0.0;
  HandIcpOptions options;
  options.max_iterations = 30;
  options.silhouette_weight = 0.0;
  options.temporal_joint_lever_mm = 1.0;  // the prior against a temporal term that barely holds the fingers
  const HandPosePrior prior = learnHandPosePrior(graspingHands(2000, 4), threeComponents(), "test hands");
  input.pose_prior = &prior;
  const auto ringTipError = [&](const HandPose& theta) {
    return (hand.pose(theta).centres[hand.fingertipSphere(ring)] - posed_truth.centres[hand.fingertipSphere(ring)]).norm();
  };
  const HandIcpResult without = trackHand(hand, start, start, input, options);
  options.pose_prior_weight = 1.0;
  const HandIcpResult with = trackHand(hand, start, start, input, options);
  // Only the hidden ring took the prior.
  for (int f = 0; f < kFingerCount; ++f) EXPECT_EQ(with.prior_fingers[f], f == ring) << fingerNames()[f];
  EXPECT_GT(ringTipError(without.theta), 0.02) << "the temporal term should hold the hidden ring open";
  EXPECT_LT(ringTipError(with.theta), 0.5 * ringTipError(without.theta));
  EXPECT_LT(ringTipError(with.theta), 0.012);
}

}  // namespace
}  // namespace hoi
