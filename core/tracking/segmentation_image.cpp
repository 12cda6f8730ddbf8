#include "tracking/segmentation_image.h"

#include <opencv2/imgproc.hpp>

#include "object/tsdf_volume.h"

namespace hoi {

cv::Mat renderPixelClasses(const cv::Mat& classes, const PinholeIntrinsics& intrinsics,
                           const std::array<Eigen::Vector3d, kFingerCount>& tips_camera_m) {
  cv::Mat image(classes.rows, classes.cols, CV_8UC3, cv::Scalar(0, 0, 0));
  for (int v = 0; v < classes.rows; ++v)
    for (int u = 0; u < classes.cols; ++u) {
      cv::Vec3b& pixel = image.at<cv::Vec3b>(v, u);
      switch (static_cast<PixelClass>(classes.at<std::uint8_t>(v, u))) {
        case PixelClass::kHand: pixel = cv::Vec3b(40, 40, 230); break;
        case PixelClass::kObject: pixel = cv::Vec3b(230, 120, 30); break;
        case PixelClass::kArm: pixel = cv::Vec3b(30, 150, 250); break;
        case PixelClass::kBackground: pixel = cv::Vec3b(110, 110, 110); break;
        default: break;
      }
    }
  const int radius = std::max(2, classes.cols / 160);
  for (const Eigen::Vector3d& tip : tips_camera_m) {
    if (!(tip.z() > 0.01) || !tip.allFinite()) continue;
    const Eigen::Vector2d pixel = intrinsics.project(tip);
    cv::circle(image, cv::Point(static_cast<int>(std::lround(pixel.x())), static_cast<int>(std::lround(pixel.y()))),
               radius, cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
  }
  return image;
}

}  // namespace hoi
