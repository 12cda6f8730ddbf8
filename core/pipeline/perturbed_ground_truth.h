#pragma once
// "perturbed-gt" kinematics: a stand-in for the depth tracker on sequences with ground truth that
// imitates its typical failures, seeded (docs/method.md lists the magnitudes):
//  - white noise on the wrist and on every joint;
//  - occluded fingers (tips_visible false) open smoothly: their tips drift off the surface, the
//    contact goes missing;
//  - occluded fingers random-walk in abduction and flexion: tangential drift along the surface;
//  - occasional jumps of a finger's flexion that decay over a few frames;
//  - a little noise on the object pose.
#include <random>
#include <vector>

#include "hand/hand_model.h"
#include "pipeline/pipeline_options.h"
#include "synth/ground_truth.h"

namespace hoi {

class PerturbedGroundTruth {
 public:
  PerturbedGroundTruth(const HandModel& hand, PerturbationOptions options);
  // The perturbed (theta, W) of the next ground-truth frame; call in frame order.
  void next(const GroundTruthFrame& truth, HandPose* theta, Eigen::Isometry3d* object_pose);

 private:
  const HandModel& hand_;
  PerturbationOptions options_;
  std::mt19937 rng_;
  std::array<double, kFingerCount> lift_{}, lift_target_{}, drift_abduction_{}, drift_flexion_{}, jump_{};
};

}  // namespace hoi
