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
  // The wrist and palm are well seen: truth plus noise.
  HandPose t = truth.theta;
  for (int i = 0; i < 3; ++i) t[i] += o.wrist_noise_m * gauss(rng_);
  for (int i = 3; i < 6; ++i) t[i] += o.wrist_rotation_noise_rad * gauss(rng_);
  for (int i = 6; i < 8; ++i) t[i] += o.joint_noise_rad * gauss(rng_);
  const HandPose start = previous_ ? *previous_ : truth.theta;
  for (int f = 0; f < kFingerCount; ++f) {
    const int d = fingerDofBase(f);
    const bool seen = truth.tips_visible[f];
    for (int k = 0; k < 4; ++k) {
      const int i = d + k;
      double value;
      if (seen) {
        // Data pulls the finger towards the truth.
        value = start[i] + o.visible_convergence * (truth.theta[i] - start[i]);
      } else {
        // No data: the hand prior pulls towards its mean pose (flexions prior_flexion_rad,
        // abduction kept), and the estimate random-walks.
        const double prior = k == 0 ? start[i] : o.prior_flexion_rad;
        value = start[i] + o.occluded_prior_pull * (prior - start[i]);
        if (k <= 1) value += o.occluded_drift_rad * gauss(rng_);
      }
      t[i] = value + o.joint_noise_rad * gauss(rng_);
    }
    if (unit(rng_) < o.jump_probability) {
      const double jump = (unit(rng_) < 0.5 ? -1.0 : 1.0) * o.jump_rad;
      t[d + 1] += jump;
      t[d + 2] += 0.5 * jump;
    }
  }
  *theta = hand_.limits().clamp(t);
  previous_ = *theta;
  Eigen::Isometry3d w;
  w.matrix() = truth.object_pose;
  const Eigen::Vector3d dr(gauss(rng_), gauss(rng_), gauss(rng_)), dt(gauss(rng_), gauss(rng_), gauss(rng_));
  // Rotation noise about the object's own origin (not the camera's: that would add lever-arm
  // translation noise of rotation x distance to the camera), translation noise separately.
  const Eigen::Isometry3d rotation_noise = rigidFromAxisAngle(o.object_rotation_noise_rad * dr, Eigen::Vector3d::Zero());
  Eigen::Isometry3d perturbed = w;
  perturbed.linear() = rotation_noise.linear() * w.linear();
  perturbed.translation() = w.translation() + o.object_noise_m * dt;
  *object_pose = perturbed;
}

}  // namespace hoi
