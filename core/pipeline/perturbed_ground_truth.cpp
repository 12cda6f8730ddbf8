#include "pipeline/perturbed_ground_truth.h"

#include <cmath>
#include <sstream>

#include "geometry/rigid_transform.h"
#include "base/error.h"
#include "base/state_stream.h"

namespace hoi {

PerturbedGroundTruth::PerturbedGroundTruth(const HandModel& hand, PerturbationOptions options)
    : hand_(hand), options_(options), rng_(static_cast<unsigned>(options.seed)) {
  options_.validate();
}

namespace {

void requireTheta(const GroundTruthFrame& truth) {
  if (!truth.has_theta)
    throw InputError("ground truth frame " + std::to_string(truth.index), "has no theta",
                     "perturbed-gt needs a generated sequence with hand poses (hoi synth --scenario ...)");
}

bool isFingerDof(int dof) { return dof >= fingerDofBase(0) && dof < fingerDofBase(kFingerCount); }

}  // namespace

std::array<bool, kHandDofCount> seenHandDofs(const HandModel& hand, const GroundTruthFrame& truth, const cv::Mat& depth_m,
                                             const PinholeIntrinsics& depth_camera, double tolerance_m) {
  requireTheta(truth);
  std::array<bool, kHandDofCount> seen{};
  for (int i = 0; i < fingerDofBase(0); ++i) seen[i] = true;  // the wrist and palm are well seen
  for (int f = 0; f < kFingerCount; ++f)
    if (truth.tips_visible[f])
      for (int k = 0; k < 4; ++k) seen[fingerDofBase(f) + k] = true;
  if (depth_m.empty()) return seen;
  if (depth_m.type() != CV_32FC1 || depth_m.cols != depth_camera.width || depth_m.rows != depth_camera.height)
    throw InputError("perturbed-gt depth", "is not a float depth image of the depth camera's size");
  const PosedHand posed = hand.pose(truth.theta);
  const auto& joints = hand.joints();
  for (size_t s = 0; s < hand.spheres().size(); ++s) {
    const Eigen::Vector3d& c = posed.centres[s];
    const double r = hand.spheres()[s].radius;
    if (c.z() <= r) continue;
    const Eigen::Vector2d px = depth_camera.project(c);
    const int u = static_cast<int>(std::lround(px.x())), v = static_cast<int>(std::lround(px.y()));
    if (u < 0 || v < 0 || u >= depth_camera.width || v >= depth_camera.height) continue;
    const float z = depth_m.at<float>(v, u);
    if (!(z > 0.0f) || z < c.z() - r - tolerance_m) continue;  // a hole, or something nearer hides it
    for (int j = hand.spheres()[s].joint; j >= 0; j = joints[j].parent)
      if (isFingerDof(joints[j].dof)) seen[joints[j].dof] = true;
  }
  return seen;
}

void PerturbedGroundTruth::next(const GroundTruthFrame& truth, HandPose* theta, Eigen::Isometry3d* object_pose) {
  next(truth, cv::Mat(), PinholeIntrinsics(), theta, object_pose);
}

void PerturbedGroundTruth::next(const GroundTruthFrame& truth, const cv::Mat& depth_m,
                                const PinholeIntrinsics& depth_camera, HandPose* theta,
                                Eigen::Isometry3d* object_pose) {
  const cv::Mat& depth = options_.joints_seen_by_spheres ? depth_m : cv::Mat();
  step(truth, seenHandDofs(hand_, truth, depth, depth_camera, options_.seen_tolerance_m), theta, object_pose);
}

void PerturbedGroundTruth::step(const GroundTruthFrame& truth, const std::array<bool, kHandDofCount>& seen,
                                HandPose* theta, Eigen::Isometry3d* object_pose) {
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const PerturbationOptions& o = options_;
  // Pose noise as a tracker makes it: an AR(1) process per component, stationary unit variance, with
  // the correlation r from one frame to the next (0: white noise); `white` is this frame's draw.
  const auto correlated = [this](double* state, double r, double white) {
    *state = noise_started_ ? r * *state + std::sqrt(1.0 - r * r) * white : white;
    return *state;
  };
  const double rho = o.pose_noise_correlation;
  // The wrist and palm are well seen: truth plus noise.
  HandPose t = truth.theta;
  for (int i = 0; i < 3; ++i) t[i] += o.wrist_noise_m * correlated(&wrist_noise_[i], rho, gauss(rng_));
  for (int i = 3; i < 6; ++i) t[i] += o.wrist_rotation_noise_rad * correlated(&wrist_noise_[i], rho, gauss(rng_));
  for (int i = 6; i < 8; ++i) t[i] += o.joint_noise_rad * correlated(&wrist_noise_[i], rho, gauss(rng_));
  // A seen finger joint's noise is correlated too (o.joint_noise_correlation), scaled so that its
  // error after the convergence below has the same variance as with white noise: with
  // e_t = (1 - c) e_{t-1} + s n_t and n AR(1) with correlation r, var e = s^2 (1 + (1-c) r) /
  // ((1 - (1-c)^2) (1 - (1-c) r)). A hidden joint's noise stays white: its estimate integrates it.
  const double keep = 1.0 - o.visible_convergence, rj = o.joint_noise_correlation;
  const double seen_noise_scale = std::sqrt((1.0 - keep * rj) / (1.0 + keep * rj));
  const HandPose start = previous_ ? *previous_ : truth.theta;
  for (int f = 0; f < kFingerCount; ++f) {
    const int d = fingerDofBase(f);
    for (int k = 0; k < 4; ++k) {
      const int i = d + k;
      double value;
      if (seen[i]) {
        // Data pulls the finger towards the truth.
        value = start[i] + o.visible_convergence * (truth.theta[i] - start[i]);
      } else {
        // No data: the hand prior pulls towards its mean pose (flexions prior_flexion_rad,
        // abduction kept), and the estimate random-walks.
        const double prior = k == 0 ? start[i] : o.prior_flexion_rad;
        value = start[i] + o.occluded_prior_pull * (prior - start[i]);
        if (k <= 1) value += o.occluded_drift_rad * gauss(rng_);
      }
      const double white = gauss(rng_);
      const double lingering = correlated(&finger_noise_[i - fingerDofBase(0)], rj, white);
      t[i] = value + o.joint_noise_rad * (seen[i] ? seen_noise_scale * lingering : white);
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
  for (double& component : object_noise_) correlated(&component, rho, gauss(rng_));
  noise_started_ = true;
  const Eigen::Vector3d dr(object_noise_[0], object_noise_[1], object_noise_[2]);
  const Eigen::Vector3d dt(object_noise_[3], object_noise_[4], object_noise_[5]);
  // Rotation noise about the object's own origin (not the camera's: that would add lever-arm
  // translation noise of rotation x distance to the camera), translation noise separately.
  const Eigen::Isometry3d rotation_noise = rigidFromAxisAngle(o.object_rotation_noise_rad * dr, Eigen::Vector3d::Zero());
  Eigen::Isometry3d perturbed = w;
  perturbed.linear() = rotation_noise.linear() * w.linear();
  perturbed.translation() = w.translation() + o.object_noise_m * dt;
  *object_pose = perturbed;
}

void PerturbedGroundTruth::saveState(StateWriter& out) const {
  out.write(std::string("perturbed-gt"));
  std::ostringstream rng;
  rng << rng_;
  out.write(rng.str());
  out.write(previous_);
  out.write(wrist_noise_);
  out.write(object_noise_);
  out.write(finger_noise_);
  out.write(noise_started_);
}

void PerturbedGroundTruth::restoreState(StateReader& in) {
  in.expect(std::string("perturbed-gt"), "the perturbation's section");
  std::string rng_text;
  in.read(rng_text);
  std::istringstream rng(rng_text);
  rng >> rng_;
  if (rng.fail()) in.corrupt("the noise generator");
  in.read(previous_);
  in.read(wrist_noise_);
  in.read(object_noise_);
  in.read(finger_noise_);
  in.read(noise_started_);
  if (previous_ && !previous_->allFinite()) in.corrupt("the previous pose");
}

}  // namespace hoi
