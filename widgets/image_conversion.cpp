#include "widgets/image_conversion.h"

#include <QtGlobal>
#include <opencv2/imgproc.hpp>

static_assert(Q_BYTE_ORDER == Q_LITTLE_ENDIAN, "qimageFromBgr writes RGB32 as B, G, R, A bytes");

namespace hoi {

QImage qimageFromBgr(const cv::Mat& bgr) {
  if (bgr.empty() || bgr.type() != CV_8UC3) return {};
  // B, G, R, 255 in memory is QImage's RGB32 (0xffRRGGBB) on a little-endian machine, the format the
  // raster engine draws without converting: OpenCV writes it straight into the image's pixels.
  QImage image(bgr.cols, bgr.rows, QImage::Format_RGB32);
  cv::Mat pixels(image.height(), image.width(), CV_8UC4, image.bits(), static_cast<size_t>(image.bytesPerLine()));
  cv::cvtColor(bgr, pixels, cv::COLOR_BGR2BGRA);
  return image;
}

QImage qimageFromDepth(const cv::Mat& raw_depth, double depth_scale_m, double near_m, double far_m) {
  if (raw_depth.empty() || raw_depth.type() != CV_16UC1) return {};
  cv::Mat gray(raw_depth.size(), CV_8UC1);
  cv::Mat valid(raw_depth.size(), CV_8UC1);
  const double span = std::max(1e-6, far_m - near_m);
  for (int v = 0; v < raw_depth.rows; ++v) {
    const uint16_t* src = raw_depth.ptr<uint16_t>(v);
    uint8_t* g = gray.ptr<uint8_t>(v);
    uint8_t* m = valid.ptr<uint8_t>(v);
    for (int u = 0; u < raw_depth.cols; ++u) {
      const double z = src[u] * depth_scale_m;
      m[u] = src[u] != 0 ? 255 : 0;
      g[u] = static_cast<uint8_t>(std::clamp(255.0 * (far_m - z) / span, 0.0, 255.0));
    }
  }
  cv::Mat coloured;
  cv::applyColorMap(gray, coloured, cv::COLORMAP_TURBO);
  coloured.setTo(cv::Scalar(0, 0, 0), valid == 0);
  return qimageFromBgr(coloured);
}

}  // namespace hoi
