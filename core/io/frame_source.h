#pragma once
// One interface for every origin of RGB-D frames: sequence folders, .oni files, live devices.
#include <functional>
#include <optional>

#include "io/frame.h"
#include "io/sequence_info.h"

namespace hoi {

class FrameSource {
 public:
  virtual ~FrameSource() = default;

  // Cameras, rate and frame count (frame_count is -1 for a live stream).
  virtual const SequenceInfo& info() const = 0;
  // True when read(index) may be called in any order (folders, .oni files).
  virtual bool isSeekable() const = 0;
  // Random access; throws InputError naming the file when the frame is missing or invalid.
  virtual Frame read(int index) = 0;
  // Next frame in order; std::nullopt at the end of a finite source.
  virtual std::optional<Frame> next() = 0;
  // Human-readable origin ("folder /x/y", "OpenNI2 file a.oni", "OpenNI2 device ...").
  virtual std::string describe() const = 0;
};

}  // namespace hoi
