#include "synth/sensor_noise.h"

#include <algorithm>
#include <cmath>
#include <opencv2/core.hpp>
#include <random>

#include "base/error.h"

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

void Sr300ArtefactOptions::validate() const {
  requireInRange(depth_bias_per_m2, -0.1, 0.1, "artefacts.depth_bias_per_m2");
  requireInRange(flying_pixel_probability, 0, 1, "artefacts.flying_pixel_probability");
  requireInRange(flying_pixel_jump_m, 0.001, 1, "artefacts.flying_pixel_jump_m");
  requireInRange(projector_baseline_m, 0, 0.2, "artefacts.projector_baseline_m");
  requireInRange(dark_level, 0, 1, "artefacts.dark_level");
  requireInRange(dark_dropout_probability, 0, 1, "artefacts.dark_dropout_probability");
  requireInRange(lag_jump_m, 0.001, 1, "artefacts.lag_jump_m");
  requireInRange(lag_probability, 0, 1, "artefacts.lag_probability");
}

cv::Mat applySr300Artefacts(const cv::Mat& depth_m, const cv::Mat& previous_depth_m, const cv::Mat& grey,
                            const PinholeIntrinsics& camera, const Sr300ArtefactOptions& o, unsigned seed,
                            int frame_index) {
  std::mt19937 rng = frameGenerator(seed, frame_index, 3);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const int rows = depth_m.rows, cols = depth_m.cols;
  cv::Mat out = depth_m.clone();
  // The projector's shadow: background pixel u (depth z) is hidden from the projector when a nearer
  // pixel u + k to its right (depth z') has a disparity shift f b (1/z' - 1/z) of at least k.
  if (o.projector_baseline_m > 0.0) {
    const double fb = camera.fx * o.projector_baseline_m;
    for (int v = 0; v < rows; ++v)
      for (int u = 0; u < cols; ++u) {
        const float z = depth_m.at<float>(v, u);
        if (z <= 0.0f) continue;
        for (int k = 1; u + k < cols; ++k) {
          const float zn = depth_m.at<float>(v, u + k);
          if (zn <= 0.0f || zn >= z) continue;
          const double shift = fb * (1.0 / zn - 1.0 / z);
          if (shift >= k) {
            out.at<float>(v, u) = 0.0f;
            break;
          }
          if (k > fb * (1.0 / 0.05)) break;  // beyond any shift a surface farther than 5 cm could make
        }
      }
  }
  for (int v = 0; v < rows; ++v)
    for (int u = 0; u < cols; ++u) {
      const double flying = unit(rng), blend = unit(rng), dark = unit(rng);
      float& z = out.at<float>(v, u);
      if (z <= 0.0f) continue;
      if (!grey.empty() && grey.at<float>(v, u) < o.dark_level && dark < o.dark_dropout_probability) {
        z = 0.0f;
        continue;
      }
      // Flying pixels: the largest depth step to a 4-neighbour.
      float other = 0.0f;
      for (const auto& d : {cv::Point(1, 0), cv::Point(-1, 0), cv::Point(0, 1), cv::Point(0, -1)}) {
        const int x = u + d.x, y = v + d.y;
        if (x < 0 || y < 0 || x >= cols || y >= rows) continue;
        const float n = depth_m.at<float>(y, x);
        if (n > 0.0f && std::abs(n - depth_m.at<float>(v, u)) > std::abs(other - depth_m.at<float>(v, u))) other = n;
      }
      if (other > 0.0f && std::abs(other - z) > o.flying_pixel_jump_m && flying < o.flying_pixel_probability)
        z = static_cast<float>(z + blend * (other - z));
      z = static_cast<float>(z + o.depth_bias_per_m2 * z * z);
    }
  // Lag: where the surface moved, some pixels still show the previous frame.
  if (!previous_depth_m.empty() && previous_depth_m.size() == out.size())
    for (int v = 0; v < rows; ++v)
      for (int u = 0; u < cols; ++u) {
        const double lag = unit(rng);
        const float before = previous_depth_m.at<float>(v, u);
        float& z = out.at<float>(v, u);
        if (before > 0.0f && std::abs(before - z) > o.lag_jump_m && lag < o.lag_probability) z = before;
      }
  return out;
}

}  // namespace hoi
