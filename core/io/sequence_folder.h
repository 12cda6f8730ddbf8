#pragma once
// The sequence folder format (docs/formats.md):
//   sequence.json, depth/NNNNNN.png (16-bit), optional color/NNNNNN.png|jpg.
#include <filesystem>
#include <functional>
#include <memory>
#include <string>

#include "io/frame_source.h"

namespace hoi {

// File name of frame `index` with the given extension: 000042.png.
std::string frameFileName(int index, const std::string& extension);

class SequenceFolderSource : public FrameSource {
 public:
  // Reads and validates sequence.json and checks that every frame file exists (naming the first
  // missing one). Pixel contents are checked when a frame is read, or all at once by verifyAllFrames.
  explicit SequenceFolderSource(std::filesystem::path folder);

  const SequenceInfo& info() const override { return info_; }
  bool isSeekable() const override { return true; }
  Frame read(int index) override;
  std::optional<Frame> next() override;
  std::string describe() const override;

  const std::filesystem::path& folder() const { return folder_; }
  std::filesystem::path depthPath(int index) const;
  std::filesystem::path colorPath(int index) const;

  // Decodes every frame and checks bit depth and size; throws on the first bad file.
  // progress(done, total) is called after each frame when given.
  void verifyAllFrames(const std::function<void(int, int)>& progress = {});

 private:
  std::filesystem::path folder_;
  SequenceInfo info_;
  int next_index_ = 0;
};

// Writes frames into a sequence folder; sequence.json is written (atomically) by finish(),
// with the number of frames actually written, so an interrupted recording stays readable.
class SequenceFolderWriter {
 public:
  // Creates the folder (and depth/, color/) if needed. Refuses a folder that already holds a
  // sequence.json unless `overwrite` is true.
  SequenceFolderWriter(std::filesystem::path folder, SequenceInfo info, bool overwrite = false);
  ~SequenceFolderWriter();
  SequenceFolderWriter(const SequenceFolderWriter&) = delete;
  SequenceFolderWriter& operator=(const SequenceFolderWriter&) = delete;

  // Writes frame.depth (CV_16UC1 of the depth size) and frame.color (CV_8UC3, when the sequence
  // has colour) under the next index. Returns that index.
  int write(const Frame& frame);
  // Writes sequence.json. Called by the destructor when not called before.
  void finish();
  int framesWritten() const { return frames_written_; }

 private:
  std::filesystem::path folder_;
  SequenceInfo info_;
  int frames_written_ = 0;
  bool finished_ = false;
};

}  // namespace hoi
