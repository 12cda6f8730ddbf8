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
  // Each block (the hull of its two or three spheres) lies within `reach` of the mean of its centres:
  // a point farther than reach + band_m from that mean cannot be within the band of it.
  struct BlockBound {
    Eigen::Vector3d centre;
    double reach;
  };
  std::vector<BlockBound> block_bounds;
  if (hand && posed)
    for (const HandBlock& block : hand->blocks()) {
      BlockBound bound{Eigen::Vector3d::Zero(), 0.0};
      int count = 0;
      for (int s : block.spheres)
        if (s >= 0) bound.centre += posed->centres[s], ++count;
      bound.centre /= std::max(1, count);
      for (int s : block.spheres)
        if (s >= 0) bound.reach = std::max(bound.reach, (posed->centres[s] - bound.centre).norm() + hand->spheres()[s].radius);
      block_bounds.push_back(bound);
    }
  const auto nearHand = [&](const Eigen::Vector3d& p) {
    for (size_t b = 0; b < block_bounds.size(); ++b) {
      const double reach = block_bounds[b].reach + band_m;
      if ((p - block_bounds[b].centre).squaredNorm() > reach * reach) continue;
      if (hand->blockSignedDistance(*posed, static_cast<int>(b), p) <= band_m) return true;
    }
    return false;
  };
  const Eigen::Isometry3d to_object = object_pose.inverse();
  for (size_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector3d p = cloud.points[i].cast<double>();
    if (!hand_box.isEmpty() && hand_box.contains(p) && nearHand(p)) {
      labels[i] = PointLabel::kHand;
      continue;
    }
    if (!object_box.isEmpty() && object_box.contains(p) && std::abs(object->signedDistance(to_object * p)) <= band_m)
      labels[i] = PointLabel::kObject;
  }
  return labels;
}

}  // namespace hoi
