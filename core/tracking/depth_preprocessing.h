#pragma once
// Depth preprocessing for Stage I (paper Sec. 4.1 input): range gating, edge-preserving
// smoothing and back-projection to an organised point cloud with normals.
#include <Eigen/Core>
#include <opencv2/core/mat.hpp>
#include <string>
#include <vector>

#include "geometry/camera.h"

namespace hoi {

struct DepthPreprocessOptions {
  double min_depth_m = 0.15;              // SR300 minimum range
  double max_depth_m = 1.2;               // beyond the working volume of a hand
  int bilateral_radius_px = 2;            // window (2r+1)^2; 0 disables smoothing
  double bilateral_sigma_space_px = 1.5;  // spatial Gaussian
  double bilateral_sigma_depth_m = 0.01;  // range Gaussian: steps above ~3 sigma are kept sharp
  int normal_step_px = 1;                 // neighbour offset of the central-difference normals
  double max_normal_depth_jump_m = 0.02;  // no normal across a depth discontinuity larger than this

  // Throws InputError naming "preprocess.<field>" and its range.
  static constexpr const char* kParameterStage = "preprocess";  // its parameters are preprocess.*
  template <class Self, class Fields> static void describe(Self& self, Fields& f) {
    f.real("min_depth_m", self.min_depth_m, 0.0, 10.0, "nearest depth kept (m)");
    f.real("max_depth_m", self.max_depth_m, 0.0, 20.0, "farthest depth kept (m)");
    f.integer("bilateral_radius_px", self.bilateral_radius_px, 0, 10, "bilateral window radius (px)");
    f.real("bilateral_sigma_space_px", self.bilateral_sigma_space_px, 0.1, 20.0, "bilateral spatial sigma (px)");
    f.real("bilateral_sigma_depth_m", self.bilateral_sigma_depth_m, 1e-4, 1.0, "bilateral range sigma (m)");
    f.integer("normal_step_px", self.normal_step_px, 1, 10, "neighbour offset of the central-difference normals (px)");
    f.real("max_normal_depth_jump_m", self.max_normal_depth_jump_m, 1e-4, 1.0,
           "no normal across a depth discontinuity larger than this (m)");
  }
  void validate() const;
};

// Raw 16-bit depth -> metres (CV_32FC1), 0 where out of [min, max] range or missing.
cv::Mat depthToMetres(const cv::Mat& raw_depth, double depth_scale_m,
                      const DepthPreprocessOptions& options);

// Bilateral filter that ignores missing pixels (value 0) instead of blending them in, which
// cv::bilateralFilter would do and which pulls silhouettes towards the camera.
cv::Mat bilateralFilterDepth(const cv::Mat& depth_m, const DepthPreprocessOptions& options);

// Organised point cloud: one entry per valid pixel, with its pixel, camera-frame point and unit
// normal facing the camera (zero where the neighbourhood does not allow one).
struct DepthPointCloud {
  std::vector<Eigen::Vector3f> points;
  std::vector<Eigen::Vector3f> normals;
  std::vector<Eigen::Vector2i> pixels;
  size_t size() const { return points.size(); }
};

DepthPointCloud backProjectDepth(const cv::Mat& depth_m, const PinholeIntrinsics& intrinsics,
                                 const DepthPreprocessOptions& options);

// The same three steps writing into caller-owned buffers, so that a per-frame loop does not
// allocate (fresh multi-megabyte buffers cost more in page faults than the filtering itself).
void depthToMetresInto(const cv::Mat& raw_depth, double depth_scale_m,
                       const DepthPreprocessOptions& options, cv::Mat& out);
void bilateralFilterDepthInto(const cv::Mat& depth_m, const DepthPreprocessOptions& options,
                              cv::Mat& out);
void backProjectDepthInto(const cv::Mat& depth_m, const PinholeIntrinsics& intrinsics,
                          const DepthPreprocessOptions& options, DepthPointCloud& out);

// The whole chain: metres, range gate, bilateral filter, back-projection.
DepthPointCloud preprocessDepth(const cv::Mat& raw_depth, double depth_scale_m,
                                const PinholeIntrinsics& intrinsics,
                                const DepthPreprocessOptions& options);

// The chain with buffers kept between frames (what the tracker and the workbench use).
// Raw depth (CV_16UC1) reduced by an integer factor: each output pixel is the mean of the block's
// valid values within 1 % of the block's nearest (a block across a depth edge keeps its front
// surface, not a flying point between the two). Matches PinholeIntrinsics::scaled(1.0 / factor).
cv::Mat downsampleDepth(const cv::Mat& raw_depth, int factor);

class DepthPreprocessor {
 public:
  explicit DepthPreprocessor(DepthPreprocessOptions options = {});  // validates the options
  const DepthPointCloud& process(const cv::Mat& raw_depth, double depth_scale_m,
                                 const PinholeIntrinsics& intrinsics);
  const DepthPreprocessOptions& options() const { return options_; }
  const cv::Mat& depthMetres() const { return metres_; }  // range-gated, before the filter
  const cv::Mat& filteredDepthMetres() const { return filtered_; }
  const DepthPointCloud& cloud() const { return cloud_; }

 private:
  DepthPreprocessOptions options_;
  cv::Mat metres_;
  cv::Mat filtered_;
  DepthPointCloud cloud_;
};

}  // namespace hoi
