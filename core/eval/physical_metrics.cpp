#include "eval/physical_metrics.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <vector>

#include "geometry/rigid_transform.h"
#include "base/error.h"

namespace hoi {
namespace {

constexpr double kPi = 3.14159265358979323846;

double median(std::vector<double> values) {
  const auto middle = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), middle, values.end());
  return *middle;
}

// What the penetration and the slide need of one frame, from the results or from the ground truth.
struct PosedFrame {
  int index = 0;
  const HandPose* theta = nullptr;                                // null: no hand pose (ground truth of tips only)
  Eigen::Isometry3d object_pose = Eigen::Isometry3d::Identity();  // the frame's own W
  const std::array<Eigen::Vector3d, kFingerCount>* tips_m = nullptr;
};

// Sums the deepest sphere penetration of each frame into `object` placed by the truth's W, and the
// slide of tips loaded in the truth in consecutive frames (in each frame's own object frame).
class PenetrationAndSlide {
 public:
  PenetrationAndSlide(const ObjectShape* object, const HandModel* hand)
      : object_(object), hand_(hand), reach_(object ? object->boundingRadius() : 0.0) {}

  void add(const PosedFrame& frame, const GroundTruthFrame& truth) {
    if (object_ && hand_ && frame.theta) {
      const PosedHand posed = hand_->pose(*frame.theta);
      const Eigen::Isometry3d to_object = Eigen::Isometry3d(truth.object_pose).inverse();
      double deepest = 0.0;
      for (size_t s = 0; s < posed.centres.size(); ++s) {
        const Eigen::Vector3d c = to_object * posed.centres[s];
        const double r = hand_->spheres()[s].radius;
        if (c.norm() > reach_ + r) continue;  // cannot reach the object: skip the distance query
        deepest = std::max(deepest, r - object_->signedDistance(c));
      }
      penetration_sum_mm_ += 1000.0 * deepest;
      penetration_max_mm_ = std::max(penetration_max_mm_, 1000.0 * deepest);
      ++penetration_frames_;
    }
    if (previous_ && previous_->index + 1 == frame.index) {
      for (int t = 0; t < kFingerCount; ++t) {
        if (!previous_loaded_[t] || !truth.contacts[t].loaded) continue;
        const Eigen::Vector3d now = frame.object_pose.inverse() * (*frame.tips_m)[t];
        const Eigen::Vector3d before = previous_->object_pose.inverse() * (*previous_->tips_m)[t];
        slide_sum_mm_ += 1000.0 * (now - before).norm();
        ++slide_tip_frames_;
      }
    }
    previous_ = frame;
    for (int t = 0; t < kFingerCount; ++t) previous_loaded_[t] = truth.contacts[t].loaded;
  }

  void finish(PhysicalMetrics* m) const {
    if (penetration_frames_ > 0) {
      m->mean_penetration_mm = penetration_sum_mm_ / penetration_frames_;
      m->max_penetration_mm = penetration_max_mm_;
    }
    m->loaded_tip_frames = slide_tip_frames_;
    if (slide_tip_frames_ > 0) m->mean_loaded_slide_mm = slide_sum_mm_ / slide_tip_frames_;
  }

 private:
  const ObjectShape* object_;
  const HandModel* hand_;
  double reach_;
  double penetration_sum_mm_ = 0.0, penetration_max_mm_ = 0.0;
  int penetration_frames_ = 0;
  std::optional<PosedFrame> previous_;
  std::array<bool, kFingerCount> previous_loaded_{};
  double slide_sum_mm_ = 0.0;
  int slide_tip_frames_ = 0;
};

}  // namespace

PhysicalMetrics evaluatePhysicalAccuracy(const ResultSummary& results, const GroundTruth& truth,
                                         const ObjectShape* object, const HandModel* hand) {
  std::map<int, const GroundTruthFrame*> by_index;
  for (const auto& f : truth.frames) by_index[f.index] = &f;
  PhysicalMetrics m;
  m.mode = results.mode;
  double translation_sum_mm = 0.0, rotation_sum_deg = 0.0;
  std::vector<double> force_residuals, torque_residuals;
  PenetrationAndSlide contact(object, results.hand_model ? &*results.hand_model : hand);  // the run's own hand
  for (const ResultFrameSummary& r : results.frames) {
    const auto it = by_index.find(r.index);
    if (it == by_index.end()) continue;
    const GroundTruthFrame& gt = *it->second;
    const Eigen::Isometry3d true_pose(gt.object_pose);
    ++m.frames;
    translation_sum_mm += 1000.0 * translationDistance(r.object_pose, true_pose);
    rotation_sum_deg += rotationAngleBetween(r.object_pose, true_pose) * 180.0 / kPi;
    if (r.physics_active) {
      force_residuals.push_back(r.residual_force_n.norm());
      torque_residuals.push_back(r.residual_torque_nm.norm());
    }
    contact.add({r.index, &r.theta, r.object_pose, &r.tips_m}, gt);
  }
  if (m.frames == 0)
    throw InputError("results " + results.mode, "share no frame index with the ground truth",
                     "evaluate against the same sequence");
  m.object_translation_error_mm = translation_sum_mm / m.frames;
  m.object_rotation_error_deg = rotation_sum_deg / m.frames;
  m.physics_frames = static_cast<int>(force_residuals.size());
  if (!force_residuals.empty()) {
    m.median_residual_force_n = median(force_residuals);
    m.median_residual_torque_nm = median(torque_residuals);
  }
  contact.finish(&m);
  return m;
}

PhysicalMetrics groundTruthPhysicalAccuracy(const GroundTruth& truth, const ObjectShape* object,
                                            const HandModel* hand) {
  PhysicalMetrics m;
  m.mode = "ground truth";
  PenetrationAndSlide contact(object, hand);
  for (const GroundTruthFrame& gt : truth.frames) {
    ++m.frames;
    contact.add({gt.index, gt.has_theta ? &gt.theta : nullptr, Eigen::Isometry3d(gt.object_pose), &gt.tips_m}, gt);
  }
  contact.finish(&m);
  return m;
}

}  // namespace hoi
