#pragma once
// cv::Mat -> QImage for display (deep copies; the QImage owns its pixels).
#include <QImage>
#include <opencv2/core/mat.hpp>

namespace hoi {

// 8-bit BGR -> QImage (Format_RGB32).
QImage qimageFromBgr(const cv::Mat& bgr);
// 16-bit depth -> false-colour QImage (near = warm); no-data pixels black. The range is in metres.
QImage qimageFromDepth(const cv::Mat& raw_depth, double depth_scale_m, double near_m, double far_m);

}  // namespace hoi
