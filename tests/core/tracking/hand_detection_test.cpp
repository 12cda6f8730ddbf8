#include "tracking/hand_detection.h"

#include <gtest/gtest.h>

#include "synth/scenario.h"
#include "synth/sr300_cameras.h"
#include "core/tracking/tracking_scene.h"

namespace hoi {
namespace {

TEST(HandDetection, FindsTheHandAndTheObjectWithoutAStartingPose) {
  const Scenario s = buildScenario("movebox", 2);
  RgbdCameraRig rig;
  rig.depth = sr300CameraRig().depth;
  rig.color = rig.depth;  // the test renders colour in the depth camera's geometry
  const HandPose truth = s.frames[0].theta;
  const Eigen::Isometry3d W = s.frames[0].object_pose;
  const test::RenderedFrame frame = test::renderTrackingScene(rig.depth, &s.hand, truth, *s.object, W, s.table_height_y_m);
  DepthPreprocessOptions preprocess;
  preprocess.bilateral_radius_px = 0;
  const DepthPointCloud cloud = backProjectDepth(frame.depth_m, rig.depth, preprocess);
  const auto plane = fitSupportPlane(cloud, 0.004);
  for (bool colour : {true, false}) {
    SegmentationOptions segment;
    segment.use_colour = colour;
    const HandDetection found =
        detectHand(cloud, frame.depth_m, frame.colour, rig, s.hand, plane, segment, HandIcpOptions{}, HandDetectionOptions{});
    ASSERT_TRUE(found.found) << "colour " << colour;
    EXPECT_EQ(found.used_colour, colour);
    const Eigen::Vector3d palm = palmCentre(s.hand, s.hand.pose(found.theta));
    const Eigen::Vector3d true_palm = palmCentre(s.hand, s.hand.pose(truth));
    EXPECT_LT((palm - true_palm).norm(), 0.03) << "colour " << colour << ": " << found.summary();
    EXPECT_GT(found.health.explained_ratio, 0.8) << found.summary();
    EXPECT_TRUE(found.object_found) << found.summary();
    EXPECT_LT((found.object_pose.translation() - W.translation()).norm(), 0.08) << found.summary();
    EXPECT_NE(found.summary().find("points"), std::string::npos);
  }
}

TEST(HandDetection, RecoveryKeepsASeedThatFitsAndDropsOneThatDoesNot) {
  const Scenario s = buildScenario("movebox", 2);
  RgbdCameraRig rig;
  rig.depth = sr300CameraRig().depth;
  rig.color = rig.depth;
  const HandPose truth = s.frames[0].theta;
  const test::RenderedFrame frame =
      test::renderTrackingScene(rig.depth, &s.hand, truth, *s.object, s.frames[0].object_pose, s.table_height_y_m);
  DepthPreprocessOptions preprocess;
  preprocess.bilateral_radius_px = 0;
  const DepthPointCloud cloud = backProjectDepth(frame.depth_m, rig.depth, preprocess);
  const auto plane = fitSupportPlane(cloud, 0.004);
  const Eigen::Vector3d true_palm = palmCentre(s.hand, s.hand.pose(truth));
  const auto recover = [&](const HandPose& seed) {
    return detectHand(cloud, frame.depth_m, frame.colour, rig, s.hand, plane, SegmentationOptions{}, HandIcpOptions{},
                      HandDetectionOptions{}, true_palm, {seed});
  };
  // The tracked pose a few millimetres off: refitted, it is kept (fresh hypotheses tie at best).
  HandPose near = truth;
  near.head<3>() += Eigen::Vector3d(0.004, -0.003, 0.005);
  const HandDetection kept = recover(near);
  ASSERT_TRUE(kept.found);
  EXPECT_TRUE(kept.from_seed) << kept.summary();
  EXPECT_LT((palmCentre(s.hand, s.hand.pose(kept.theta)) - true_palm).norm(), 0.01);
  // A tracked pose that slid 0.2 m off the hand explains nothing: a fresh hypothesis replaces it.
  HandPose far = truth;
  far.head<3>() += Eigen::Vector3d(0.2, 0.0, 0.0);
  const HandDetection replaced = recover(far);
  ASSERT_TRUE(replaced.found);
  EXPECT_FALSE(replaced.from_seed) << replaced.summary();
  EXPECT_LT((palmCentre(s.hand, s.hand.pose(replaced.theta)) - true_palm).norm(), 0.03);
}

TEST(HandDetection, AnEmptyViewHasNoHand) {
  RgbdCameraRig rig;
  rig.depth = sr300CameraRig().depth;
  const cv::Mat nothing(rig.depth.height, rig.depth.width, CV_32FC1, cv::Scalar(0.0f));
  const DepthPointCloud cloud = backProjectDepth(nothing, rig.depth, DepthPreprocessOptions{});
  const HandDetection found = detectHand(cloud, nothing, cv::Mat(), rig, HandModel::makeDefaultRightHand(), std::nullopt,
                                         SegmentationOptions{}, HandIcpOptions{}, HandDetectionOptions{});
  EXPECT_FALSE(found.found);
  EXPECT_EQ(found.summary(), "no hand found");
}

}  // namespace
}  // namespace hoi
