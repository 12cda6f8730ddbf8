#pragma once
// The paper's Intel RealSense SR300, depth at half resolution (320x240) and colour at 640x480.
#include "geometry/camera.h"

namespace hoi {

// Depth fx = fy = 236.6, c = (158.3, 122.6); colour fx = fy = 613.3, c = (314.2, 234.4);
// depth-to-colour: 25.7 mm along x, no rotation.
RgbdCameraRig sr300CameraRig();

// Metres per raw depth unit used for generated sequences (the SR300's 1/8 mm).
inline constexpr double kSr300DepthScaleM = 0.000125;

}  // namespace hoi
