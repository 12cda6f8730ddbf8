#include "tracking/depth_preprocessing.h"

#include <cmath>

#include "io/error.h"

namespace hoi {
namespace {
void requireRange(double value, double lo, double hi, const char* field) {
  if (!std::isfinite(value) || value < lo || value > hi)
    throw InputError(std::string("preprocess.") + field,
                     "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " +
                         std::to_string(value));
}
}  // namespace

void DepthPreprocessOptions::validate() const {
  requireRange(min_depth_m, 0.0, 10.0, "min_depth_m");
  requireRange(max_depth_m, 0.0, 20.0, "max_depth_m");
  if (max_depth_m <= min_depth_m)
    throw InputError("preprocess.max_depth_m", "must be greater than preprocess.min_depth_m");
  requireRange(bilateral_radius_px, 0, 10, "bilateral_radius_px");
  requireRange(bilateral_sigma_space_px, 0.1, 20.0, "bilateral_sigma_space_px");
  requireRange(bilateral_sigma_depth_m, 1e-4, 1.0, "bilateral_sigma_depth_m");
  requireRange(normal_step_px, 1, 10, "normal_step_px");
  requireRange(max_normal_depth_jump_m, 1e-4, 1.0, "max_normal_depth_jump_m");
}

cv::Mat depthToMetres(const cv::Mat& raw_depth, double depth_scale_m,
                      const DepthPreprocessOptions& options) {
  if (raw_depth.type() != CV_16UC1)
    throw InputError("depth", "expected a 16-bit single-channel image");
  cv::Mat out(raw_depth.size(), CV_32FC1);
  const float lo = static_cast<float>(options.min_depth_m);
  const float hi = static_cast<float>(options.max_depth_m);
  const float scale = static_cast<float>(depth_scale_m);
  for (int v = 0; v < raw_depth.rows; ++v) {
    const uint16_t* src = raw_depth.ptr<uint16_t>(v);
    float* dst = out.ptr<float>(v);
    for (int u = 0; u < raw_depth.cols; ++u) {
      const float z = src[u] * scale;
      dst[u] = (src[u] != 0 && z >= lo && z <= hi) ? z : 0.0f;
    }
  }
  return out;
}

cv::Mat bilateralFilterDepth(const cv::Mat& depth_m, const DepthPreprocessOptions& options) {
  const int r = options.bilateral_radius_px;
  if (r == 0) return depth_m.clone();
  const int side = 2 * r + 1;
  std::vector<float> spatial(side * side);
  const double inv_2ss = 1.0 / (2.0 * options.bilateral_sigma_space_px * options.bilateral_sigma_space_px);
  for (int dy = -r; dy <= r; ++dy)
    for (int dx = -r; dx <= r; ++dx)
      spatial[(dy + r) * side + dx + r] = static_cast<float>(std::exp(-(dx * dx + dy * dy) * inv_2ss));
  const float inv_2sd = static_cast<float>(
      1.0 / (2.0 * options.bilateral_sigma_depth_m * options.bilateral_sigma_depth_m));
  cv::Mat out = cv::Mat::zeros(depth_m.size(), CV_32FC1);
  const int rows = depth_m.rows, cols = depth_m.cols;
  for (int v = 0; v < rows; ++v) {
    float* dst = out.ptr<float>(v);
    for (int u = 0; u < cols; ++u) {
      const float centre = depth_m.at<float>(v, u);
      if (centre <= 0.0f) continue;
      float sum = 0.0f, weight_sum = 0.0f;
      for (int dy = -r; dy <= r; ++dy) {
        const int y = v + dy;
        if (y < 0 || y >= rows) continue;
        const float* row = depth_m.ptr<float>(y);
        for (int dx = -r; dx <= r; ++dx) {
          const int x = u + dx;
          if (x < 0 || x >= cols) continue;
          const float z = row[x];
          if (z <= 0.0f) continue;
          const float dz = z - centre;
          const float w = spatial[(dy + r) * side + dx + r] * std::exp(-dz * dz * inv_2sd);
          sum += w * z;
          weight_sum += w;
        }
      }
      dst[u] = sum / weight_sum;  // weight_sum >= 1 from the centre pixel itself
    }
  }
  return out;
}

DepthPointCloud backProjectDepth(const cv::Mat& depth_m, const PinholeIntrinsics& k,
                                 const DepthPreprocessOptions& options) {
  if (depth_m.type() != CV_32FC1 || depth_m.cols != k.width || depth_m.rows != k.height)
    throw InputError("depth", "size or type does not match the depth intrinsics");
  DepthPointCloud cloud;
  const int s = options.normal_step_px;
  const float jump = static_cast<float>(options.max_normal_depth_jump_m);
  auto pointAt = [&](int u, int v) {
    return k.backProject(u, v, depth_m.at<float>(v, u)).cast<float>();
  };
  auto usable = [&](int u, int v, float z) {
    if (u < 0 || v < 0 || u >= k.width || v >= k.height) return false;
    const float n = depth_m.at<float>(v, u);
    return n > 0.0f && std::abs(n - z) < jump;
  };
  cloud.points.reserve(static_cast<size_t>(k.width) * k.height / 2);
  for (int v = 0; v < k.height; ++v) {
    for (int u = 0; u < k.width; ++u) {
      const float z = depth_m.at<float>(v, u);
      if (z <= 0.0f) continue;
      const Eigen::Vector3f p = pointAt(u, v);
      Eigen::Vector3f normal = Eigen::Vector3f::Zero();
      // Central differences where both neighbours exist, one-sided otherwise.
      const int ul = usable(u - s, v, z) ? u - s : u, ur = usable(u + s, v, z) ? u + s : u;
      const int vu = usable(u, v - s, z) ? v - s : v, vd = usable(u, v + s, z) ? v + s : v;
      if (ul != ur && vu != vd) {
        const Eigen::Vector3f du = pointAt(ur, v) - pointAt(ul, v);
        const Eigen::Vector3f dv = pointAt(u, vd) - pointAt(u, vu);
        normal = du.cross(dv);
        const float len = normal.norm();
        if (len > 0.0f) {
          normal /= len;
          if (normal.dot(p) > 0.0f) normal = -normal;  // face the camera
        } else {
          normal.setZero();
        }
      }
      cloud.points.push_back(p);
      cloud.normals.push_back(normal);
      cloud.pixels.emplace_back(u, v);
    }
  }
  return cloud;
}

DepthPointCloud preprocessDepth(const cv::Mat& raw_depth, double depth_scale_m,
                                const PinholeIntrinsics& intrinsics,
                                const DepthPreprocessOptions& options) {
  const cv::Mat metres = depthToMetres(raw_depth, depth_scale_m, options);
  return backProjectDepth(bilateralFilterDepth(metres, options), intrinsics, options);
}

}  // namespace hoi
