#pragma once
// A seeded SR300-like depth sensor model applied to an exact rendering:
//  - axial noise sigma(z) = axial_sigma_at_half_metre_m * (z / 0.5 m)^2 (structured light grows
//    with the square of the depth),
//  - quantisation to steps of quantization_at_half_metre_m * (z / 0.5 m)^2,
//  - missing pixels at silhouettes (depth jumps) and at grazing angles,
//  - random dropouts.
// Colour gets Gaussian pixel noise. Same seed and frame index, same output.
#include <opencv2/core/mat.hpp>

#include "geometry/camera.h"

namespace hoi {

struct SensorNoiseOptions {
  double axial_sigma_at_half_metre_m = 0.0007;
  double quantization_at_half_metre_m = 0.0005;
  double silhouette_jump_m = 0.012;        // a neighbour this much further marks a silhouette
  double silhouette_dropout_probability = 0.6;
  double grazing_cos_threshold = 0.12;     // |n . view| below this: no return
  double dropout_probability = 0.003;
  double color_sigma = 2.5;                // 8-bit levels
  void validate() const;
};

// depth_m (CV_32FC1, 0 = nothing), normals (CV_32FC3 camera frame, may be empty).
cv::Mat applyDepthNoise(const cv::Mat& depth_m, const cv::Mat& normals, const PinholeIntrinsics& camera,
                        const SensorNoiseOptions& options, unsigned seed, int frame_index);
cv::Mat applyColorNoise(const cv::Mat& color, const SensorNoiseOptions& options, unsigned seed, int frame_index);

}  // namespace hoi
