#include "tracking/depth_preprocessing.h"

#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include "base/error.h"

namespace hoi {
namespace {

PinholeIntrinsics smallCamera() { return {64, 48, 60.0, 60.0, 31.5, 23.5}; }

cv::Mat planeDepthRaw(double z_m, double scale) {
  return cv::Mat(48, 64, CV_16UC1, cv::Scalar(static_cast<int>(z_m / scale)));
}

TEST(DepthPreprocessing, FrontoParallelPlaneBackProjectsFlatWithCameraFacingNormals) {
  DepthPreprocessOptions options;
  const auto cloud = preprocessDepth(planeDepthRaw(0.5, 0.001), 0.001, smallCamera(), options);
  ASSERT_EQ(cloud.size(), 64u * 48u);
  for (size_t i = 0; i < cloud.size(); ++i) {
    EXPECT_NEAR(cloud.points[i].z(), 0.5f, 1e-6);
    EXPECT_NEAR(cloud.normals[i].z(), -1.0f, 1e-5);
  }
  // Pixel (0, 0) back-projects through the intrinsics.
  EXPECT_NEAR(cloud.points[0].x(), (0 - 31.5) / 60.0 * 0.5, 1e-6);
}

TEST(DepthPreprocessing, RangeGateDropsNearFarAndMissing) {
  DepthPreprocessOptions options;
  cv::Mat raw = planeDepthRaw(0.5, 0.001);
  raw.at<uint16_t>(0, 0) = 0;     // missing
  raw.at<uint16_t>(0, 1) = 100;   // 0.1 m: too near
  raw.at<uint16_t>(0, 2) = 5000;  // 5 m: too far
  const cv::Mat metres = depthToMetres(raw, 0.001, options);
  EXPECT_EQ(metres.at<float>(0, 0), 0.0f);
  EXPECT_EQ(metres.at<float>(0, 1), 0.0f);
  EXPECT_EQ(metres.at<float>(0, 2), 0.0f);
  EXPECT_FLOAT_EQ(metres.at<float>(0, 3), 0.5f);
}

TEST(DepthPreprocessing, BilateralKeepsStepsSharpAndIgnoresHoles) {
  DepthPreprocessOptions options;
  cv::Mat depth(48, 64, CV_32FC1, cv::Scalar(0.5f));
  depth.colRange(32, 64).setTo(0.7f);  // a 20 cm step
  depth.at<float>(10, 10) = 0.0f;      // a hole
  const cv::Mat filtered = bilateralFilterDepth(depth, options);
  EXPECT_NEAR(filtered.at<float>(20, 31), 0.5f, 1e-4);  // no blending across the step
  EXPECT_NEAR(filtered.at<float>(20, 32), 0.7f, 1e-4);
  EXPECT_EQ(filtered.at<float>(10, 10), 0.0f);          // holes stay holes
  EXPECT_NEAR(filtered.at<float>(10, 11), 0.5f, 1e-6);  // neighbours are not pulled to 0
}

TEST(DepthPreprocessing, BilateralReducesNoiseOnAPlane) {
  DepthPreprocessOptions options;
  cv::Mat depth(48, 64, CV_32FC1);
  cv::RNG rng(7);
  for (int v = 0; v < 48; ++v)
    for (int u = 0; u < 64; ++u) depth.at<float>(v, u) = 0.5f + static_cast<float>(rng.gaussian(0.002));
  const cv::Mat filtered = bilateralFilterDepth(depth, options);
  auto rms = [](const cv::Mat& m) {
    double sum = 0;
    for (int v = 5; v < 43; ++v)
      for (int u = 5; u < 59; ++u) sum += std::pow(m.at<float>(v, u) - 0.5, 2);
    return std::sqrt(sum / (38 * 54));
  };
  EXPECT_LT(rms(filtered), 0.5 * rms(depth));
}

TEST(DepthPreprocessing, TiltedPlaneNormal) {
  // z = 0.5 + 0.5 x: normal proportional to (0.5, 0, -1) facing the camera.
  const PinholeIntrinsics k = smallCamera();
  cv::Mat depth(48, 64, CV_32FC1);
  for (int v = 0; v < 48; ++v)
    for (int u = 0; u < 64; ++u) {
      const double xr = (u - k.cx) / k.fx;  // x = xr z, z = 0.5 + 0.5 xr z
      depth.at<float>(v, u) = static_cast<float>(0.5 / (1.0 - 0.5 * xr));
    }
  const auto cloud = backProjectDepth(depth, k, DepthPreprocessOptions());
  const Eigen::Vector3f expected = Eigen::Vector3f(0.5f, 0.0f, -1.0f).normalized();
  EXPECT_GT(cloud.normals[24 * 64 + 32].dot(expected), 0.9999f);
}

TEST(DepthPreprocessing, ValidateNamesTheField) {
  DepthPreprocessOptions options;
  options.max_depth_m = 0.1;
  try {
    options.validate();
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "preprocess.max_depth_m");
  }
  options = DepthPreprocessOptions();
  options.bilateral_radius_px = 50;
  EXPECT_THROW(options.validate(), InputError);
}

TEST(DepthPreprocessing, DownsamplingKeepsTheFrontSurfaceOfABlockAcrossAnEdge) {
  cv::Mat raw(4, 4, CV_16UC1, cv::Scalar(0));
  raw.at<std::uint16_t>(0, 0) = 1000; raw.at<std::uint16_t>(0, 1) = 1004;  // a flat block with one hole
  raw.at<std::uint16_t>(1, 0) = 1002;
  raw.at<std::uint16_t>(0, 2) = 1000; raw.at<std::uint16_t>(0, 3) = 3000;  // an edge: the front wins
  raw.at<std::uint16_t>(1, 2) = 3000; raw.at<std::uint16_t>(1, 3) = 1002;
  const cv::Mat half = downsampleDepth(raw, 2);
  ASSERT_EQ(half.cols, 2);
  ASSERT_EQ(half.rows, 2);
  EXPECT_EQ(half.at<std::uint16_t>(0, 0), 1002);
  EXPECT_EQ(half.at<std::uint16_t>(0, 1), 1001);
  EXPECT_EQ(half.at<std::uint16_t>(1, 0), 0) << "no depth stays no depth";
  EXPECT_EQ(downsampleDepth(raw, 1).at<std::uint16_t>(0, 3), 3000);
  // The reduced image and the scaled intrinsics see a point at the same place.
  const PinholeIntrinsics full{640, 480, 475.0, 475.0, 316.5, 245.0}, reduced = full.scaled(0.5);
  const Eigen::Vector3d p(0.05, -0.03, 0.4);
  EXPECT_NEAR((reduced.project(p) + Eigen::Vector2d::Constant(0.5)).x() * 2.0, (full.project(p) + Eigen::Vector2d::Constant(0.5)).x(), 1e-9);
}

}  // namespace
}  // namespace hoi
