#include "tracking/hand_object_segmentation.h"

#include <gtest/gtest.h>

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

}  // namespace
}  // namespace hoi
