#include "physics/slide_prevention.h"

#include <gtest/gtest.h>

#include "geometry/rigid_transform.h"

namespace hoi {
namespace {

struct SlideCase {
  Eigen::Vector3d refined{0.004, 0.0, 0.5};   // T^(r): 4 mm along x from where the tip was
  Eigen::Vector3d normal{0.0, 0.0, -1.0};
  Eigen::Vector3d previous{0.0, 0.0, 0.5};    // T^(f),t-1
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
};

TEST(SlidePrevention, LightContactsMaySlide) {
  SlideCase c;
  const SlideDecision d = decideSlide(c.refined, c.normal, c.previous, c.pose, c.pose, 0.1, 1.962, 0.0, true, SlidePreventionOptions());
  EXPECT_EQ(d.branch, SlideBranch::kAllowed);
  EXPECT_TRUE(d.tip.isApprox(c.refined));
}

TEST(SlidePrevention, LoadedContactWithLowConfidenceIsHeld) {
  SlideCase c;
  // F_N = 1 N >= 0.3 * 1.962; slide 4 mm: C = 0.5 <= beta / 4 mm = 1.25.
  const SlideDecision d = decideSlide(c.refined, c.normal, c.previous, c.pose, c.pose, 1.0, 1.962, 0.5, true, SlidePreventionOptions());
  EXPECT_EQ(d.branch, SlideBranch::kPrevented);
  EXPECT_TRUE(d.tip.isApprox(c.previous, 1e-12));  // Eq. 13: the tangential motion is removed
}

TEST(SlidePrevention, ConfidentLongSlideIsSmoothed) {
  SlideCase c;
  c.refined = Eigen::Vector3d(0.02, 0.0, 0.5);  // 20 mm: beta / 20 mm = 0.25 < C = 0.9
  const SlideDecision d = decideSlide(c.refined, c.normal, c.previous, c.pose, c.pose, 1.0, 1.962, 0.9, true, SlidePreventionOptions());
  EXPECT_EQ(d.branch, SlideBranch::kSmoothed);
  EXPECT_TRUE(d.tip.isApprox(0.5 * c.refined + 0.5 * c.previous, 1e-12));
  // cso+fri ignores the confidence: a loaded contact never slides.
  const SlideDecision f = decideSlide(c.refined, c.normal, c.previous, c.pose, c.pose, 1.0, 1.962, 0.9, false, SlidePreventionOptions());
  EXPECT_EQ(f.branch, SlideBranch::kPrevented);
}

TEST(SlidePrevention, NoSlidePositionFollowsTheObjectAndKeepsTheNormalPart) {
  SlideCase c;
  const Eigen::Isometry3d before = Eigen::Isometry3d::Identity();
  const Eigen::Isometry3d after = rigidFromAxisAngle(Eigen::Vector3d::Zero(), Eigen::Vector3d(0.01, 0.0, 0.0));
  c.refined = Eigen::Vector3d(0.013, 0.0, 0.498);  // 3 mm further along x than the object moved, 2 mm off the surface
  const SlideDecision d = decideSlide(c.refined, c.normal, c.previous, after, before, 1.0, 1.962, 0.0, true, SlidePreventionOptions());
  EXPECT_TRUE(d.no_slide_tip.isApprox(Eigen::Vector3d(0.01, 0.0, 0.498), 1e-12));
}

// A deforming object (object.nonrigid): the surface under the tip moved 3 mm along x by the
// deformation while W stayed; the no-slide position follows the carried point, not W alone.
TEST(SlidePrevention, OnADeformingSurfaceTheNoSlidePositionFollowsTheSurface) {
  SlideCase c;
  const Eigen::Vector3d carried = c.previous + Eigen::Vector3d(0.003, 0.0, 0.0);
  const SlideDecision d = decideSlideFrom(c.refined, c.normal, carried, 1.0, 1.962, 0.0, true, SlidePreventionOptions());
  EXPECT_EQ(d.branch, SlideBranch::kPrevented);
  EXPECT_TRUE(d.no_slide_tip.isApprox(Eigen::Vector3d(0.003, 0.0, 0.5), 1e-12));
  const SlideDecision rigid = decideSlide(c.refined, c.normal, c.previous, c.pose, c.pose, 1.0, 1.962, 0.0, true, SlidePreventionOptions());
  EXPECT_TRUE(rigid.no_slide_tip.isApprox(c.previous, 1e-12));
}

TEST(KinematicConfidence, CountsPointsNearTheTipSphere) {
  const PinholeIntrinsics k{320, 240, 236.6, 236.6, 158.3, 122.6};
  // A wall 1 mm behind the front of a 5 mm sphere at 0.4 m: points near its surface only close to its centre.
  const Eigen::Vector3d c(0, 0, 0.4);
  cv::Mat depth(240, 320, CV_32FC1, cv::Scalar(0.396f));
  ConfidenceOptions options;
  const ConfidenceMeasure m = kinematicConfidence(depth, k, c, 0.005, options);
  EXPECT_GT(m.supporting_points, 20);
  EXPECT_LE(m.confidence, 1.0);
  cv::Mat far(240, 320, CV_32FC1, cv::Scalar(0.8f));
  EXPECT_EQ(kinematicConfidence(far, k, c, 0.005, options).supporting_points, 0);
  EXPECT_EQ(kinematicConfidence(cv::Mat(), k, c, 0.005, options).confidence, 0.0);
}

// Depth on one sphere of the index's middle bone only: the joints that move it (the index's
// abduction, knuckle and middle joint) take its confidence, the index's last joint, the other
// fingers and the wrist none.
TEST(KinematicConfidence, FingerJointsTakeTheConfidenceOfTheSpheresTheyMove) {
  const HandModel hand = HandModel::makeDefaultRightHand();
  const PinholeIntrinsics k{320, 240, 236.6, 236.6, 158.3, 122.6};
  const PosedHand posed = hand.pose(hand.restPose());
  const auto& joints = hand.joints();
  const int middle_joint = fingerDofBase(1) + 2;
  int sphere = -1;
  for (size_t s = 0; s < hand.spheres().size() && sphere < 0; ++s)
    if (joints[hand.spheres()[s].joint].dof == middle_joint) sphere = static_cast<int>(s);
  ASSERT_GE(sphere, 0);
  const Eigen::Vector3d c = posed.centres[sphere];
  const double r = hand.spheres()[sphere].radius;
  // The sphere's front surface seen over a few pixels around its centre's projection.
  cv::Mat depth(240, 320, CV_32FC1, cv::Scalar(0.0f));
  const Eigen::Vector2d px = k.project(c);
  for (int v = -2; v <= 2; ++v)
    for (int u = -2; u <= 2; ++u)
      depth.at<float>(static_cast<int>(px.y()) + v, static_cast<int>(px.x()) + u) = static_cast<float>(c.z() - r);
  const auto confidence = fingerJointConfidences(hand, posed, depth, k, ConfidenceOptions());
  for (int dof = 0; dof < kHandDofCount; ++dof) {
    const bool moves_it = dof >= fingerDofBase(1) && dof <= middle_joint;
    if (moves_it)
      EXPECT_GT(confidence[dof], 0.0) << "theta[" << dof << "]";
    else
      EXPECT_EQ(confidence[dof], 0.0) << "theta[" << dof << "]";
  }
  EXPECT_EQ(fingerJointConfidences(hand, posed, cv::Mat(), k, ConfidenceOptions())[middle_joint], 0.0);
}

}  // namespace
}  // namespace hoi
