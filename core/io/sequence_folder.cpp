#include "io/sequence_folder.h"

#include <algorithm>
#include <cstdio>
#include <optional>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <system_error>

#include "base/error.h"
#include "base/file_io.h"
#include "base/json_io.h"

namespace hoi {
namespace fs = std::filesystem;

std::string frameFileName(int index, const std::string& extension) {
  char name[32];
  std::snprintf(name, sizeof(name), "%06d.%s", index, extension.c_str());
  return name;
}

namespace {

enum class ImageFormat { kPng, kJpeg };

bool startsAs(const std::string& text, ImageFormat format) {
  static const unsigned char kPng[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  static const unsigned char kJpeg[3] = {0xff, 0xd8, 0xff};
  const auto* b = reinterpret_cast<const unsigned char*>(text.data());
  return format == ImageFormat::kPng ? text.size() >= 8 && std::equal(kPng, kPng + 8, b)
                                     : text.size() >= 3 && std::equal(kJpeg, kJpeg + 3, b);
}

// The size a PNG (IHDR) or JPEG (its frame header) declares, read before anything is decoded;
// nullopt for another format or a header too short to say.
std::optional<std::pair<long, long>> declaredImageSize(const std::string& text) {
  const auto* b = reinterpret_cast<const unsigned char*>(text.data());
  const size_t n = text.size();
  const auto be16 = [&](size_t at) { return (static_cast<long>(b[at]) << 8) | b[at + 1]; };
  const auto be32 = [&](size_t at) { return (be16(at) << 16) | be16(at + 2); };
  if (n >= 24 && startsAs(text, ImageFormat::kPng))
    return std::equal(b + 12, b + 16, "IHDR") ? std::optional(std::make_pair(be32(16), be32(20)))
                                              : std::nullopt;
  if (!startsAs(text, ImageFormat::kJpeg)) return std::nullopt;
  for (size_t at = 2; at + 9 < n;) {  // JPEG segments: FF marker, big-endian length
    if (b[at] != 0xff) return std::nullopt;
    const unsigned char marker = b[at + 1];
    if (marker >= 0xc0 && marker <= 0xcf && marker != 0xc4 && marker != 0xc8 && marker != 0xcc)
      return std::make_pair(be16(at + 7), be16(at + 5));  // SOFn: precision, height, width
    at += 2 + static_cast<size_t>(be16(at + 2));
  }
  return std::nullopt;
}

// Decodes a frame file, a PNG (or, where jpeg_allowed, a JPEG), whose size must be width x height.
// Only those decoders ever see the bytes (OpenCV would hand a file of another format to its
// decoder, DICOM's among them), and a header that declares another size is refused before it is
// decoded (a corrupt or hostile header can declare gigapixels).
cv::Mat readImageFile(const fs::path& path, int width, int height, bool jpeg_allowed) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw InputError(path.string(), "frame file is missing");
  const std::string bytes = readFileContents(path);
  if (!startsAs(bytes, ImageFormat::kPng) && !(jpeg_allowed && startsAs(bytes, ImageFormat::kJpeg)))
    throw InputError(path.string(), jpeg_allowed ? "is neither a PNG nor a JPEG image" : "is not a PNG image",
                     "the file is corrupt or of another format; re-export the frame");
  const auto refuse_size = [&](long w, long h) {
    throw InputError(path.string(), "size " + std::to_string(w) + "x" + std::to_string(h) + " differs from sequence.json's " +
                                        std::to_string(width) + "x" + std::to_string(height));
  };
  if (const auto size = declaredImageSize(bytes); size && (size->first != width || size->second != height))
    refuse_size(size->first, size->second);
  cv::Mat image;
  try {
    image = cv::imdecode(cv::Mat(1, static_cast<int>(bytes.size()), CV_8UC1, const_cast<char*>(bytes.data())),
                         cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {
    throw InputError(path.string(), std::string("cannot be decoded: ") + e.what());
  }
  if (image.empty())
    throw InputError(path.string(), "cannot be read or decoded as an image",
                     "the file is corrupt or unreadable; re-export the frame");
  if (image.cols != width || image.rows != height) refuse_size(image.cols, image.rows);  // a header that did not say
  return image;
}

std::string describeType(const cv::Mat& image) {
  const int bits = image.depth() == CV_8U ? 8 : image.depth() == CV_16U ? 16 : 32;
  return std::to_string(bits) + "-bit, " + std::to_string(image.channels()) + " channel(s)";
}

}  // namespace

SequenceFolderSource::SequenceFolderSource(fs::path folder) : folder_(std::move(folder)) {
  std::error_code ec;
  if (!fs::exists(folder_, ec))
    throw InputError(folder_.string(), "sequence folder not found", "check the path");
  if (!fs::is_directory(folder_, ec))
    throw InputError(folder_.string(), "is not a folder",
                     "give a sequence folder containing sequence.json");
  const fs::path json_path = folder_ / "sequence.json";
  if (!fs::exists(json_path, ec))
    throw InputError(json_path.string(), "missing",
                     "a sequence folder needs sequence.json; see docs/formats.md");
  info_ = sequenceInfoFromJson(readJsonFile(json_path), json_path.string());
  if (info_.frame_count < 1)
    throw InputError(json_path.string() + ": frame_count", "must be at least 1 for a folder");
  for (int i = 0; i < info_.frame_count; ++i) {
    if (!fs::exists(depthPath(i), ec))
      throw InputError(depthPath(i).string(),
                       "frame " + std::to_string(i) + " of " + std::to_string(info_.frame_count) +
                           " is missing",
                       "restore the file or fix frame_count in sequence.json");
    if (info_.hasColor() && !fs::exists(colorPath(i), ec))
      throw InputError(colorPath(i).string(),
                       "colour frame " + std::to_string(i) + " is missing",
                       "restore the file or remove \"color\" from sequence.json");
  }
}

fs::path SequenceFolderSource::depthPath(int index) const {
  return folder_ / "depth" / frameFileName(index, "png");
}

fs::path SequenceFolderSource::colorPath(int index) const {
  return folder_ / "color" / frameFileName(index, info_.color_extension);
}

Frame SequenceFolderSource::read(int index) {
  if (index < 0 || index >= info_.frame_count)
    throw InputError(folder_.string(), "frame " + std::to_string(index) + " is out of range 0.." +
                                           std::to_string(info_.frame_count - 1));
  Frame frame;
  frame.index = index;
  frame.timestamp_s = index / info_.fps;
  const fs::path depth_path = depthPath(index);
  const auto& dk = info_.cameras.depth;
  frame.depth = readImageFile(depth_path, dk.width, dk.height, false);
  if (frame.depth.type() != CV_16UC1)
    throw InputError(depth_path.string(),
                     "depth must be a 16-bit single-channel PNG, got " + describeType(frame.depth),
                     "re-export the depth as 16-bit");
  if (info_.hasColor()) {
    const fs::path color_path = colorPath(index);
    const auto& ck = *info_.cameras.color;
    cv::Mat color = readImageFile(color_path, ck.width, ck.height, true);
    if (color.depth() != CV_8U || (color.channels() != 3 && color.channels() != 4 && color.channels() != 1))
      throw InputError(color_path.string(),
                       "colour must be an 8-bit image, got " + describeType(color));
    if (color.channels() == 4) cv::cvtColor(color, color, cv::COLOR_BGRA2BGR);
    if (color.channels() == 1) cv::cvtColor(color, color, cv::COLOR_GRAY2BGR);
    frame.color = color;
  }
  return frame;
}

std::optional<Frame> SequenceFolderSource::next() {
  if (next_index_ >= info_.frame_count) return std::nullopt;
  return read(next_index_++);
}

std::string SequenceFolderSource::describe() const { return "sequence folder " + folder_.string(); }

void SequenceFolderSource::verifyAllFrames(const std::function<void(int, int)>& progress) {
  for (int i = 0; i < info_.frame_count; ++i) {
    read(i);
    if (progress) progress(i + 1, info_.frame_count);
  }
}

SequenceFolderWriter::SequenceFolderWriter(fs::path folder, SequenceInfo info, bool overwrite)
    : folder_(std::move(folder)), info_(std::move(info)) {
  info_.validate("sequence to write");
  std::error_code ec;
  if (fs::exists(folder_ / "sequence.json", ec) && !overwrite)
    throw InputError(folder_.string(), "already holds a sequence",
                     "choose another output folder or pass --overwrite");
  fs::create_directories(folder_ / "depth", ec);
  if (ec) throw InputError(folder_.string(), "cannot be created: " + ec.message());
  if (info_.hasColor()) fs::create_directories(folder_ / "color", ec);
  if (ec) throw InputError((folder_ / "color").string(), "cannot be created: " + ec.message());
}

SequenceFolderWriter::~SequenceFolderWriter() {
  if (finished_) return;
  try {
    finish();
  } catch (...) {
    // A destructor must not throw; the caller who needs the error calls finish() itself.
  }
}

int SequenceFolderWriter::write(const Frame& frame) {
  const auto& dk = info_.cameras.depth;
  if (frame.depth.type() != CV_16UC1 || frame.depth.cols != dk.width || frame.depth.rows != dk.height)
    throw InputError("depth frame " + std::to_string(frames_written_),
                     "must be 16-bit single channel " + std::to_string(dk.width) + "x" +
                         std::to_string(dk.height));
  const int index = frames_written_;
  const fs::path depth_path = folder_ / "depth" / frameFileName(index, "png");
  if (!cv::imwrite(depth_path.string(), frame.depth))
    throw InputError(depth_path.string(), "cannot be written", "check free disk space");
  if (info_.hasColor()) {
    const auto& ck = *info_.cameras.color;
    if (frame.color.type() != CV_8UC3 || frame.color.cols != ck.width || frame.color.rows != ck.height)
      throw InputError("colour frame " + std::to_string(index),
                       "must be 8-bit BGR " + std::to_string(ck.width) + "x" + std::to_string(ck.height));
    const fs::path color_path = folder_ / "color" / frameFileName(index, info_.color_extension);
    if (!cv::imwrite(color_path.string(), frame.color))
      throw InputError(color_path.string(), "cannot be written", "check free disk space");
  }
  ++frames_written_;
  return index;
}

void SequenceFolderWriter::finish() {
  info_.frame_count = frames_written_;
  writeJsonFileAtomically(folder_ / "sequence.json", sequenceInfoToJson(info_));
  finished_ = true;
}

}  // namespace hoi
