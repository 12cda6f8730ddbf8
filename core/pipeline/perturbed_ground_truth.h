#pragma once
// "perturbed-gt" kinematics: a stand-in for the depth tracker on sequences with ground truth
// (PerturbationOptions says what it imitates; docs/method.md lists the magnitudes).
#include <array>
#include <optional>
#include <random>

#include <opencv2/core/mat.hpp>

#include "geometry/camera.h"
#include "hand/hand_model.h"
#include "pipeline/pipeline_options.h"
#include "io/ground_truth.h"

namespace hoi {

class StateWriter;
class StateReader;

// Which theta DOFs the frame's depth constrains (the wrist's are always seen). A finger DOF is
// seen when a sphere it moves, posed at the truth, is seen: its centre's pixel in `depth_m`
// (metres, the depth camera's) holds a depth no nearer than the sphere's front surface minus
// `tolerance_m`. The tip sphere also counts as seen when the ground truth says so. Without depth
// (empty), a finger is seen exactly when its tip is.
std::array<bool, kHandDofCount> seenHandDofs(const HandModel& hand, const GroundTruthFrame& truth, const cv::Mat& depth_m,
                                             const PinholeIntrinsics& depth_camera, double tolerance_m);

class PerturbedGroundTruth {
 public:
  PerturbedGroundTruth(const HandModel& hand, PerturbationOptions options);
  // The perturbed (theta, W) of the next ground-truth frame; call in frame order. With the frame's
  // depth (options.joints_seen_by_spheres), the joints it constrains converge to the truth;
  // without, whole fingers do when their tips are visible.
  void next(const GroundTruthFrame& truth, HandPose* theta, Eigen::Isometry3d* object_pose);
  void next(const GroundTruthFrame& truth, const cv::Mat& depth_m, const PinholeIntrinsics& depth_camera, HandPose* theta,
            Eigen::Isometry3d* object_pose);
  // The pose the next frame starts from: the refined pose (physics on) instead of this tracker's own
  // last output (bl). The paper's feedback.
  void feedback(const HandPose& refined_theta) { previous_ = refined_theta; }
  // The noise generator and its correlated state, for a checkpoint (base/state_stream.h).
  void saveState(StateWriter& out) const;
  void restoreState(StateReader& in);

 private:
  // seen: seenHandDofs of `truth` (which also checks that it has a theta).
  void step(const GroundTruthFrame& truth, const std::array<bool, kHandDofCount>& seen, HandPose* theta,
            Eigen::Isometry3d* object_pose);

  const HandModel& hand_;
  PerturbationOptions options_;
  std::mt19937 rng_;
  std::optional<HandPose> previous_;
  // The correlated noise's state (unit variance): wrist DOFs 0-7, object rotation and translation,
  // finger joints.
  std::array<double, 8> wrist_noise_{};
  std::array<double, 6> object_noise_{};
  std::array<double, 4 * kFingerCount> finger_noise_{};
  bool noise_started_ = false;
};

}  // namespace hoi
