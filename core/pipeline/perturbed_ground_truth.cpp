#include "pipeline/perturbed_ground_truth.h"

#include "geometry/rigid_transform.h"
#include "io/error.h"

namespace hoi {

PerturbedGroundTruth::PerturbedGroundTruth(const HandModel& hand, PerturbationOptions options)
    : hand_(hand), options_(options), rng_(static_cast<unsigned>(options.seed)) {
  options_.validate();
}

void PerturbedGroundTruth::next(const GroundTruthFrame& truth, HandPose* theta, Eigen::Isometry3d* object_pose) {
  if (!truth.has_theta)
    throw InputError("ground truth frame " + std::to_string(truth.index), "has no theta",
                     "perturbed-gt needs a generated sequence with hand poses (hoi synth --scenario ...)");
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const PerturbationOptions& o = options_;
  HandPose t = truth.theta;
  for (int i = 0; i < 3; ++i) t[i] += o.wrist_noise_m * gauss(rng_);
  for (int i = 3; i < 6; ++i) t[i] += o.wrist_rotation_noise_rad * gauss(rng_);
  for (int i = 6; i < kHandDofCount; ++i) t[i] += o.joint_noise_rad * gauss(rng_);
  for (int f = 0; f < kFingerCount; ++f) {
    const bool occluded = !truth.tips_visible[f];
    // Opening of occluded fingers: a smooth approach to a random target while hidden.
    if (occluded && lift_target_[f] == 0.0) lift_target_[f] = o.occluded_lift_rad * (0.5 + 0.5 * unit(rng_));
    if (!occluded) lift_target_[f] = 0.0;
    lift_[f] = o.drift_decay * lift_[f] + (1.0 - o.drift_decay) * lift_target_[f];
    // Tangential drift of occluded fingers (random walk, decaying once the finger is seen again).
    const double step = occluded ? o.occluded_drift_rad * std::sqrt(1.0 - o.drift_decay * o.drift_decay) : 0.0;
    drift_abduction_[f] = o.drift_decay * drift_abduction_[f] + step * gauss(rng_);
    drift_flexion_[f] = o.drift_decay * drift_flexion_[f] + step * gauss(rng_);
    // Occasional jumps.
    jump_[f] *= o.drift_decay;
    if (unit(rng_) < o.jump_probability) jump_[f] += (unit(rng_) < 0.5 ? -1.0 : 1.0) * o.jump_rad;
    const int d = fingerDofBase(f);
    t[d] += drift_abduction_[f];
    t[d + 1] += drift_flexion_[f] - lift_[f] + 0.5 * jump_[f];
    t[d + 2] += -0.8 * lift_[f] + 0.5 * jump_[f];
    t[d + 3] += -0.5 * lift_[f];
  }
  *theta = hand_.limits().clamp(t);
  Eigen::Isometry3d w;
  w.matrix() = truth.object_pose;
  const Eigen::Vector3d dr(gauss(rng_), gauss(rng_), gauss(rng_)), dt(gauss(rng_), gauss(rng_), gauss(rng_));
  *object_pose = rigidFromAxisAngle(o.object_rotation_noise_rad * dr, o.object_noise_m * dt) * w;
}

}  // namespace hoi
