#pragma once
// Helpers shared by the core tests: temporary folders and small sequences written on the fly.
#include <filesystem>
#include <string>

#include "io/sequence_info.h"

namespace hoi::test {

// A fresh empty folder under the system temp dir, removed when the object goes away.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

// A small valid sequence description: depth 32x24 (+ colour 64x48 when with_color).
SequenceInfo smallSequenceInfo(bool with_color);
// Writes `frames` frames of a ramp pattern into `folder` and returns the description.
SequenceInfo writeSmallSequence(const std::filesystem::path& folder, int frames, bool with_color);
void writeTextFile(const std::filesystem::path& path, const std::string& text);

}  // namespace hoi::test
