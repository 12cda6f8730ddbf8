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

// Artefacts of a structured-light sensor such as the SR300 beyond the noise above, applied to the
// exact depth before it (the independent benchmark, core/sim):
//  - depth bias growing with distance, z + depth_bias_per_m2 * z^2;
//  - flying pixels: at a depth edge a pixel takes a depth between both sides;
//  - the projector's shadow: background pixels beside an occluding edge that the IR projector,
//    projector_baseline_m along +x of the camera, cannot see return nothing;
//  - holes on dark surfaces: pixels whose grey level (0..1) is below dark_level drop out;
//  - lag and smear on fast motion: where the depth moved more than lag_jump_m since the previous
//    frame, a pixel keeps the previous frame's value.
struct Sr300ArtefactOptions {
  double depth_bias_per_m2 = 0.004;
  double flying_pixel_probability = 0.5;
  double flying_pixel_jump_m = 0.01;
  double projector_baseline_m = 0.025;
  double dark_level = 0.18;
  double dark_dropout_probability = 0.6;
  double lag_jump_m = 0.015;
  double lag_probability = 0.35;
  void validate() const;
};

// depth_m: exact depth (CV_32FC1, 0 = nothing). previous_depth_m: the previous frame's output of
// this function (empty for the first frame). grey: CV_32FC1 in 0..1 at the depth camera (empty: no
// dark surfaces). Same seed and frame index, same output.
cv::Mat applySr300Artefacts(const cv::Mat& depth_m, const cv::Mat& previous_depth_m, const cv::Mat& grey,
                            const PinholeIntrinsics& camera, const Sr300ArtefactOptions& options, unsigned seed,
                            int frame_index);

}  // namespace hoi
