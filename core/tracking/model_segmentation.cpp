#include "tracking/model_segmentation.h"

#include <Eigen/Geometry>

namespace hoi {

std::vector<PointLabel> segmentByModels(const DepthPointCloud& cloud, const HandModel* hand, const PosedHand* posed,
                                        const ObjectShape* object, const Eigen::Isometry3d& object_pose,
                                        double band_m) {
  std::vector<PointLabel> labels(cloud.size(), PointLabel::kBackground);
  Eigen::AlignedBox3d hand_box, object_box;
  if (hand && posed)
    for (size_t s = 0; s < posed->centres.size(); ++s) {
      const double r = hand->spheres()[s].radius + band_m;
      hand_box.extend(posed->centres[s] - Eigen::Vector3d::Constant(r));
      hand_box.extend(posed->centres[s] + Eigen::Vector3d::Constant(r));
    }
  if (object) {
    for (const Eigen::Vector3d& v : object->mesh().vertices) object_box.extend(object_pose * v);
    if (!object_box.isEmpty()) {
      object_box.min().array() -= band_m;
      object_box.max().array() += band_m;
    }
  }
  const Eigen::Isometry3d to_object = object_pose.inverse();
  for (size_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector3d p = cloud.points[i].cast<double>();
    if (!hand_box.isEmpty() && hand_box.contains(p) && hand->querySurface(*posed, p).signed_distance <= band_m) {
      labels[i] = PointLabel::kHand;
      continue;
    }
    if (!object_box.isEmpty() && object_box.contains(p) && std::abs(object->signedDistance(to_object * p)) <= band_m)
      labels[i] = PointLabel::kObject;
  }
  return labels;
}

}  // namespace hoi
