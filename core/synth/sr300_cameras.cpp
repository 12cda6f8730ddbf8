#include "synth/sr300_cameras.h"

namespace hoi {

RgbdCameraRig sr300CameraRig() {
  RgbdCameraRig rig;
  rig.depth = PinholeIntrinsics{320, 240, 236.6, 236.6, 158.3, 122.6};
  rig.color = PinholeIntrinsics{640, 480, 613.3, 613.3, 314.2, 234.4};
  rig.depth_to_color = Eigen::Isometry3d::Identity();
  rig.depth_to_color.translation() = Eigen::Vector3d(0.0257, 0.0, 0.0);
  return rig;
}

}  // namespace hoi
