#include "synth/primitive_scene.h"

#include <gtest/gtest.h>

#include "geometry/rigid_transform.h"

namespace hoi {
namespace {

PinholeIntrinsics camera() { return {320, 240, 236.6, 236.6, 158.3, 122.6}; }

TEST(PrimitiveScene, PlaneRendersAtItsDepthEverywhere) {
  const std::vector<ScenePrimitive> scene = {
      ScenePrimitive::plane({0, 0, 0.8}, {0, 0, -1}, SceneLabel::kBackground)};
  const RenderedView view = renderDepth(scene, camera());
  for (int v = 0; v < 240; v += 17)
    for (int u = 0; u < 320; u += 13) EXPECT_NEAR(view.depth_m.at<float>(v, u), 0.8f, 1e-6);
}

TEST(PrimitiveScene, SphereDepthMatchesTheAnalyticSurface) {
  const Eigen::Vector3d centre(0.02, -0.01, 0.5);
  const double radius = 0.04;
  const std::vector<ScenePrimitive> scene = {ScenePrimitive::sphere(centre, radius, SceneLabel::kObject)};
  const PinholeIntrinsics k = camera();
  const RenderedView view = renderDepth(scene, k);
  int hits = 0;
  for (int v = 0; v < 240; ++v)
    for (int u = 0; u < 320; ++u) {
      const float z = view.depth_m.at<float>(v, u);
      if (z == 0.0f) continue;
      ++hits;
      // The back-projected point lies on the sphere.
      const Eigen::Vector3d p = k.backProject(u, v, z);
      EXPECT_NEAR((p - centre).norm(), radius, 1e-6);
      EXPECT_EQ(view.labels.at<uint8_t>(v, u), static_cast<uint8_t>(SceneLabel::kObject));
    }
  // Silhouette area ~ pi (f r / z)^2 pixels.
  const double expected = M_PI * std::pow(236.6 * radius / 0.5, 2);
  EXPECT_NEAR(hits, expected, 0.05 * expected);
  // Nearest point straight ahead of the centre.
  const Eigen::Vector2d c = k.project(centre);
  EXPECT_NEAR(view.depth_m.at<float>(std::lround(c.y()), std::lround(c.x())), 0.5 - radius, 2e-4);
}

TEST(PrimitiveScene, NearerPrimitiveOccludes) {
  const std::vector<ScenePrimitive> scene = {
      ScenePrimitive::plane({0, 0, 0.8}, {0, 0, -1}, SceneLabel::kBackground),
      ScenePrimitive::box(rigidFromAxisAngle({0, 0, 0}, {0, 0, 0.6}), {0.05, 0.05, 0.05}, SceneLabel::kObject),
      ScenePrimitive::capsule({-0.02, 0, 0.4}, {0.02, 0, 0.4}, 0.01, SceneLabel::kHand)};
  const RenderedView view = renderDepth(scene, camera());
  const int u = 158, v = 123;
  EXPECT_NEAR(view.depth_m.at<float>(v, u), 0.39f, 1e-3);
  EXPECT_EQ(view.labels.at<uint8_t>(v, u), static_cast<uint8_t>(SceneLabel::kHand));
  EXPECT_NEAR(view.depth_m.at<float>(v + 20, u), 0.55f, 1e-5);  // box front face
  EXPECT_EQ(view.labels.at<uint8_t>(v + 20, u), static_cast<uint8_t>(SceneLabel::kObject));
  EXPECT_EQ(view.labels.at<uint8_t>(5, 5), static_cast<uint8_t>(SceneLabel::kBackground));
}

TEST(PrimitiveScene, ColourRenderShadesAndQuantizeRounds) {
  std::vector<ScenePrimitive> scene = {ScenePrimitive::sphere({0, 0, 0.5}, 0.05, SceneLabel::kHand)};
  scene[0].albedo_bgr = {0.0, 0.0, 1.0};
  const RenderedView view = renderColor(scene, camera());
  const cv::Vec3b centre = view.color.at<cv::Vec3b>(123, 158);
  EXPECT_EQ(centre[0], 0);
  EXPECT_GT(centre[2], 240);  // facing the headlight
  const cv::Mat raw = quantizeDepth(view.depth_m, 0.000125);
  EXPECT_EQ(raw.at<uint16_t>(123, 158), static_cast<uint16_t>(std::lround(view.depth_m.at<float>(123, 158) / 0.000125)));
  EXPECT_EQ(raw.at<uint16_t>(0, 0), 0);
}

}  // namespace
}  // namespace hoi
