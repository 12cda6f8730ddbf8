#include "tracking/hand_icp.h"

#include <gtest/gtest.h>

#include "base/error.h"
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

// The open hand with the four fingers a little bent, and its render without object or table.
HandPose bentFingers(const HandModel& hand) {
  HandPose theta = hand.restPose();
  for (int f = 1; f < kFingerCount; ++f) theta[fingerDofBase(f) + 1] = 0.3;
  return theta;
}

test::RenderedFrame renderHandAlone(const PinholeIntrinsics& camera, const HandModel& hand, const HandPose& theta) {
  const auto box = makeObjectByName("box");
  Eigen::Isometry3d away = Eigen::Isometry3d::Identity();
  away.translation() = Eigen::Vector3d(0, 0, -5);  // behind the camera: not in the picture
  return test::renderTrackingScene(camera, &hand, theta, *box, away, 0.0);
}

TEST(HandIcp, PullsAPerturbedHandBackOntoItsDepth) {
  const PinholeIntrinsics camera = sr300CameraRig().depth;
  const HandModel hand = HandModel::makeDefaultRightHand();
  const HandPose truth = bentFingers(hand);
  const test::RenderedFrame frame = renderHandAlone(camera, hand, truth);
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

// A finger the segmentation lost (its pixels are not hand, its depth is there) is pulled into its
// neighbours' silhouette and onto their points. With the temporal term's turns in radians it is
// held by nothing; counted as the motion of a point a lever away, it stays near its last pose.
TEST(HandIcp, TheTemporalTermHoldsAFingerTheDepthDoesNotShow) {
  const PinholeIntrinsics camera = sr300CameraRig().depth;
  const HandModel hand = HandModel::makeDefaultRightHand();
  const HandPose truth = bentFingers(hand);
  const test::RenderedFrame frame = renderHandAlone(camera, hand, truth);
  HandIcpInput input = inputFrom(frame, camera);
  // The index finger's pixels (those its blocks explain) leave the mask and the points.
  const PosedHand posed = hand.pose(truth);
  const auto fingerOf = [&](const Eigen::Vector3d& p) {
    const HandSurfaceQuery q = hand.querySurface(posed, p);
    return fingerOfDof(hand.joints()[hand.spheres()[hand.blocks()[q.block].spheres[0]].joint].dof);
  };
  input.points.clear();
  for (int v = 0; v < frame.depth_m.rows; ++v)
    for (int u = 0; u < frame.depth_m.cols; ++u) {
      if (!input.hand_mask.at<std::uint8_t>(v, u)) continue;
      const Eigen::Vector3d p = camera.backProject(u, v, frame.depth_m.at<float>(v, u));
      if (fingerOf(p) == 1)
        input.hand_mask.at<std::uint8_t>(v, u) = 0;
      else
        input.points.push_back(p.cast<float>());
    }
  const auto indexTipMovedMm = [&](double lever_mm) {
    HandIcpOptions options;
    options.max_iterations = 30;
    options.silhouette_weight = 0.1;
    options.temporal_joint_lever_mm = lever_mm;
    const HandIcpResult result = trackHand(hand, truth, truth, input, options);
    return 1000.0 * (hand.pose(result.theta).centres[hand.fingertipSphere(1)] - posed.centres[hand.fingertipSphere(1)]).norm();
  };
  const double in_radians = indexTipMovedMm(1.0), by_lever = indexTipMovedMm(30.0);
  EXPECT_GT(in_radians, 10.0);
  EXPECT_LT(by_lever, 0.25 * in_radians) << "in radians " << in_radians;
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

// A box fused from one view is a hull behind its seen face (tsdf.hidden_depth_m deep), whose unseen
// faces are a step of the hull distance from -truncation to +truncation within a voxel. A hidden
// fingertip that sinks into that step is pushed back out when the non-penetration term asks the hull
// (a barrier at the hull's faces: deeper inside, the hull distance is flat and pushes nothing), and
// the term does not see it when it asks only the voxels a view reached.
TEST(HandIcp, PenetrationInTheHullPushesAHiddenHandOut) {
  const PinholeIntrinsics camera = sr300CameraRig().depth;
  const HandModel hand = HandModel::makeDefaultRightHand();
  const auto box = makeObjectByName("box");
  Eigen::Isometry3d W = Eigen::Isometry3d::Identity();
  W.translation() = Eigen::Vector3d(0.0, 0.0, 0.5);
  TsdfOptions tsdf;
  tsdf.hidden_depth_m = 0.02;
  TsdfVolume volume(tsdf, Eigen::Vector3d::Zero());
  test::fuseTurningObject(volume, camera, *box, W, 1);  // one view

  // The index tip's centre in the inner half of the step at the hull's back (no hand points: the
  // hand is hidden).
  const int tip = hand.fingertipSphere(1);
  const Eigen::Vector3d front = box->closestPoint(Eigen::Vector3d(0.0, 0.0, -0.5));
  Eigen::Vector3d inside = front + Eigen::Vector3d(0.0, 0.0, 0.5 * tsdf.hidden_depth_m);
  float step = -1.0f;
  while (step < -0.5f * static_cast<float>(tsdf.truncation_m) && inside.z() < front.z() + 2.0 * tsdf.hidden_depth_m) {
    inside.z() += 0.0002;
    ASSERT_TRUE(volume.hullDistance(inside.cast<float>(), &step));
  }
  const Eigen::Vector3d target = W * inside;
  HandPose start = hand.restPose();
  start.head<3>() += target - hand.pose(start).centres[tip];
  HandIcpInput input;
  input.intrinsics = camera;
  input.hand_mask = cv::Mat(camera.height, camera.width, CV_8UC1, cv::Scalar(0));
  input.depth_m = cv::Mat(camera.height, camera.width, CV_32FC1, cv::Scalar(0.0f));
  input.object = &volume;
  input.camera_from_object = W;
  HandIcpOptions options;
  options.max_iterations = 20;
  options.temporal_weight = 0.0;
  options.penetration_weight = 1.0;
  auto hullDistance = [&](const HandPose& theta) {
    float d = 0.0f;
    EXPECT_TRUE(volume.hullDistance((W.inverse() * hand.pose(theta).centres[tip]).cast<float>(), &d));
    return d;
  };
  options.penetration_in_hull = false;
  const HandPose observed_only = trackHand(hand, start, start, input, options).theta;
  EXPECT_LT((observed_only - start).norm(), 1e-9);
  options.penetration_in_hull = true;
  const HandPose in_hull = trackHand(hand, start, start, input, options).theta;
  EXPECT_LT(hullDistance(start), -0.002f);
  EXPECT_GT(hullDistance(in_hull), 0.0f);
  EXPECT_GT(hand.pose(in_hull).centres[tip].z(), target.z());  // out through the back, away from the camera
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

TEST(HandHealth, TheTruePoseIsExplainedAndSupportedAShiftedOneIsNot) {
  const PinholeIntrinsics camera = sr300CameraRig().depth;
  const HandModel hand = HandModel::makeDefaultRightHand();
  const HandPose truth = hand.restPose();
  const auto box = makeObjectByName("box");
  Eigen::Isometry3d away = Eigen::Isometry3d::Identity();
  away.translation() = Eigen::Vector3d(0, 0, -5);
  const test::RenderedFrame frame = test::renderTrackingScene(camera, &hand, truth, *box, away, 0.0);
  const HandIcpInput input = inputFrom(frame, camera);
  ASSERT_GT(input.points.size(), 500u);
  const HandHealth good = measureHandHealth(hand, hand.pose(truth), input.points, frame.depth_m, camera, 0.01);
  EXPECT_GT(good.explained_ratio, 0.95);
  EXPECT_LT(good.unsupported_ratio, 0.1);
  EXPECT_GT(good.model_points, 20);
  HandPose shifted = truth;
  shifted[0] += 0.04;  // 4 cm sideways: the fingers float beside their depth
  const HandHealth bad = measureHandHealth(hand, hand.pose(shifted), input.points, frame.depth_m, camera, 0.01);
  EXPECT_LT(bad.explained_ratio, 0.6);
  EXPECT_GT(bad.unsupported_ratio, 0.4);
}

TEST(HandIcp, TheArmTermTurnsTheForearmOntoItsPoints) {
  // Points on a forearm capsule (no hand points): the arm term alone moves the wrist onto it.
  const HandModel hand = HandModel::makeDefaultRightHand();
  const HandPose truth = hand.restPose();
  const Eigen::Isometry3d forearm = hand.pose(truth).joint_frames[static_cast<size_t>(hand.forearmJoint())];
  HandIcpInput input;
  input.intrinsics = sr300CameraRig().depth;
  const Eigen::Vector3d axis = -forearm.linear().col(1), across = forearm.linear().col(0), up = forearm.linear().col(2);
  for (int k = 0; k < 40; ++k)
    for (int a = 0; a < 12; ++a) {
      const double angle = 2.0 * M_PI * a / 12;
      input.arm_points.push_back((forearm.translation() + (0.02 + 0.004 * k) * axis +
                                  hand.forearmRadiusM() * (std::cos(angle) * across + std::sin(angle) * up)).cast<float>());
    }
  HandPose start = truth;
  start[0] += 0.015;
  HandIcpOptions options;
  options.max_iterations = 30;
  options.temporal_weight = 0.0;
  const HandIcpResult result = trackHand(hand, start, start, input, options);
  EXPECT_LT(std::abs(result.theta[0] - truth[0]), 0.003);
  options.arm_weight = 0.0;
  EXPECT_NEAR(trackHand(hand, start, start, input, options).theta[0], start[0], 1e-9) << "no arm term, nothing moves it";
}

}  // namespace
}  // namespace hoi
