#pragma once
// What an OpenNI2 recording cannot say itself, said in its device's name. An .oni file keeps the
// name of the device it was recorded from ("oniOriginalDevice", at most 255 characters), but not
// the intrinsics, the depth unit or the depth-to-colour transform of a hoi sequence. The project's
// virtual device (app/openni_driver) names itself with them, so that a sequence folder recorded to
// .oni and read back (`hoi convert`) keeps its cameras and its raw depth units:
//   hoi-sequence/1 SCALE_M_PER_UNIT FPS DEPTH_FX,FY,CX,CY [COLOUR_FX,FY,CX,CY RX,RY,RZ,TX,TY,TZ] NAME
// (the rotation of depth_to_color as an axis-angle vector, radians; metres).
#include <optional>
#include <string>

#include "io/sequence_info.h"

namespace hoi {

inline constexpr const char* kOpenNIDeviceNameTag = "hoi-sequence/1";

// At most 255 characters: the sequence's name is cut to fit.
std::string openNIDeviceName(const SequenceInfo& info);
// The cameras, depth unit, fps and name of a name made by openNIDeviceName (image sizes from
// `depth_width`/`depth_height` and the colour's, which the streams give); nullopt for any other name.
std::optional<SequenceInfo> sequenceInfoFromOpenNIDeviceName(const std::string& name, int depth_width, int depth_height,
                                                             int color_width, int color_height);

}  // namespace hoi
