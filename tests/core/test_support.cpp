#include "core/test_support.h"

#include <fstream>
#include <random>

#include "io/sequence_folder.h"

namespace hoi::test {
namespace fs = std::filesystem;

TempDir::TempDir() {
  std::random_device device;
  path_ = fs::temp_directory_path() / ("hoi_test_" + std::to_string(device()) + std::to_string(device()));
  fs::create_directories(path_);
}

TempDir::~TempDir() {
  std::error_code ignored;
  fs::remove_all(path_, ignored);
}

SequenceInfo smallSequenceInfo(bool with_color) {
  SequenceInfo info;
  info.name = "small";
  info.fps = 30.0;
  info.depth_scale_m = 0.001;
  info.cameras.depth = PinholeIntrinsics{32, 24, 30.0, 30.0, 15.5, 11.5};
  if (with_color) {
    info.cameras.color = PinholeIntrinsics{64, 48, 60.0, 60.0, 31.5, 23.5};
    info.cameras.depth_to_color.translation() = Eigen::Vector3d(0.025, 0, 0);
  }
  return info;
}

SequenceInfo writeSmallSequence(const fs::path& folder, int frames, bool with_color) {
  SequenceInfo info = smallSequenceInfo(with_color);
  SequenceFolderWriter writer(folder, info, true);
  for (int i = 0; i < frames; ++i) {
    Frame frame;
    frame.depth = cv::Mat(24, 32, CV_16UC1);
    for (int v = 0; v < 24; ++v)
      for (int u = 0; u < 32; ++u) frame.depth.at<uint16_t>(v, u) = static_cast<uint16_t>(400 + 10 * i + u);
    if (with_color) frame.color = cv::Mat(48, 64, CV_8UC3, cv::Scalar(10 * i, 100, 200));
    writer.write(frame);
  }
  writer.finish();
  info.frame_count = frames;
  return info;
}

void writeTextFile(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
}

}  // namespace hoi::test
