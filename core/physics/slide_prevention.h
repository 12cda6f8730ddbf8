#pragma once
// Kinematic confidence (Eq. 12), the no-slide position (Eq. 13) and the slide rule (Eq. 14).
#include <opencv2/core/mat.hpp>

#include <array>

#include "geometry/camera.h"
#include "hand/hand_model.h"
#include "physics/physics_options.h"
#include <Eigen/Geometry>

namespace hoi {

// Eq. 12: C = min(1, N / N_s), N = depth points within surface_band_m of the tip sphere's surface.
// depth_m: CV_32FC1 metres (0 = no data) in the camera of `intrinsics`.
struct ConfidenceMeasure {
  int supporting_points = 0;
  double confidence = 0.0;
};
ConfidenceMeasure kinematicConfidence(const cv::Mat& depth_m, const PinholeIntrinsics& intrinsics,
                                      const Eigen::Vector3d& sphere_centre, double sphere_radius,
                                      const ConfidenceOptions& options);

// Eq. 12 carried over to the joints: a finger DOF's confidence is the largest C of the spheres it
// moves (the wrist's DOFs are left at 0). The tip IK keeps confident joints where the tracker put them.
std::array<double, kHandDofCount> fingerJointConfidences(const HandModel& hand, const PosedHand& posed,
                                                         const cv::Mat& depth_m, const PinholeIntrinsics& intrinsics,
                                                         const ConfidenceOptions& options);

enum class SlideBranch { kAllowed = 0, kPrevented = 1, kSmoothed = 2 };
const char* slideBranchName(SlideBranch branch);

struct SlideDecision {
  SlideBranch branch = SlideBranch::kAllowed;
  Eigen::Vector3d no_slide_tip = Eigen::Vector3d::Zero();  // T^PS (Eq. 13)
  Eigen::Vector3d tip = Eigen::Vector3d::Zero();           // T^(s)
};

// Eq. 13: T^PS = T^r - (I - n n^T)(T^r - W^t (W^{t-1})^-1 T^(f),t-1): remove the tangential motion
// relative to the object since the last frame. use_confidence false gives the "cso+fri" rule
// (F_N >= alpha G_o prevents the slide).
SlideDecision decideSlide(const Eigen::Vector3d& refined_tip, const Eigen::Vector3d& normal,
                          const Eigen::Vector3d& previous_final_tip, const Eigen::Isometry3d& object_pose,
                          const Eigen::Isometry3d& previous_object_pose, double normal_force_n, double object_weight_n,
                          double confidence, bool use_confidence, const SlidePreventionOptions& options);
// The same with W^t (W^{t-1})^-1 T^(f),t-1 given: last frame's final tip carried along by the
// object's motion field (a deforming object's surface moves under the tip as well as with W).
SlideDecision decideSlideFrom(const Eigen::Vector3d& refined_tip, const Eigen::Vector3d& normal,
                              const Eigen::Vector3d& carried_previous_tip, double normal_force_n, double object_weight_n,
                              double confidence, bool use_confidence, const SlidePreventionOptions& options);

}  // namespace hoi
