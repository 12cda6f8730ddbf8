// widgets/live_capture.h: the tracker's two-click placement and the capture's state.
#include <gtest/gtest.h>

#include <cmath>

#include "base/error.h"
#include "widgets/live_capture.h"

namespace hoi {
namespace {

PinholeIntrinsics smallCamera() {
  PinholeIntrinsics c;
  c.width = 64;
  c.height = 48;
  c.fx = c.fy = 60.0;
  c.cx = 32.0;
  c.cy = 24.0;
  return c;
}

TEST(LiveCapture, PlacementPutsThePalmAndTheObjectBehindTheClickedDepth) {
  cv::Mat depth_m(48, 64, CV_32F, cv::Scalar(0.5f));
  depth_m.at<float>(10, 10) = 0.9f;  // an outlier beside the hand click: the median ignores it
  const HandModel hand = HandModel::makeDefaultRightHand();
  const auto [theta, object_pose] =
      placedTrackerStart(depth_m, smallCamera(), hand, Eigen::Vector2d(11, 10), Eigen::Vector2d(40, 30));
  const PosedHand posed = hand.pose(theta);
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (const auto& c : posed.centres) centre += c / static_cast<double>(posed.centres.size());
  const Eigen::Vector3d seen_hand = smallCamera().backProject(11, 10, 0.5);
  EXPECT_LT((centre - (seen_hand + Eigen::Vector3d(0, 0, 0.015))).norm(), 1e-9);
  EXPECT_LT((object_pose.translation() - (smallCamera().backProject(40, 30, 0.5) + Eigen::Vector3d(0, 0, 0.02))).norm(), 1e-9);
  EXPECT_TRUE(object_pose.linear().isIdentity());
}

TEST(LiveCapture, AClickWithoutDepthIsNamed) {
  cv::Mat depth_m(48, 64, CV_32F, cv::Scalar(0.5f));
  depth_m(cv::Rect(30, 20, 20, 20)).setTo(0.0f);
  const HandModel hand = HandModel::makeDefaultRightHand();
  try {
    placedTrackerStart(depth_m, smallCamera(), hand, Eigen::Vector2d(5, 5), Eigen::Vector2d(40, 30));
    FAIL() << "a click on a hole was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("the object"), std::string::npos) << e.what();
  }
}

TEST(LiveCapture, StartPoseIsCheckedAndTrackingNeedsOne) {
  LiveCapture capture;
  EXPECT_FALSE(capture.hasTrackerStart());
  HandPose bad = HandPose::Zero();
  bad[3] = std::nan("");
  EXPECT_THROW(capture.setTrackerStart(bad, Eigen::Isometry3d::Identity()), InputError);
  EXPECT_FALSE(capture.hasTrackerStart());
  RgbdCameraRig rig;
  rig.depth = smallCamera();
  rig.color = smallCamera();
  EXPECT_THROW(capture.startTracking(HandModel::makeDefaultRightHand(), rig, 30.0, PipelineOptions(), RefinementMode::kFull),
               InputError);
  capture.setTrackerStart(HandPose::Zero(), Eigen::Isometry3d::Identity());
  EXPECT_TRUE(capture.hasTrackerStart());
  EXPECT_EQ(capture.countFrame(), 0);
  EXPECT_EQ(capture.countFrame(), 1);
  EXPECT_EQ(capture.streamedFrames(), 2);
  capture.reset();
  EXPECT_FALSE(capture.hasTrackerStart());
  EXPECT_EQ(capture.streamedFrames(), 0);
  EXPECT_EQ(capture.pipeline(), nullptr);
}

}  // namespace
}  // namespace hoi
