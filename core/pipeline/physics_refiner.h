#pragma once
// Stages II-III for a sequence, frame after frame (paper Secs. 4.2-4.3):
// ContactStatus + ObjectDynamics -> ContactOptimizer -> SlidePrevention -> TipIK -> FrameResult.
// Keeps W^{t-1}, W^{t-2} and the final tips T^(f) of the previous frame.
#include <array>
#include <deque>
#include <functional>
#include <vector>
#include <optional>
#include <opencv2/core/mat.hpp>

#include "geometry/camera.h"
#include "object/object_shape.h"
#include "pipeline/frame_result.h"
#include "pipeline/pipeline_options.h"

namespace hoi {

class StateWriter;
class StateReader;

class PhysicsRefiner {
 public:
  PhysicsRefiner(const HandModel& hand, const ObjectShape& object, PipelineOptions options, RefinementMode mode,
                 double fps, RgbdCameraRig cameras);

  // theta_kin, W^t from Stage I; depth_m (CV_32FC1, may be empty) for the confidence of Eq. 12;
  // physics_active false (object model incomplete) passes the kinematic pose through.
  // Throws InputError for NaN in theta or W.
  FrameResult process(int index, const HandPose& theta_kinematic, const Eigen::Isometry3d& object_pose,
                      const cv::Mat& depth_m, bool physics_active = true);
  void reset();
  // Swaps in another object model (the tracker's fused model grows, then freezes); the mass
  // properties (Eq. 4) and the support level follow it. `object` must outlive the refiner's use.
  void setObjectModel(const ObjectShape& object);
  // The same for a deformed model (object.nonrigid) with the mass properties of its undeformed
  // surface: inertia stays fixed while the object deforms, as the paper has it (its limitations).
  void setObjectModel(const ObjectShape& object, const TriangleMesh& inertia_surface);
  // Eq. 13 on a deforming object: `motion` maps a point of last frame's model (canonical
  // coordinates, deformed as it was) to where the surface took it in this frame's model; T^(f),t-1
  // is carried by W^t motion (W^{t-1})^-1. Unset: the model is rigid (motion is the identity).
  void setSurfaceMotion(std::function<Eigen::Vector3d(const Eigen::Vector3d&)> motion) { surface_motion_ = std::move(motion); }
  // The state before a frame, from an earlier run: the first frame's object pose (support level),
  // the object poses of the frames just before (oldest first) and the final tips T^(f) of the
  // frame before (none: the slide rule has no reference yet).
  void restoreHistory(const Eigen::Isometry3d& first_object_pose, const std::vector<Eigen::Isometry3d>& recent_object_poses,
                      const std::optional<std::array<Eigen::Vector3d, kFingerCount>>& previous_final_tips);
  // Gravity's direction in the camera frame (unit; default +y): the tracker's support plane gives
  // it (ObjectDynamicsOptions::gravity_from_support_plane). Set before the first frame: the
  // support level is measured along it. Throws InputError for a direction that is not finite or zero.
  void setGravityDirection(const Eigen::Vector3d& direction);
  // The support plane fitted to the first frame (its normal towards the camera's side, up for a
  // camera above the table): gravity against it, where ObjectDynamicsOptions::gravity_from_support_plane.
  void useSupportPlane(const Eigen::Vector3d& normal_towards_camera);
  const Eigen::Vector3d& gravityDirection() const { return gravity_direction_; }
  // What the next frame depends on (gravity, the object poses before it, the support level, the
  // last final tips), for a checkpoint (base/state_stream.h); the model and options are the
  // caller's to give again. restoreState throws InputError for a corrupt checkpoint.
  void saveState(StateWriter& out) const;
  void restoreState(StateReader& in);
  const PipelineOptions& options() const { return options_; }
  RefinementMode mode() const { return mode_; }

 private:
  const HandModel& hand_;
  const ObjectShape* object_;
  MassProperties mass_;
  std::function<Eigen::Vector3d(const Eigen::Vector3d&)> surface_motion_;  // Eq. 13 on a deforming object
  PipelineOptions options_;
  RefinementMode mode_;
  double dt_s_;
  RgbdCameraRig cameras_;
  Eigen::Vector3d gravity_direction_ = Eigen::Vector3d::UnitY();
  // The activation rule of ObjectDynamicsOptions for the current pose (the last of activation_window_).
  bool objectIsCarried(const Eigen::Isometry3d& object_pose) const;
  // The object's points on its support (ObjectDynamicsOptions::support_contacts): none when lifted.
  std::vector<SupportContact> supportContacts(const Eigen::Isometry3d& object_pose) const;
  // Height of the object's lowest point along gravity, as the coordinate along gravity (larger is lower).
  double lowestPointAlongGravity(const Eigen::Isometry3d& object_pose) const;

  std::deque<Eigen::Isometry3d> previous_poses_;  // W^{t-1} at the back
  std::deque<Eigen::Isometry3d> activation_window_;  // the newest pose at the back
  std::optional<double> support_level_;             // lowestPointAlongGravity of the first frame
  std::optional<Eigen::Isometry3d> first_pose_;     // the first frame's W (for the support level)
  std::optional<std::array<Eigen::Vector3d, kFingerCount>> previous_final_tips_;
};

}  // namespace hoi
