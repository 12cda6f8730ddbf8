#pragma once
// Tip inverse kinematics (paper Sec. 4.3, last step): theta such that fingertip sphere centres
// reach their targets, within joint limits, staying near a reference pose (theta_kin). Solved by
// Ceres Levenberg-Marquardt with the hand's analytic Jacobians and box bounds on theta.
#include <array>
#include <optional>
#include <string>

#include "hand/hand_model.h"

namespace hoi {

class ObjectShape;

struct TipIkOptions {
  double regularization_rad_weight = 1e-4;    // m^2 per rad^2 of departure from the reference pose
  double regularization_trans_weight = 1e-2;  // m^2 per m^2 of wrist translation departure
  // The wrist (DOFs 3-7) is well seen by the tracker: moving it to reach hidden tips would move
  // every visible tip too.
  double regularization_wrist_rad_weight = 1e-2;  // m^2 per rad^2
  // Finger abduction (the first DOF of each finger), by default as free as the flexions. Raised to
  // the wrist's 1e-2 the flexions do the reaching and a target's sideways part is mostly left:
  // better with perturbed-gt, whose hidden fingers never lose an abduction the IK gave them, worse
  // with the depth tracker and a known model, whose contacts move sideways as the object turns
  // (docs/method.md has the figures).
  double regularization_abduction_rad_weight = 1e-4;  // m^2 per rad^2
  // Added to a finger DOF's weight in proportion to its depth confidence (dof_confidence of
  // solveTipIk, 0..1): joints the depth sees are left where the tracker put them. Off, as the
  // paper's IK: a tie on the dev split (docs/method.md, "Choosing defaults on the dev split").
  double seen_joint_rad_weight = 0.0;  // m^2 per rad^2 at confidence 1 (0: off; was 2e-3)
  // Hold the wrist (DOFs 0-7) at the initial pose and move the fingers only. A wrist moved to reach
  // tips is undone by a tracker that sees it, while the fingers' compensation for it stays: fed
  // back frame after frame, the hidden fingers walked off the object (movebox, perturbed-gt, cso:
  // the middle tip 4 -> 25 mm off the surface in 30 frames).
  bool hold_wrist = true;
  int max_iterations = 15;
  double function_tolerance = 1e-10;
  static constexpr const char* kParameterStage = "ik";  // its parameters are ik.*
  template <class Self, class Fields> static void describe(Self& self, Fields& f) {
    f.real("regularization_rad_weight", self.regularization_rad_weight, 0.0, 1e3, "tip IK: pull towards theta_kin (m^2/rad^2)");
    f.real("regularization_trans_weight", self.regularization_trans_weight, 0.0, 1e3, "tip IK: pull of the wrist translation");
    f.real("regularization_abduction_rad_weight", self.regularization_abduction_rad_weight, 0.0, 1e3,
           "tip IK: pull of the finger abductions towards theta_kin (m^2/rad^2)");
    f.real("regularization_wrist_rad_weight", self.regularization_wrist_rad_weight, 0.0, 1e3,
           "tip IK: pull of the wrist rotation and wrist joints");
    f.real("seen_joint_rad_weight", self.seen_joint_rad_weight, 0.0, 1e3,
           "tip IK (full): added pull of a finger joint towards theta_kin at depth confidence 1 (m^2/rad^2)");
    f.flag("hold_wrist", self.hold_wrist, "tip IK: hold the wrist at theta_kin and move the fingers only");
    f.integer("max_iterations", self.max_iterations, 1, 1000, "tip IK iterations");
  }
  void validate() const;  // describe's ranges; function_tolerance > 0
};

// Options of the sequence generators' IK (synth/scenario, sim/interaction_simulation), not the
// paper's: placing a whole hand on grasp targets (the wrist free, every joint nearly unregularised),
// and moving the fingers alone (the wrist held, every finger joint nearly free).
TipIkOptions graspPlacementIkOptions(int max_iterations = 200);
TipIkOptions fingersOnlyIkOptions(int max_iterations);

struct TipIkResult {
  HandPose theta = HandPose::Zero();
  double max_target_error_m = 0.0;  // over the active fingers
  int iterations = 0;
  bool converged = false;
};

// Keeps every hand sphere outside an object whose frame is the IK's frame: one residual per sphere,
// sqrt(weight) max(0, r_s - sd(c_s)), in metres of penetration against the tip residuals' metres of
// target error. The scenario generator's grasps use it (synth/scenario.cpp); the paper's IK (Sec. 4.3)
// has no such term, and the physics does not pass one.
struct SphereClearance {
  const ObjectShape* object = nullptr;
  double weight = 100.0;
};

// targets[f]: the world position the centre of fingertip sphere f must reach, or nullopt for a
// finger left free (held near the reference). The solve starts from `initial`. dof_confidence
// (optional, 0..1 per DOF, fingerJointConfidences): each finger DOF's pull towards the reference
// grows by options.seen_joint_rad_weight times it.
TipIkResult solveTipIk(const HandModel& hand, const HandPose& initial, const HandPose& reference,
                       const std::array<std::optional<Eigen::Vector3d>, kFingerCount>& targets,
                       const TipIkOptions& options = {},
                       const std::array<double, kHandDofCount>* dof_confidence = nullptr,
                       const SphereClearance* clearance = nullptr);

// A hand pose whose fingertip sphere centres reach tips_m: the rest pose moved onto their centroid,
// then the tip IK with the wrist free (a start for sequences whose ground truth has fingertips but no
// theta, and for fitting the hand to a recorded one). Throws InputError for NaN in tips_m.
HandPose initialPoseFromFingertips(const HandModel& hand, const std::array<Eigen::Vector3d, kFingerCount>& tips_m);

}  // namespace hoi
