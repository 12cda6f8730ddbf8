#pragma once
// Opens whatever the user named: a sequence folder, an .oni recording or a live device.
#include <memory>
#include <string>

#include "io/frame_source.h"

namespace hoi {

// `spec` is a sequence folder path, a path ending in .oni, or "device" / "device:URI" for a live
// OpenNI2 camera. Throws InputError naming the path and what to do.
std::unique_ptr<FrameSource> openFrameSource(const std::string& spec);

}  // namespace hoi
