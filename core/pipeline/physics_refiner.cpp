#include "pipeline/physics_refiner.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "geometry/rigid_transform.h"
#include "base/error.h"
#include "base/state_stream.h"
#include "physics/tip_ik.h"

namespace hoi {

RefinementMode parseRefinementMode(const std::string& name) {
  if (name == "bl") return RefinementMode::kBaseline;
  if (name == "cso") return RefinementMode::kContactStatus;
  if (name == "cso+fri") return RefinementMode::kContactStatusFriction;
  if (name == "full" || name == "cso+fri+conf") return RefinementMode::kFull;
  throw InputError("--mode", "unknown mode \"" + name + "\"", "use bl, cso, cso+fri or full");
}

std::string refinementModeName(RefinementMode mode) {
  switch (mode) {
    case RefinementMode::kBaseline: return "bl";
    case RefinementMode::kContactStatus: return "cso";
    case RefinementMode::kContactStatusFriction: return "cso+fri";
    case RefinementMode::kFull: return "full";
  }
  return "bl";
}

int FrameResult::contactCount() const {
  int n = 0;
  for (const auto& t : tips) n += t.in_contact;
  return n;
}

PhysicsRefiner::PhysicsRefiner(const HandModel& hand, const ObjectShape& object, PipelineOptions options,
                               RefinementMode mode, double fps, RgbdCameraRig cameras)
    : hand_(hand), object_(&object), options_(options), mode_(mode), dt_s_(1.0 / fps), cameras_(std::move(cameras)) {
  options_.validate();
  if (!(fps > 0)) throw InputError("fps", "must be positive");
  mass_ = hollowMassProperties(object.mesh().vertices, options_.dynamics.object_mass_kg);
}

double PhysicsRefiner::lowestPointAlongGravity(const Eigen::Isometry3d& W) const {
  double lowest = -std::numeric_limits<double>::infinity();
  for (const Eigen::Vector3d& v : object_->mesh().vertices) lowest = std::max(lowest, gravity_direction_.dot(W * v));
  return lowest;
}

std::vector<SupportContact> PhysicsRefiner::supportContacts(const Eigen::Isometry3d& W) const {
  std::vector<SupportContact> supports;
  if (!support_level_) return supports;
  const Eigen::Vector3d& down = gravity_direction_;
  // Two level directions: the patch's extremes along them span the torques the table can take.
  const Eigen::Vector3d level_a = down.unitOrthogonal(), level_b = down.cross(level_a);
  std::array<double, 4> extreme = {std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
                                   std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
  std::array<Eigen::Vector3d, 4> at;
  for (const Eigen::Vector3d& v : object_->mesh().vertices) {
    const Eigen::Vector3d p = W * v;
    if (down.dot(p) < *support_level_ - options_.dynamics.support_tolerance_m) continue;  // above the table
    const double a = level_a.dot(p), b = level_b.dot(p);
    if (a < extreme[0]) extreme[0] = a, at[0] = p;
    if (a > extreme[1]) extreme[1] = a, at[1] = p;
    if (b < extreme[2]) extreme[2] = b, at[2] = p;
    if (b > extreme[3]) extreme[3] = b, at[3] = p;
  }
  if (!std::isfinite(extreme[0])) return supports;  // no point on the table: lifted
  for (const Eigen::Vector3d& p : at) {
    const bool repeated = std::any_of(supports.begin(), supports.end(),
                                      [&p](const SupportContact& s) { return (s.point_m - p).norm() < 1e-6; });
    if (!repeated) supports.push_back(SupportContact{p, -down});
  }
  return supports;
}

void PhysicsRefiner::setGravityDirection(const Eigen::Vector3d& direction) {
  if (!direction.allFinite() || !(direction.norm() > 1e-9))
    throw InputError("gravity direction", "is zero or NaN", "give a direction in the camera frame");
  gravity_direction_ = direction.normalized();
  if (first_pose_) support_level_ = lowestPointAlongGravity(*first_pose_);
}

void PhysicsRefiner::useSupportPlane(const Eigen::Vector3d& normal_towards_camera) {
  if (options_.dynamics.gravity_from_support_plane) setGravityDirection(-normal_towards_camera);
}

bool PhysicsRefiner::objectIsCarried(const Eigen::Isometry3d& W) const {
  const auto& o = options_.dynamics;
  if (o.activation_motion_m <= 0.0) return true;
  if (o.support_tolerance_m > 0.0 && support_level_ && lowestPointAlongGravity(W) < *support_level_ - o.support_tolerance_m)
    return true;  // lifted off its support: only the hand holds it
  const size_t n = activation_window_.size();
  if (n < 2) return false;
  // The means of the window's older and newer halves: the centre of mass, and the rotation (the
  // chordal mean, the summed rotation matrices projected onto SO(3)). Single poses would let the
  // tracker's frame-to-frame jitter switch the physics on.
  const size_t half = n / 2;
  // The mean pose of frames [first, first + half): the centre of mass as translation.
  const auto meanPose = [&](size_t first) {
    Eigen::Isometry3d mean = Eigen::Isometry3d::Identity();
    mean.linear().setZero();
    mean.translation().setZero();
    for (size_t k = first; k < first + half; ++k) {
      mean.linear() += activation_window_[k].linear();
      mean.translation() += activation_window_[k] * mass_.centre_of_mass / double(half);
    }
    return orthonormalized(mean);
  };
  const Eigen::Isometry3d older = meanPose(0), newer = meanPose(n - half);
  if (translationDistance(newer, older) >= o.activation_motion_m) return true;
  return rotationAngleBetween(newer, older) >= o.activation_rotation_rad;
}

void PhysicsRefiner::setObjectModel(const ObjectShape& object) { setObjectModel(object, object.mesh()); }

void PhysicsRefiner::setObjectModel(const ObjectShape& object, const TriangleMesh& inertia_surface) {
  object_ = &object;
  mass_ = hollowMassProperties(inertia_surface.vertices, options_.dynamics.object_mass_kg);
  if (first_pose_) support_level_ = lowestPointAlongGravity(*first_pose_);
}

void PhysicsRefiner::reset() {
  first_pose_.reset();
  previous_poses_.clear();
  activation_window_.clear();
  support_level_.reset();
  previous_final_tips_.reset();
}

void PhysicsRefiner::restoreHistory(const Eigen::Isometry3d& first_object_pose,
                                    const std::vector<Eigen::Isometry3d>& recent_object_poses,
                                    const std::optional<std::array<Eigen::Vector3d, kFingerCount>>& previous_final_tips) {
  reset();
  first_pose_ = first_object_pose;
  support_level_ = lowestPointAlongGravity(first_object_pose);
  for (const auto& W : recent_object_poses) {
    activation_window_.push_back(W);
    previous_poses_.push_back(W);
  }
  // The window holds the current pose too: keep room for it.
  while (static_cast<int>(activation_window_.size()) > options_.dynamics.activation_window_frames - 1 &&
         !activation_window_.empty())
    activation_window_.pop_front();
  while (previous_poses_.size() > 2) previous_poses_.pop_front();
  previous_final_tips_ = previous_final_tips;
}

void PhysicsRefiner::saveState(StateWriter& out) const {
  out.write(std::string("physics"));
  out.write(gravity_direction_);
  out.write(previous_poses_);
  out.write(activation_window_);
  out.write(support_level_);
  out.write(first_pose_);
  out.write(previous_final_tips_);
}

void PhysicsRefiner::restoreState(StateReader& in) {
  in.expect(std::string("physics"), "the physics' section");
  in.read(gravity_direction_);
  in.read(previous_poses_);
  in.read(activation_window_);
  in.read(support_level_);
  in.read(first_pose_);
  in.read(previous_final_tips_);
  if (!gravity_direction_.allFinite() || std::abs(gravity_direction_.norm() - 1.0) > 1e-6) in.corrupt("gravity's direction");
}

FrameResult PhysicsRefiner::process(int index, const HandPose& theta_kin, const Eigen::Isometry3d& W,
                                    const cv::Mat& depth_m, bool physics_active) {
  const auto start = std::chrono::steady_clock::now();
  validateRigid(W, "object_pose of frame " + std::to_string(index));
  FrameResult result;
  result.index = index;
  result.mode = mode_;
  result.theta_kinematic = theta_kin;
  result.object_pose = W;
  result.gravity_direction = gravity_direction_;
  const PosedHand posed_kin = hand_.pose(theta_kin);  // throws on NaN theta
  const auto candidates = computeContactStatus(hand_, posed_kin, *object_, W, options_.contact);
  HandPose theta = theta_kin;
  if (!support_level_) {
    first_pose_ = W;
    support_level_ = lowestPointAlongGravity(W);
  }
  activation_window_.push_back(W);
  while (static_cast<int>(activation_window_.size()) > options_.dynamics.activation_window_frames) activation_window_.pop_front();
  result.object_carried = objectIsCarried(W);
  result.physics_active = physics_active && mode_ != RefinementMode::kBaseline && result.object_carried;
  for (int f = 0; f < kFingerCount; ++f) result.tips[f].candidate = candidates[f];

  if (result.physics_active) {
    const Eigen::Isometry3d w1 = previous_poses_.empty() ? W : previous_poses_.back();
    const Eigen::Isometry3d w2 = previous_poses_.size() < 2 ? w1 : previous_poses_[previous_poses_.size() - 2];
    const ObjectDynamics dynamics = computeObjectDynamics(w2, w1, W, dt_s_, mass_, options_.dynamics, gravity_direction_);
    const std::vector<SupportContact> supports =
        options_.dynamics.support_contacts ? supportContacts(W) : std::vector<SupportContact>();
    const ContactOptimizationResult optimized = optimizeContacts(candidates, dynamics, options_.optimizer, nullptr, supports);
    for (size_t k = 0; k < supports.size(); ++k) result.supports.push_back(SupportResult{supports[k], optimized.supports[k]});
    result.energies = optimized.energies;
    result.required_force_n = dynamics.required_force;
    result.required_torque_nm = dynamics.required_torque;
    result.centre_of_mass_m = dynamics.centre_of_mass;
    result.residual_force_n = optimized.residual_force;
    result.residual_torque_nm = optimized.residual_torque;
    const double weight_n = options_.dynamics.object_mass_kg * options_.dynamics.gravity_m_s2;  // G_o
    std::array<std::optional<Eigen::Vector3d>, kFingerCount> targets;
    for (int f = 0; f < kFingerCount; ++f) {
      TipResult& tip = result.tips[f];
      tip.optimized = optimized.contacts[f];
      const int sphere = hand_.fingertipSphere(f);
      const double radius = hand_.spheres()[sphere].radius;
      if (mode_ == RefinementMode::kFull)
        tip.confidence = kinematicConfidence(depth_m, cameras_.depth, posed_kin.centres[sphere], radius, options_.confidence);
      Eigen::Vector3d target_tip = tip.optimized.refined_tip;  // cso: IK to T^(r)
      tip.slide.tip = target_tip;
      tip.slide.no_slide_tip = target_tip;
      if ((mode_ == RefinementMode::kContactStatusFriction || mode_ == RefinementMode::kFull) && previous_final_tips_) {
        // W^t (W^{t-1})^-1 T^(f),t-1, through the surface's own motion where the object deforms.
        Eigen::Vector3d in_model = previous_poses_.back().inverse() * (*previous_final_tips_)[f];
        if (surface_motion_) in_model = surface_motion_(in_model);
        tip.slide = decideSlideFrom(tip.optimized.refined_tip, candidates[f].push_normal, W * in_model,
                                    tip.optimized.normal_force_n, weight_n, tip.confidence.confidence,
                                    mode_ == RefinementMode::kFull, options_.slide);
        target_tip = tip.slide.tip;
      }
      // Tips beyond the optimiser's reach keep their kinematic pose (no IK target): a target there
      // would only re-project the tip and let it walk with the sampling of Eq. 3.
      if (candidates[f].distance_m > options_.optimizer.max_candidate_distance_m) continue;
      // IK moves the sphere; T (the sphere point nearest the object, Eq. 3) moves with its centre, so
      // the centre's target is its kinematic position displaced by T^(s) - T.
      targets[f] = posed_kin.centres[sphere] + (target_tip - candidates[f].tip_point);
    }
    std::array<double, kHandDofCount> joint_confidence{};
    const bool weigh_joints = mode_ == RefinementMode::kFull && options_.ik.seen_joint_rad_weight > 0.0;
    if (weigh_joints)
      joint_confidence = fingerJointConfidences(hand_, posed_kin, depth_m, cameras_.depth, options_.confidence);
    const TipIkResult ik =
        solveTipIk(hand_, theta_kin, theta_kin, targets, options_.ik, weigh_joints ? &joint_confidence : nullptr);
    theta = ik.theta;
    result.ik_max_error_m = ik.max_target_error_m;
  }
  result.theta = theta;
  const PosedHand posed = hand_.pose(theta);
  const auto final_candidates = computeContactStatus(hand_, posed, *object_, W, options_.contact);
  std::array<Eigen::Vector3d, kFingerCount> final_tips;
  for (int f = 0; f < kFingerCount; ++f) {
    TipResult& tip = result.tips[f];
    tip.final_tip = final_candidates[f].tip_point;
    tip.final_distance_m = final_candidates[f].distance_m;
    tip.in_contact = tip.final_distance_m <= options_.eval.contact_eps_m;
    final_tips[f] = tip.final_tip;
    result.tips_m[f] = posed.centres[hand_.fingertipSphere(f)];
    result.tips_px[f] = cameras_.color ? cameras_.projectToColor(result.tips_m[f]) : cameras_.depth.project(result.tips_m[f]);
  }
  previous_final_tips_ = final_tips;
  previous_poses_.push_back(W);
  while (previous_poses_.size() > 2) previous_poses_.pop_front();
  result.physics_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace hoi
