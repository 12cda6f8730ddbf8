#include "synth/mesh_renderer.h"

#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include "synth/sensor_noise.h"
#include "synth/sr300_cameras.h"

namespace hoi {
namespace {

TriangleMesh quad(double z_left, double z_right) {
  TriangleMesh m;
  m.vertices = {{-1, -1, z_left}, {1, -1, z_right}, {1, 1, z_right}, {-1, 1, z_left}};
  m.faces = {{0, 1, 2}, {0, 2, 3}};
  return m;
}

TEST(MeshRenderer, PlanesRenderToTheAnalyticDepth) {
  const PinholeIntrinsics k = sr300CameraRig().depth;
  const TriangleMesh tilted = quad(0.6, 1.0);  // z = 0.8 + 0.2 x
  const MeshRenderedView view = renderMeshes({{&tilted, nullptr, Eigen::Isometry3d::Identity(), SceneLabel::kBackground, {}}},
                                             k, Eigen::Isometry3d::Identity(), MeshRenderOptions());
  for (int v = 0; v < k.height; v += 11)
    for (int u = 0; u < k.width; u += 7) {
      // Ray x = a z, a = (u - cx) / fx: z = 0.8 + 0.2 a z.
      const double a = (u - k.cx) / k.fx;
      EXPECT_NEAR(view.depth_m.at<float>(v, u), 0.8 / (1.0 - 0.2 * a), 1e-5) << u << "," << v;
    }
}

TEST(MeshRenderer, SphereRendersToTheAnalyticDepthAndOccludes) {
  const PinholeIntrinsics k = sr300CameraRig().depth;
  const Eigen::Vector3d centre(0.02, -0.01, 0.45);
  const double radius = 0.03;
  const TriangleMesh sphere = makeIcosphere(centre, radius, 5);
  const TriangleMesh wall = quad(0.7, 0.7);
  const MeshRenderedView view = renderMeshes(
      {{&wall, nullptr, Eigen::Isometry3d::Identity(), SceneLabel::kBackground, {}},
       {&sphere, nullptr, Eigen::Isometry3d::Identity(), SceneLabel::kObject, {}}},
      k, Eigen::Isometry3d::Identity(), MeshRenderOptions());
  int hits = 0;
  for (int v = 0; v < k.height; ++v)
    for (int u = 0; u < k.width; ++u) {
      if (view.labels.at<uint8_t>(v, u) != static_cast<uint8_t>(SceneLabel::kObject)) continue;
      ++hits;
      const Eigen::Vector3d p = k.backProject(u, v, view.depth_m.at<float>(v, u));
      // Within the tessellation error of a 5-times subdivided icosahedron (0.02 mm at 3 cm) except
      // at the rim, where the surface is seen edge-on.
      const double off = (p - centre).norm() - radius;
      if ((p - centre).normalized().dot((p).normalized()) < -0.3) {
        EXPECT_NEAR(off, 0.0, 1e-4);
      }
    }
  const double expected = M_PI * std::pow(k.fx * radius / centre.z(), 2);
  EXPECT_NEAR(hits, expected, 0.05 * expected);
  const Eigen::Vector2d c = k.project(centre);
  EXPECT_NEAR(view.depth_m.at<float>(std::lround(c.y()), std::lround(c.x())), centre.z() - radius, 1e-4);
  EXPECT_NEAR(view.depth_m.at<float>(5, 5), 0.7, 1e-6);
}

TEST(SensorNoise, SameSeedSameNoiseAndPlausibleMagnitude) {
  cv::Mat depth(240, 320, CV_32FC1, cv::Scalar(0.5f));
  const PinholeIntrinsics k = sr300CameraRig().depth;
  SensorNoiseOptions options;
  const cv::Mat a = applyDepthNoise(depth, cv::Mat(), k, options, 7, 3);
  const cv::Mat b = applyDepthNoise(depth, cv::Mat(), k, options, 7, 3);
  const cv::Mat c = applyDepthNoise(depth, cv::Mat(), k, options, 8, 3);
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0);
  EXPECT_GT(cv::norm(a, c, cv::NORM_INF), 0.0);
  int valid = 0;
  double sum2 = 0.0;
  for (int v = 0; v < 240; ++v)
    for (int u = 0; u < 320; ++u) {
      const float z = a.at<float>(v, u);
      if (z == 0.0f) continue;
      ++valid;
      sum2 += (z - 0.5) * (z - 0.5);
    }
  const double rms = std::sqrt(sum2 / valid);
  EXPECT_GT(rms, 0.5 * options.axial_sigma_at_half_metre_m);
  EXPECT_LT(rms, 2.0 * options.axial_sigma_at_half_metre_m);
  // Dropouts and image-border silhouettes remove a few percent at most.
  EXPECT_GT(valid, 0.95 * 240 * 320);
}

TEST(SensorNoise, SilhouettesAndGrazingSurfacesLoseDepth) {
  const PinholeIntrinsics k = sr300CameraRig().depth;
  cv::Mat depth(240, 320, CV_32FC1, cv::Scalar(0.8f));
  depth(cv::Rect(100, 80, 60, 60)).setTo(0.5f);
  cv::Mat normals(240, 320, CV_32FC3, cv::Scalar(0, 0, -1));
  normals(cv::Rect(200, 112, 40, 20)).setTo(cv::Scalar(0, 1, 0));  // seen edge-on near the optical axis
  SensorNoiseOptions options;
  options.dropout_probability = 0.0;
  const cv::Mat out = applyDepthNoise(depth, normals, k, options, 1, 0);
  int silhouette_lost = 0;
  for (int v = 81; v < 139; ++v) silhouette_lost += out.at<float>(v, 100) == 0.0f;
  EXPECT_GT(silhouette_lost, 20);
  EXPECT_EQ(cv::countNonZero(out(cv::Rect(201, 113, 38, 18))), 0);
  EXPECT_GT(out.at<float>(110, 130), 0.49f);
}

}  // namespace
}  // namespace hoi
