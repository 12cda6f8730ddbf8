#include "tracking/depth_preprocessing.h"

#include <algorithm>
#include <cmath>

#include "base/error.h"
#include "base/option_fields.h"

namespace hoi {
void DepthPreprocessOptions::validate() const {
  checkOptionRanges(*this);
  if (max_depth_m <= min_depth_m)
    throw InputError("preprocess.max_depth_m", "must be greater than preprocess.min_depth_m");
}

cv::Mat depthToMetres(const cv::Mat& raw_depth, double depth_scale_m,
                      const DepthPreprocessOptions& options) {
  cv::Mat out;
  depthToMetresInto(raw_depth, depth_scale_m, options, out);
  return out;
}

void depthToMetresInto(const cv::Mat& raw_depth, double depth_scale_m,
                       const DepthPreprocessOptions& options, cv::Mat& out) {
  if (raw_depth.type() != CV_16UC1)
    throw InputError("depth", "expected a 16-bit single-channel image");
  out.create(raw_depth.size(), CV_32FC1);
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
}

cv::Mat bilateralFilterDepth(const cv::Mat& depth_m, const DepthPreprocessOptions& options) {
  cv::Mat out;
  bilateralFilterDepthInto(depth_m, options, out);
  return out;
}

void bilateralFilterDepthInto(const cv::Mat& depth_m, const DepthPreprocessOptions& options,
                              cv::Mat& out) {
  const int r = options.bilateral_radius_px;
  if (r == 0) {
    depth_m.copyTo(out);
    return;
  }
  const int side = 2 * r + 1;
  std::vector<float> spatial(side * side);
  const double inv_2ss = 1.0 / (2.0 * options.bilateral_sigma_space_px * options.bilateral_sigma_space_px);
  for (int dy = -r; dy <= r; ++dy)
    for (int dx = -r; dx <= r; ++dx)
      spatial[(dy + r) * side + dx + r] = static_cast<float>(std::exp(-(dx * dx + dy * dy) * inv_2ss));
  // Range weights from a table over |dz| in [0, 4 sigma); beyond 4 sigma the weight (< 3e-4)
  // is taken as 0, which is what keeps depth steps sharp.
  constexpr int kRangeBins = 256;
  const float sigma = static_cast<float>(options.bilateral_sigma_depth_m);
  const float bins_per_metre = kRangeBins / (4.0f * sigma);
  float range_weight[kRangeBins];
  for (int i = 0; i < kRangeBins; ++i) {
    const float dz = (i + 0.5f) / bins_per_metre;
    range_weight[i] = std::exp(-dz * dz / (2.0f * sigma * sigma));
  }
  out.create(depth_m.size(), CV_32FC1);
  out.setTo(0.0f);
  const int rows = depth_m.rows, cols = depth_m.cols;
  // Rows on both cores: each output pixel is its own sum, so the result is the serial one.
#pragma omp parallel for schedule(static)
  for (int v = 0; v < rows; ++v) {
    float* dst = out.ptr<float>(v);
    const int y0 = std::max(0, v - r), y1 = std::min(rows - 1, v + r);
    for (int u = 0; u < cols; ++u) {
      const float centre = depth_m.ptr<float>(v)[u];
      if (centre <= 0.0f) continue;
      const int x0 = std::max(0, u - r), x1 = std::min(cols - 1, u + r);
      float sum = 0.0f, weight_sum = 0.0f;
      for (int y = y0; y <= y1; ++y) {
        const float* row = depth_m.ptr<float>(y);
        const float* spatial_row = &spatial[(y - v + r) * side + r - u];
        for (int x = x0; x <= x1; ++x) {
          const float z = row[x];
          if (z <= 0.0f) continue;
          const int bin = static_cast<int>(std::abs(z - centre) * bins_per_metre);
          if (bin >= kRangeBins) continue;
          const float w = spatial_row[x] * range_weight[bin];
          sum += w * z;
          weight_sum += w;
        }
      }
      dst[u] = sum / weight_sum;  // the centre pixel alone gives weight_sum > 0
    }
  }
}

DepthPointCloud backProjectDepth(const cv::Mat& depth_m, const PinholeIntrinsics& k,
                                 const DepthPreprocessOptions& options) {
  DepthPointCloud cloud;
  backProjectDepthInto(depth_m, k, options, cloud);
  return cloud;
}

void backProjectDepthInto(const cv::Mat& depth_m, const PinholeIntrinsics& k,
                          const DepthPreprocessOptions& options, DepthPointCloud& cloud) {
  if (depth_m.type() != CV_32FC1 || depth_m.cols != k.width || depth_m.rows != k.height)
    throw InputError("depth", "size or type does not match the depth intrinsics");
  const int s = options.normal_step_px;
  const float jump = static_cast<float>(options.max_normal_depth_jump_m);
  const float inv_fx = static_cast<float>(1.0 / k.fx), inv_fy = static_cast<float>(1.0 / k.fy);
  const float cx = static_cast<float>(k.cx), cy = static_cast<float>(k.cy);
  auto pointAt = [&](int u, int v) -> Eigen::Vector3f {
    const float z = depth_m.ptr<float>(v)[u];
    return {(u - cx) * inv_fx * z, (v - cy) * inv_fy * z, z};
  };
  auto usable = [&](int u, int v, float z) {
    if (u < 0 || v < 0 || u >= k.width || v >= k.height) return false;
    const float n = depth_m.ptr<float>(v)[u];
    return n > 0.0f && std::abs(n - z) < jump;
  };
  // clear() keeps the capacity: a cloud reused frame after frame allocates nothing.
  cloud.points.clear();
  cloud.normals.clear();
  cloud.pixels.clear();
  for (int v = 0; v < k.height; ++v) {
    for (int u = 0; u < k.width; ++u) {
      const float z = depth_m.ptr<float>(v)[u];
      if (z <= 0.0f) continue;
      const Eigen::Vector3f p = pointAt(u, v);
      Eigen::Vector3f normal = Eigen::Vector3f::Zero();
      // Central differences where both neighbours exist, one-sided otherwise.
      const int ul = usable(u - s, v, z) ? u - s : u, ur = usable(u + s, v, z) ? u + s : u;
      const int vu = usable(u, v - s, z) ? v - s : v, vd = usable(u, v + s, z) ? v + s : v;
      if (ul != ur && vu != vd) {
        normal = (pointAt(ur, v) - pointAt(ul, v)).cross(pointAt(u, vd) - pointAt(u, vu));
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
}

DepthPointCloud preprocessDepth(const cv::Mat& raw_depth, double depth_scale_m,
                                const PinholeIntrinsics& intrinsics,
                                const DepthPreprocessOptions& options) {
  DepthPreprocessor preprocessor(options);
  return preprocessor.process(raw_depth, depth_scale_m, intrinsics);
}

DepthPreprocessor::DepthPreprocessor(DepthPreprocessOptions options) : options_(options) {
  options_.validate();
}

cv::Mat downsampleDepth(const cv::Mat& raw_depth, int factor) {
  if (raw_depth.type() != CV_16UC1) throw InputError("depth", "expected a 16-bit single-channel image");
  if (factor <= 1) return raw_depth;
  cv::Mat out(raw_depth.rows / factor, raw_depth.cols / factor, CV_16UC1, cv::Scalar(0));
  for (int v = 0; v < out.rows; ++v)
    for (int u = 0; u < out.cols; ++u) {
      int nearest = 0;
      for (int dv = 0; dv < factor; ++dv)
        for (int du = 0; du < factor; ++du) {
          const int d = raw_depth.at<std::uint16_t>(v * factor + dv, u * factor + du);
          if (d != 0 && (nearest == 0 || d < nearest)) nearest = d;
        }
      if (nearest == 0) continue;
      const int limit = nearest + nearest / 100;
      int sum = 0, count = 0;
      for (int dv = 0; dv < factor; ++dv)
        for (int du = 0; du < factor; ++du) {
          const int d = raw_depth.at<std::uint16_t>(v * factor + dv, u * factor + du);
          if (d != 0 && d <= limit) {
            sum += d;
            ++count;
          }
        }
      out.at<std::uint16_t>(v, u) = static_cast<std::uint16_t>((sum + count / 2) / count);
    }
  return out;
}

const DepthPointCloud& DepthPreprocessor::process(const cv::Mat& raw_depth, double depth_scale_m,
                                                  const PinholeIntrinsics& intrinsics) {
  depthToMetresInto(raw_depth, depth_scale_m, options_, metres_);
  bilateralFilterDepthInto(metres_, options_, filtered_);
  backProjectDepthInto(filtered_, intrinsics, options_, cloud_);
  return cloud_;
}

}  // namespace hoi
