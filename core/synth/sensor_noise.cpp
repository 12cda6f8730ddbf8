#include "synth/sensor_noise.h"

#include <algorithm>
#include <cmath>
#include <opencv2/core.hpp>
#include <random>

#include "io/error.h"

namespace hoi {
namespace {
// Independent, reproducible streams per frame and purpose.
std::mt19937 frameGenerator(unsigned seed, int frame_index, unsigned stream) {
  std::seed_seq sequence{seed, static_cast<unsigned>(frame_index), stream};
  return std::mt19937(sequence);
}
}  // namespace

void SensorNoiseOptions::validate() const {
  auto check = [](double v, double lo, double hi, const char* field) {
    requireInRange(v, lo, hi, std::string("noise.") + field);
  };
  check(axial_sigma_at_half_metre_m, 0, 0.05, "axial_sigma_at_half_metre_m");
  check(quantization_at_half_metre_m, 0, 0.05, "quantization_at_half_metre_m");
  check(silhouette_jump_m, 0.001, 1, "silhouette_jump_m");
  check(silhouette_dropout_probability, 0, 1, "silhouette_dropout_probability");
  check(grazing_cos_threshold, 0, 1, "grazing_cos_threshold");
  check(dropout_probability, 0, 1, "dropout_probability");
  check(color_sigma, 0, 50, "color_sigma");
}

cv::Mat applyDepthNoise(const cv::Mat& depth_m, const cv::Mat& normals, const PinholeIntrinsics& camera,
                        const SensorNoiseOptions& o, unsigned seed, int frame_index) {
  std::mt19937 rng = frameGenerator(seed, frame_index, 1);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  cv::Mat out = cv::Mat::zeros(depth_m.size(), CV_32FC1);
  const int rows = depth_m.rows, cols = depth_m.cols;
  for (int v = 0; v < rows; ++v)
    for (int u = 0; u < cols; ++u) {
      const float z = depth_m.at<float>(v, u);
      // Draw every random number for every pixel so that the stream does not depend on content.
      const double noise = gauss(rng), drop = unit(rng), edge = unit(rng);
      if (z <= 0.0f) continue;
      if (drop < o.dropout_probability) continue;
      bool silhouette = false;
      for (const auto& d : {cv::Point(1, 0), cv::Point(-1, 0), cv::Point(0, 1), cv::Point(0, -1)}) {
        const int x = u + d.x, y = v + d.y;
        if (x < 0 || y < 0 || x >= cols || y >= rows) continue;
        const float n = depth_m.at<float>(y, x);
        if (n <= 0.0f || n - z > o.silhouette_jump_m) silhouette = true;
      }
      if (silhouette && edge < o.silhouette_dropout_probability) continue;
      if (!normals.empty()) {
        const cv::Vec3f n = normals.at<cv::Vec3f>(v, u);
        const Eigen::Vector3d ray = camera.rayThrough(u, v);
        if (std::abs(ray.dot(Eigen::Vector3d(n[0], n[1], n[2]))) < o.grazing_cos_threshold) continue;
      }
      const double s = (z / 0.5) * (z / 0.5);
      double noisy = z + o.axial_sigma_at_half_metre_m * s * noise;
      const double step = o.quantization_at_half_metre_m * s;
      if (step > 0) noisy = std::round(noisy / step) * step;
      out.at<float>(v, u) = static_cast<float>(noisy);
    }
  return out;
}

cv::Mat applyColorNoise(const cv::Mat& color, const SensorNoiseOptions& o, unsigned seed, int frame_index) {
  std::mt19937 rng = frameGenerator(seed, frame_index, 2);
  std::normal_distribution<double> gauss(0.0, o.color_sigma);
  cv::Mat out = color.clone();
  for (int v = 0; v < out.rows; ++v)
    for (int u = 0; u < out.cols; ++u) {
      cv::Vec3b& p = out.at<cv::Vec3b>(v, u);
      for (int c = 0; c < 3; ++c) p[c] = static_cast<uint8_t>(std::clamp(p[c] + gauss(rng), 0.0, 255.0));
    }
  return out;
}

}  // namespace hoi
