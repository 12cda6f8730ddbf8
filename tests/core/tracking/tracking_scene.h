#pragma once
// A hand, an object and a table rendered noise-free from the SR300 depth camera, for the Stage I tests.
#include <opencv2/core/mat.hpp>

#include "geometry/camera.h"
#include "hand/hand_model.h"
#include "object/object_shape.h"
#include "object/tsdf_volume.h"

namespace hoi::test {

struct RenderedFrame {
  cv::Mat depth_m;   // CV_32FC1
  cv::Mat labels;    // SceneLabel per pixel
  cv::Mat colour;    // CV_8UC3 BGR in the depth camera's geometry (the rig's colour camera is not used)
  cv::Mat classes;   // PixelClass from the labels (the true segmentation)
};

// hand may be null (object and table only); table_y_m <= 0: no table.
RenderedFrame renderTrackingScene(const PinholeIntrinsics& camera, const HandModel* hand, const HandPose& theta,
                                  const ObjectShape& object, const Eigen::Isometry3d& object_pose, double table_y_m);

// Fuses `views` views of the object turning about its vertical axis in front of the camera (true
// segmentation), starting at pose W0.
void fuseTurningObject(TsdfVolume& volume, const PinholeIntrinsics& camera, const ObjectShape& object,
                       const Eigen::Isometry3d& W0, int views);

}  // namespace hoi::test
