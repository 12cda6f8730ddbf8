#include "physics/slide_prevention.h"

#include <algorithm>
#include <cmath>

namespace hoi {

ConfidenceMeasure kinematicConfidence(const cv::Mat& depth_m, const PinholeIntrinsics& k, const Eigen::Vector3d& c,
                                      double r, const ConfidenceOptions& options) {
  ConfidenceMeasure out;
  if (depth_m.empty() || c.z() <= r) return out;
  // Only pixels inside the sphere's (padded) image footprint can hold points near its surface.
  const double reach = r + options.surface_band_m;
  const double z_near = std::max(1e-3, c.z() - reach);
  const double half_u = k.fx * reach / z_near, half_v = k.fy * reach / z_near;
  const Eigen::Vector2d centre_px = k.project(c);
  const int u0 = std::max(0, static_cast<int>(std::floor(centre_px.x() - half_u)));
  const int u1 = std::min(k.width - 1, static_cast<int>(std::ceil(centre_px.x() + half_u)));
  const int v0 = std::max(0, static_cast<int>(std::floor(centre_px.y() - half_v)));
  const int v1 = std::min(k.height - 1, static_cast<int>(std::ceil(centre_px.y() + half_v)));
  for (int v = v0; v <= v1; ++v) {
    const float* row = depth_m.ptr<float>(v);
    for (int u = u0; u <= u1; ++u) {
      if (row[u] <= 0.0f) continue;
      const Eigen::Vector3d p = k.backProject(u, v, row[u]);
      if (std::abs((p - c).norm() - r) <= options.surface_band_m) ++out.supporting_points;
    }
  }
  out.confidence = std::min(1.0, static_cast<double>(out.supporting_points) / options.saturation_points);
  return out;
}

std::array<double, kHandDofCount> fingerJointConfidences(const HandModel& hand, const PosedHand& posed,
                                                         const cv::Mat& depth_m, const PinholeIntrinsics& intrinsics,
                                                         const ConfidenceOptions& options) {
  std::array<double, kHandDofCount> confidence{};
  const auto& joints = hand.joints();
  for (size_t s = 0; s < hand.spheres().size(); ++s) {
    double c = -1.0;  // measured once the sphere turns out to be moved by a finger joint
    for (int j = hand.spheres()[s].joint; j >= 0; j = joints[j].parent) {
      const int dof = joints[j].dof;
      if (dof < fingerDofBase(0)) continue;
      if (c < 0.0)
        c = kinematicConfidence(depth_m, intrinsics, posed.centres[s], hand.spheres()[s].radius, options).confidence;
      confidence[dof] = std::max(confidence[dof], c);
    }
  }
  return confidence;
}

const char* slideBranchName(SlideBranch branch) {
  switch (branch) {
    case SlideBranch::kAllowed: return "allowed";
    case SlideBranch::kPrevented: return "prevented";
    case SlideBranch::kSmoothed: return "smoothed";
  }
  return "allowed";
}

SlideDecision decideSlide(const Eigen::Vector3d& refined_tip, const Eigen::Vector3d& normal,
                          const Eigen::Vector3d& previous_final_tip, const Eigen::Isometry3d& object_pose,
                          const Eigen::Isometry3d& previous_object_pose, double normal_force_n, double object_weight_n,
                          double confidence, bool use_confidence, const SlidePreventionOptions& options) {
  // Where last frame's final tip is now, carried along by the object's motion.
  const Eigen::Vector3d carried = object_pose * (previous_object_pose.inverse() * previous_final_tip);
  return decideSlideFrom(refined_tip, normal, carried, normal_force_n, object_weight_n, confidence, use_confidence, options);
}

SlideDecision decideSlideFrom(const Eigen::Vector3d& refined_tip, const Eigen::Vector3d& normal,
                              const Eigen::Vector3d& carried, double normal_force_n, double object_weight_n,
                              double confidence, bool use_confidence, const SlidePreventionOptions& options) {
  SlideDecision out;
  const Eigen::Vector3d n = normal.normalized();
  const Eigen::Matrix3d tangential = Eigen::Matrix3d::Identity() - n * n.transpose();
  out.no_slide_tip = refined_tip - tangential * (refined_tip - carried);  // Eq. 13
  const bool loaded = normal_force_n >= options.alpha * object_weight_n;
  const double slide = (refined_tip - out.no_slide_tip).norm();
  if (!loaded) {
    out.branch = SlideBranch::kAllowed;  // little pressure: sliding allowed
    out.tip = refined_tip;
  } else if (!use_confidence || slide < 1e-12 || confidence <= options.beta_m / slide) {
    out.branch = SlideBranch::kPrevented;  // loaded and the tracker is not confident enough to slide this far
    out.tip = out.no_slide_tip;
  } else {
    out.branch = SlideBranch::kSmoothed;
    out.tip = options.gamma * refined_tip + (1.0 - options.gamma) * out.no_slide_tip;
  }
  return out;
}

}  // namespace hoi
