#include "tracking/hand_object_segmentation.h"

#include <gtest/gtest.h>

#include <cmath>

#include "synth/scenario.h"
#include "synth/sr300_cameras.h"
#include "core/tracking/tracking_scene.h"

namespace hoi {
namespace {

DepthPointCloud cloudOf(const cv::Mat& depth_m, const PinholeIntrinsics& camera) {
  DepthPreprocessOptions options;
  options.bilateral_radius_px = 0;
  return backProjectDepth(depth_m, camera, options);
}

// Pixel (u, v) of a render shows a point in front of the posed hand's wrist plane (the forearm cut's
// plane: the sphere-mesh's wrist spheres reach behind it, and there they count as forearm).
bool inFrontOfTheWrist(const HandModel& hand, const PosedHand& posed, const cv::Mat& depth_m,
                       const PinholeIntrinsics& camera, int u, int v) {
  const Eigen::Isometry3d& forearm = posed.joint_frames[static_cast<size_t>(hand.forearmJoint())];
  const Eigen::Vector3d p = camera.backProject(u, v, depth_m.at<float>(v, u));
  return (p - forearm.translation()).dot(forearm.linear().col(1)) >= 0.0;
}

TEST(HandObjectSegmentation, SeparatesHandObjectAndTable) {
  const Scenario s = buildScenario("movebox", 2);
  RgbdCameraRig rig;
  rig.depth = sr300CameraRig().depth;
  rig.color = rig.depth;  // the test renders colour in the depth camera's geometry
  const Eigen::Isometry3d W = s.frames[0].object_pose;
  // The object model: one view of the object alone, truly segmented.
  TsdfVolume volume(TsdfOptions{}, Eigen::Vector3d::Zero());
  const test::RenderedFrame alone = test::renderTrackingScene(rig.depth, nullptr, HandPose::Zero(), *s.object, W, s.table_height_y_m);
  volume.integrate(alone.depth_m, alone.classes, rig.depth, W);

  const HandPose theta = s.frames[0].theta;
  const test::RenderedFrame frame = test::renderTrackingScene(rig.depth, &s.hand, theta, *s.object, W, s.table_height_y_m);
  const DepthPointCloud cloud = cloudOf(frame.depth_m, rig.depth);
  const auto plane = fitSupportPlane(cloud, 0.004);
  ASSERT_TRUE(plane.has_value());
  EXPECT_GT(plane->normal.dot(Eigen::Vector3f(0, -1, 0)), 0.999f);
  EXPECT_NEAR(plane->offset, s.table_height_y_m, 0.002);

  for (bool colour : {true, false}) {
    SegmentationOptions options;
    options.use_colour = colour;
    const Segmentation seg = segmentHandObject(cloud, rig.depth, frame.colour, rig, s.hand, s.hand.pose(theta), volume, W, plane, options);
    int right[3] = {0, 0, 0}, total[3] = {0, 0, 0};
    for (int v = 0; v < frame.classes.rows; ++v)
      for (int u = 0; u < frame.classes.cols; ++u) {
        const int truth = frame.classes.at<std::uint8_t>(v, u);
        if (truth == 0) continue;
        if (truth == static_cast<int>(PixelClass::kHand) &&
            !inFrontOfTheWrist(s.hand, s.hand.pose(theta), frame.depth_m, rig.depth, u, v))
          continue;
        const int k = truth - 1;  // background, hand, object
        ++total[k];
        const int said = seg.classes.at<std::uint8_t>(v, u);
        // The table's band says nothing (kInvalid): neither hand nor object, which is right for background.
        right[k] += said == truth || (k == 0 && said == static_cast<int>(PixelClass::kInvalid));
      }
    ASSERT_GT(total[1], 200);
    ASSERT_GT(total[2], 200);
    EXPECT_GT(double(right[0]) / total[0], 0.99) << "background, colour " << colour;
    EXPECT_GT(double(right[1]) / total[1], 0.95) << "hand, colour " << colour;
    EXPECT_GT(double(right[2]) / total[2], 0.85) << "object, colour " << colour;
    EXPECT_EQ(seg.hand_points.size() + seg.object_points.size() > 0, true);
  }
}

TEST(HandObjectSegmentation, TheTableSeenFromAboveGivesGravitysDirection) {
  // A head-mounted camera pitched down by 53 degrees: the table fills the view, 0.5 m away along "down".
  const PinholeIntrinsics camera = sr300CameraRig().depth;
  const Eigen::Vector3d down(0.0, 0.6, 0.8);
  cv::Mat depth_m(camera.height, camera.width, CV_32FC1, cv::Scalar(0.0f));
  for (int v = 0; v < camera.height; ++v)
    for (int u = 0; u < camera.width; ++u) {
      const Eigen::Vector3d ray = camera.backProject(u, v, 1.0);
      if (down.dot(ray) > 0.0) depth_m.at<float>(v, u) = static_cast<float>(0.5 / down.dot(ray));
    }
  const DepthPointCloud cloud = cloudOf(depth_m, camera);
  SegmentationOptions options;
  const auto plane = fitTablePlane(cloud, options);
  ASSERT_TRUE(plane.has_value());
  EXPECT_GT((-plane->normal.cast<double>()).dot(down), std::cos(0.5 * M_PI / 180.0));  // within half a degree
  EXPECT_NEAR(plane->offset, 0.5, 0.002);
  options.support_plane_any_tilt = false;  // only near-horizontal tables: none here
  EXPECT_FALSE(fitTablePlane(cloud, options).has_value());
}

TEST(HandObjectSegmentation, APalmBeforeACameraThatSeesNoTableIsNoTable) {
  // Nothing behind the hand (a recording with no background): a flat patch 12 cm wide, 0.4 m away,
  // facing the camera, is most of the points, but smaller than a hand can be a table.
  const PinholeIntrinsics camera = sr300CameraRig().depth;
  cv::Mat depth_m(camera.height, camera.width, CV_32FC1, cv::Scalar(0.0f));
  for (int v = 0; v < camera.height; ++v)
    for (int u = 0; u < camera.width; ++u) {
      const Eigen::Vector3d p = camera.backProject(u, v, 0.4);
      if (std::abs(p.x()) < 0.06 && std::abs(p.y()) < 0.05) depth_m.at<float>(v, u) = 0.4f;
    }
  const DepthPointCloud palm = cloudOf(depth_m, camera);
  ASSERT_GT(palm.size(), 1000u);
  SegmentationOptions options;
  EXPECT_FALSE(fitTablePlane(palm, options).has_value());
  options.support_min_extent_m = 0.05;  // a smaller bound lets it through: the extent is what refuses it
  EXPECT_TRUE(fitTablePlane(palm, options).has_value());
}

// A cloud of the given camera-frame points, each at its own pixel.
DepthPointCloud cloudAt(const std::vector<Eigen::Vector3d>& points, const PinholeIntrinsics& camera) {
  DepthPointCloud cloud;
  for (const Eigen::Vector3d& p : points) {
    const Eigen::Vector2d pixel = camera.project(p);
    cloud.points.push_back(p.cast<float>());
    cloud.normals.push_back(Eigen::Vector3f::UnitZ());
    cloud.pixels.emplace_back(static_cast<int>(std::lround(pixel.x())), static_cast<int>(std::lround(pixel.y())));
  }
  return cloud;
}

TEST(HandObjectSegmentation, TheForearmBehindTheWristIsArmAndClutterBesideItBackground) {
  const HandModel hand = HandModel::makeDefaultRightHand();
  const HandPose theta = hand.restPose();
  const PosedHand posed = hand.pose(theta);
  const Eigen::Isometry3d forearm = posed.joint_frames[static_cast<size_t>(hand.forearmJoint())];
  const Eigen::Vector3d up_the_arm = -forearm.linear().col(1), dorsal = forearm.linear().col(2);
  const Eigen::Vector3d on_arm = forearm.translation() + 0.03 * up_the_arm + hand.forearmRadiusM() * dorsal;
  const Eigen::Vector3d beside_arm = forearm.translation() + 0.03 * up_the_arm + (hand.forearmRadiusM() + 0.04) * dorsal;
  const Eigen::Vector3d on_palm = posed.centres[0] + hand.spheres()[0].radius * dorsal;
  RgbdCameraRig rig;
  rig.depth = sr300CameraRig().depth;
  const DepthPointCloud cloud = cloudAt({on_arm, beside_arm, on_palm}, rig.depth);
  TsdfVolume volume(TsdfOptions{}, Eigen::Vector3d::Zero());
  Eigen::Isometry3d far_object = Eigen::Isometry3d::Identity();
  far_object.translation() = Eigen::Vector3d(0.0, 0.0, 3.0);
  SegmentationOptions options;
  options.use_colour = false;
  Segmentation seg = segmentHandObject(cloud, rig.depth, cv::Mat(), rig, hand, posed, volume, far_object, std::nullopt, options);
  auto label = [&](int i) { return static_cast<PixelClass>(seg.classes.at<std::uint8_t>(cloud.pixels[i].y(), cloud.pixels[i].x())); };
  EXPECT_EQ(label(0), PixelClass::kArm);
  EXPECT_EQ(label(1), PixelClass::kBackground);
  EXPECT_EQ(label(2), PixelClass::kHand);
  EXPECT_EQ(seg.arm_points, std::vector<int>{0});
  options.forearm_cut_m = -1.0;  // no cut: no arm
  seg = segmentHandObject(cloud, rig.depth, cv::Mat(), rig, hand, posed, volume, far_object, std::nullopt, options);
  EXPECT_NE(label(0), PixelClass::kArm);
  EXPECT_TRUE(seg.arm_points.empty());
}

TEST(HandObjectSegmentation, TheHandRegionGrowsOverFingersThatMovedBeyondTheBand) {
  const Scenario s = buildScenario("movebox", 2);
  RgbdCameraRig rig;
  rig.depth = sr300CameraRig().depth;
  rig.color = rig.depth;
  const HandPose theta = s.frames[0].theta;
  Eigen::Isometry3d away = Eigen::Isometry3d::Identity();
  away.translation() = Eigen::Vector3d(0, 0, -5);
  const test::RenderedFrame frame = test::renderTrackingScene(rig.depth, &s.hand, theta, *s.object, away, 0.0);
  const DepthPointCloud cloud = cloudOf(frame.depth_m, rig.depth);
  // The prediction: the fingers 0.5 rad less flexed than the truth, so their tips lie centimetres off.
  HandPose predicted = theta;
  for (int f = 1; f < kFingerCount; ++f) predicted[fingerDofBase(f) + 1] -= 0.5;
  TsdfVolume volume(TsdfOptions{}, Eigen::Vector3d::Zero());
  auto handPixelsFound = [&](double grow_step_m) {
    SegmentationOptions options;
    options.use_colour = false;
    options.hand_grow_step_m = grow_step_m;
    const Segmentation seg =
        segmentHandObject(cloud, rig.depth, frame.colour, rig, s.hand, s.hand.pose(predicted), volume, away, std::nullopt, options);
    int found = 0, total = 0;
    for (int v = 0; v < frame.classes.rows; ++v)
      for (int u = 0; u < frame.classes.cols; ++u)
        if (frame.classes.at<std::uint8_t>(v, u) == static_cast<int>(PixelClass::kHand) &&
            inFrontOfTheWrist(s.hand, s.hand.pose(theta), frame.depth_m, rig.depth, u, v)) {
          ++total;
          found += seg.classes.at<std::uint8_t>(v, u) == static_cast<int>(PixelClass::kHand);
        }
    return double(found) / total;
  };
  const double banded = handPixelsFound(0.0), grown = handPixelsFound(0.008);
  EXPECT_GT(grown, 0.97);
  EXPECT_GT(grown, banded + 0.03) << "band only " << banded;
}

// Before the first fusion the object is the surface at the initial pose: a can 15 cm beside it, in
// reach of the first region, is background (it would be fused into the model otherwise).
TEST(HandObjectSegmentation, BeforeTheFirstFusionTheObjectIsTheSurfaceAtItsPoseNotClutterBesideIt) {
  const HandModel hand = HandModel::makeDefaultRightHand();
  HandPose theta = hand.restPose();
  setWristInTheta(theta, Eigen::Isometry3d(Eigen::Translation3d(0.0, 0.0, 3.0)), theta);  // out of the way
  RgbdCameraRig rig;
  rig.depth = sr300CameraRig().depth;
  // Two 6 cm squares facing the camera at 0.5 m: the object at x = 0, the clutter at x = 0.15.
  std::vector<Eigen::Vector3d> points;
  std::vector<bool> on_object;
  for (int v = 0; v < rig.depth.height; ++v)
    for (int u = 0; u < rig.depth.width; ++u) {
      const Eigen::Vector3d p = rig.depth.backProject(u, v, 0.5);
      const bool object = std::abs(p.x()) < 0.03 && std::abs(p.y()) < 0.03;
      const bool clutter = std::abs(p.x() - 0.15) < 0.03 && std::abs(p.y()) < 0.03;
      if (!object && !clutter) continue;
      points.push_back(p);
      on_object.push_back(object);
    }
  const DepthPointCloud cloud = cloudAt(points, rig.depth);
  const TsdfVolume volume(TsdfOptions{}, Eigen::Vector3d::Zero());  // nothing fused yet
  const Eigen::Isometry3d pose(Eigen::Translation3d(0.0, 0.0, 0.52));  // the object's middle, behind its face
  SegmentationOptions options;
  options.use_colour = false;
  options.first_object_step_m = 0.02;  // the rule on (off by default)
  ASSERT_LT(0.15, 0.75 * volume.options().volume_size_m) << "the clutter is in reach of the first region";
  const auto objectShare = [&](const Segmentation& seg, bool of_object) {
    int object = 0, total = 0;
    for (size_t i = 0; i < points.size(); ++i) {
      if (on_object[i] != of_object) continue;
      ++total;
      object += seg.classes.at<std::uint8_t>(cloud.pixels[i].y(), cloud.pixels[i].x()) == static_cast<std::uint8_t>(PixelClass::kObject);
    }
    return static_cast<double>(object) / total;
  };
  Segmentation seg = segmentHandObject(cloud, rig.depth, cv::Mat(), rig, hand, hand.pose(theta), volume, pose, std::nullopt, options);
  EXPECT_EQ(objectShare(seg, true), 1.0);
  EXPECT_EQ(objectShare(seg, false), 0.0);
  options.first_object_step_m = 0.0;  // the default: every candidate near the pose
  seg = segmentHandObject(cloud, rig.depth, cv::Mat(), rig, hand, hand.pose(theta), volume, pose, std::nullopt, options);
  EXPECT_EQ(objectShare(seg, false), 1.0);
}

}  // namespace
}  // namespace hoi
