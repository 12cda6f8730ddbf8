#pragma once
// "perturbed-gt" kinematics: a stand-in for the depth tracker on sequences with ground truth
// (PerturbationOptions says what it imitates; docs/method.md lists the magnitudes).
#include <optional>
#include <random>

#include "hand/hand_model.h"
#include "pipeline/pipeline_options.h"
#include "synth/ground_truth.h"

namespace hoi {

class PerturbedGroundTruth {
 public:
  PerturbedGroundTruth(const HandModel& hand, PerturbationOptions options);
  // The perturbed (theta, W) of the next ground-truth frame; call in frame order.
  void next(const GroundTruthFrame& truth, HandPose* theta, Eigen::Isometry3d* object_pose);
  // The pose the next frame starts from: the refined pose (physics on) instead of this tracker's own
  // last output (bl). The paper's feedback.
  void feedback(const HandPose& refined_theta) { previous_ = refined_theta; }

 private:
  const HandModel& hand_;
  PerturbationOptions options_;
  std::mt19937 rng_;
  std::optional<HandPose> previous_;
};

}  // namespace hoi
