#pragma once
// A picture of Stage I's decisions for one depth frame: every pixel coloured by its PixelClass
// (hand, object, arm, background, no depth), the model's fingertips drawn on top. What
// `hoi run --save-segmentation DIR` writes per frame, to see which rule labelled which point.
#include <array>
#include <Eigen/Core>
#include <opencv2/core/mat.hpp>

#include "geometry/camera.h"
#include "hand/hand_model.h"

namespace hoi {

// classes: CV_8UC1 of PixelClass. Returns CV_8UC3 BGR of the same size: hand red, object blue, arm
// orange, background grey, no depth (or undecided) black; each tip a white ring.
cv::Mat renderPixelClasses(const cv::Mat& classes, const PinholeIntrinsics& intrinsics,
                           const std::array<Eigen::Vector3d, kFingerCount>& tips_camera_m);

}  // namespace hoi
