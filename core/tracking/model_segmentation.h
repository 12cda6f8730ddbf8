#pragma once
// Segmentation of a depth point cloud by the hand and object models at their poses: a point within
// `band_m` of the hand's sphere-mesh surface is hand, else within `band_m` of the object's surface is
// object, else background. What the workbench colours the cloud by; the tracker's own segmentation
// (from depth and colour, Stage I) comes with the tracker.
#include <cstdint>
#include <vector>

#include "hand/hand_model.h"
#include "object/object_shape.h"
#include "tracking/depth_preprocessing.h"

namespace hoi {

enum class PointLabel : std::uint8_t { kBackground = 0, kHand = 1, kObject = 2 };

// `hand` / `object` may be null (no such model). Points outside the models' bounding boxes grown by
// band_m are background without a distance query, so that a frame costs a few milliseconds.
std::vector<PointLabel> segmentByModels(const DepthPointCloud& cloud, const HandModel* hand, const PosedHand* posed,
                                        const ObjectShape* object, const Eigen::Isometry3d& object_pose,
                                        double band_m = 0.01);

}  // namespace hoi
