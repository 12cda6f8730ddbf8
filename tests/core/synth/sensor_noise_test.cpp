#include "synth/sensor_noise.h"

#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include "base/error.h"
#include "synth/sr300_cameras.h"

namespace hoi {
namespace {

// A wall at 1 m with a near block at 0.5 m in the middle columns.
cv::Mat wallWithBlock(const PinholeIntrinsics& k) {
  cv::Mat depth(k.height, k.width, CV_32FC1, cv::Scalar(1.0f));
  depth(cv::Rect(140, 0, 40, k.height)).setTo(0.5f);
  return depth;
}

Sr300ArtefactOptions only(void (*set)(Sr300ArtefactOptions&)) {
  Sr300ArtefactOptions o;
  o.depth_bias_per_m2 = 0.0;
  o.flying_pixel_probability = 0.0;
  o.projector_baseline_m = 0.0;
  o.dark_dropout_probability = 0.0;
  o.lag_probability = 0.0;
  set(o);
  return o;
}

TEST(Sr300Artefacts, TheProjectorsShadowLiesLeftOfANearEdgeAndIsAsWideAsTheDisparity) {
  const PinholeIntrinsics k = sr300CameraRig().depth;
  const auto o = only([](Sr300ArtefactOptions& a) { a.projector_baseline_m = 0.025; });
  const cv::Mat out = applySr300Artefacts(wallWithBlock(k), {}, {}, k, o, 1, 0);
  // f b (1/0.5 - 1/1) = 236.6 * 0.025 = 5.9 px: columns 135..139 are shadowed, 134 is not.
  const int row = 100;
  for (int u = 135; u < 140; ++u) EXPECT_EQ(out.at<float>(row, u), 0.0f) << u;
  EXPECT_GT(out.at<float>(row, 133), 0.0f);
  EXPECT_GT(out.at<float>(row, 181), 0.0f) << "no shadow on the right of the block";
  EXPECT_FLOAT_EQ(out.at<float>(row, 150), 0.5f) << "the block itself is seen";
}

TEST(Sr300Artefacts, BiasGrowsWithDistanceAndDarkSurfacesLoseDepth) {
  const PinholeIntrinsics k = sr300CameraRig().depth;
  const auto bias = only([](Sr300ArtefactOptions& a) { a.depth_bias_per_m2 = 0.004; });
  const cv::Mat out = applySr300Artefacts(wallWithBlock(k), {}, {}, k, bias, 1, 0);
  EXPECT_NEAR(out.at<float>(10, 10), 1.004, 1e-6);
  EXPECT_NEAR(out.at<float>(10, 150), 0.501, 1e-6);
  const auto dark = only([](Sr300ArtefactOptions& a) { a.dark_dropout_probability = 1.0; });
  cv::Mat grey(k.height, k.width, CV_32FC1, cv::Scalar(0.8f));
  grey(cv::Rect(0, 0, 50, 50)).setTo(0.05f);
  const cv::Mat holes = applySr300Artefacts(wallWithBlock(k), {}, grey, k, dark, 1, 0);
  EXPECT_EQ(cv::countNonZero(holes(cv::Rect(0, 0, 50, 50))), 0);
  EXPECT_EQ(cv::countNonZero(holes(cv::Rect(60, 60, 50, 50))), 50 * 50);
}

TEST(Sr300Artefacts, FlyingPixelsLieBetweenTheSidesAndLagKeepsThePreviousFrame) {
  const PinholeIntrinsics k = sr300CameraRig().depth;
  const auto flying = only([](Sr300ArtefactOptions& a) { a.flying_pixel_probability = 1.0; });
  const cv::Mat out = applySr300Artefacts(wallWithBlock(k), {}, {}, k, flying, 3, 0);
  const float edge = out.at<float>(50, 139);
  EXPECT_GE(edge, 0.5f);
  EXPECT_LE(edge, 1.0f);
  EXPECT_FLOAT_EQ(out.at<float>(50, 100), 1.0f) << "away from edges nothing flies";
  const auto lag = only([](Sr300ArtefactOptions& a) { a.lag_probability = 1.0; });
  const cv::Mat previous(k.height, k.width, CV_32FC1, cv::Scalar(0.7f));
  const cv::Mat lagged = applySr300Artefacts(wallWithBlock(k), previous, {}, k, lag, 1, 1);
  EXPECT_FLOAT_EQ(lagged.at<float>(10, 10), 0.7f);
  // Reproducible: the same seed and frame, the same output.
  const auto all = Sr300ArtefactOptions();
  const cv::Mat a = applySr300Artefacts(wallWithBlock(k), {}, {}, k, all, 5, 2);
  const cv::Mat b = applySr300Artefacts(wallWithBlock(k), {}, {}, k, all, 5, 2);
  EXPECT_EQ(cv::countNonZero(a != b), 0);
  Sr300ArtefactOptions bad;
  bad.lag_probability = 2.0;
  EXPECT_THROW(bad.validate(), InputError);
}

}  // namespace
}  // namespace hoi
