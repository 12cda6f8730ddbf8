#pragma once
// One RGB-D frame as it comes from a FrameSource.
#include <opencv2/core/mat.hpp>

namespace hoi {

struct Frame {
  int index = -1;            // frame number in its sequence (0-based)
  double timestamp_s = 0.0;  // seconds since the first frame
  cv::Mat depth;             // CV_16UC1, raw sensor units (SequenceInfo::depth_scale_m per unit), 0 = no data
  cv::Mat color;             // CV_8UC3 BGR, or empty when the source has no colour stream
};

}  // namespace hoi
