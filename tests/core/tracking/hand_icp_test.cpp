#include "tracking/hand_icp.h"

#include <gtest/gtest.h>

#include "io/error.h"
#include "object/object_shape.h"
#include "synth/sr300_cameras.h"
#include "core/tracking/tracking_scene.h"

namespace hoi {
namespace {

double worstTipError(const HandModel& hand, const HandPose& a, const HandPose& b) {
  const PosedHand pa = hand.pose(a), pb = hand.pose(b);
  double worst = 0.0;
  for (int f = 0; f < kFingerCount; ++f)
    worst = std::max(worst, (pa.centres[hand.fingertipSphere(f)] - pb.centres[hand.fingertipSphere(f)]).norm());
  return worst;
}

HandIcpInput inputFrom(const test::RenderedFrame& frame, const PinholeIntrinsics& camera) {
  HandIcpInput input;
  input.hand_mask = frame.classes == static_cast<int>(PixelClass::kHand);
  input.depth_m = frame.depth_m;
  input.intrinsics = camera;
  for (int v = 0; v < frame.depth_m.rows; ++v)
    for (int u = 0; u < frame.depth_m.cols; ++u)
      if (input.hand_mask.at<std::uint8_t>(v, u)) input.points.push_back(camera.backProject(u, v, frame.depth_m.at<float>(v, u)).cast<float>());
  return input;
}

TEST(HandIcp, PullsAPerturbedHandBackOntoItsDepth) {
  const PinholeIntrinsics camera = sr300CameraRig().depth;
  const HandModel hand = HandModel::makeDefaultRightHand();
  HandPose truth = hand.restPose();
  for (int f = 1; f < kFingerCount; ++f) truth[fingerDofBase(f) + 1] = 0.3;
  const auto box = makeObjectByName("box");
  Eigen::Isometry3d away = Eigen::Isometry3d::Identity();
  away.translation() = Eigen::Vector3d(0, 0, -5);  // behind the camera: not in the picture
  const test::RenderedFrame frame = test::renderTrackingScene(camera, &hand, truth, *box, away, 0.0);
  const HandIcpInput input = inputFrom(frame, camera);
  ASSERT_GT(input.points.size(), 500u);

  HandPose start = truth;
  start[0] += 0.008;                         // wrist 8 mm to the side
  start[fingerDofBase(1) + 1] += 0.25;       // index and middle bent further
  start[fingerDofBase(2) + 2] += 0.2;
  start[fingerDofBase(4) + 0] += 0.1;        // pinky spread
  HandIcpOptions options;
  options.max_iterations = 30;
  options.temporal_weight = 0.0;             // no pull towards the wrong start
  const double before = worstTipError(hand, start, truth);
  const HandIcpResult result = trackHand(hand, start, start, input, options);
  const double after = worstTipError(hand, result.theta, truth);
  EXPECT_GT(before, 0.015);
  EXPECT_LT(after, 0.004) << "before " << before;
  EXPECT_LT(result.energy_after, result.energy_before);
  EXPECT_LT(result.data_rms_mm, 1.5);
  EXPECT_TRUE(hand.limits().contains(result.theta));
}

TEST(HandIcp, NoDataKeepsThePoseAndNaNIsRejected) {
  const HandModel hand = HandModel::makeDefaultRightHand();
  HandIcpInput input;
  input.intrinsics = sr300CameraRig().depth;
  input.hand_mask = cv::Mat(input.intrinsics.height, input.intrinsics.width, CV_8UC1, cv::Scalar(0));
  const HandPose rest = hand.restPose();
  const HandIcpResult result = trackHand(hand, rest, rest, input, HandIcpOptions{});
  EXPECT_LT((result.theta - rest).norm(), 1e-6);
  HandPose bad = rest;
  bad[9] = std::nan("");
  EXPECT_THROW(trackHand(hand, bad, rest, input, HandIcpOptions{}), InputError);
}

TEST(NearestMaskPixel, FindsTheNearestMaskPixel) {
  cv::Mat mask(20, 30, CV_8UC1, cv::Scalar(0));
  mask.at<std::uint8_t>(2, 3) = 255;
  mask.at<std::uint8_t>(15, 25) = 255;
  const NearestMaskPixel lookup(mask);
  EXPECT_EQ(lookup.nearest(0, 0), Eigen::Vector2f(3, 2));
  EXPECT_EQ(lookup.nearest(29, 19), Eigen::Vector2f(25, 15));
  EXPECT_EQ(lookup.nearest(24, 14), Eigen::Vector2f(25, 15));
}

}  // namespace
}  // namespace hoi
