#pragma once
// What the pipeline produces for one frame: everything the CLI writes and the workbench shows.
#include <array>
#include <memory>
#include <string>
#include <vector>

#include "hand/hand_model.h"
#include "physics/contact_optimizer.h"
#include "physics/slide_prevention.h"

namespace hoi {

struct DeformationSnapshot;  // object/deformation_graph.h

enum class RefinementMode { kBaseline, kContactStatus, kContactStatusFriction, kFull };
// "bl", "cso", "cso+fri", "full" (= cso+fri+conf). Throws InputError for other names.
RefinementMode parseRefinementMode(const std::string& name);
std::string refinementModeName(RefinementMode mode);

struct TipResult {
  TipContactCandidate candidate;      // Eq. 3, from theta_kin
  OptimizedContact optimized;         // Eqs. 5-11 (zero in bl)
  ConfidenceMeasure confidence;       // Eq. 12
  SlideDecision slide;                // Eqs. 13-14
  Eigen::Vector3d final_tip = Eigen::Vector3d::Zero();  // T^(f): contact candidate after IK
  double final_distance_m = 0.0;      // tip-to-surface distance after IK
  bool in_contact = false;            // final distance <= eval.contact_eps_m
};

// A contact of the object with its support (ObjectDynamicsOptions::support_contacts) and the force
// Eqs. 5-11 gave it.
struct SupportResult {
  SupportContact contact;
  OptimizedContact optimized;
};

struct FrameResult {
  int index = 0;
  RefinementMode mode = RefinementMode::kBaseline;
  bool physics_active = false;
  bool object_carried = false;  // the object moved within the activation window (every mode)
  bool object_lost = false;     // the depth tracker lost the object (too few points): W^t is W^{t-1}
  bool hand_lost = false;       // the depth tracker did not see the hand: theta_kinematic^t is theta^{t-1}
  // Tracking health of the depth tracker (KinematicTracker, docs/tracker.md): the share of hand
  // points the model explains and of the model's visible points the depth lacks; lost: the hand
  // was not seen or its fit is unhealthy, or the object was lost; recovered: the automatic start
  // found the hand again in this frame. Perturbed-gt runs leave them at 1, 0, false, false.
  double hand_explained_ratio = 1.0;
  double hand_unsupported_ratio = 0.0;
  bool lost = false;
  bool recovered = false;
  // object.nonrigid: the largest displacement of the object's deformation graph nodes (D(g) - g) in
  // this frame; 0 for a rigid object.
  double object_deformation_mm = 0.0;
  // object.nonrigid: the deformation graph of this frame (D of W = W_rigid D, canonical), null for a
  // rigid object. The workbench warps the canonical model with it (DeformationGraph(snapshot)).
  std::shared_ptr<const DeformationSnapshot> object_deformation;
  HandPose theta_kinematic = HandPose::Zero();
  HandPose theta = HandPose::Zero();  // refined (= kinematic in bl)
  Eigen::Isometry3d object_pose = Eigen::Isometry3d::Identity();
  std::array<Eigen::Vector3d, kFingerCount> tips_m;   // fingertip sphere centres (camera frame)
  std::array<Eigen::Vector2d, kFingerCount> tips_px;  // in the colour image
  std::array<TipResult, kFingerCount> tips;
  std::vector<SupportResult> supports;  // physics_active frames with the object on its support
  ContactEnergies energies;
  // What the contacts had to supply (Eqs. 6-8; physics_active frames): m dv/dt - m g, tau, and the
  // centre of mass the torques are taken about. With the tips' candidates they pose Eq. 5 again
  // (explainContactChoice).
  Eigen::Vector3d required_force_n = Eigen::Vector3d::Zero();
  Eigen::Vector3d required_torque_nm = Eigen::Vector3d::Zero();
  Eigen::Vector3d centre_of_mass_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d gravity_direction = Eigen::Vector3d::UnitY();  // unit, camera frame (every frame)
  Eigen::Vector3d residual_force_n = Eigen::Vector3d::Zero();
  Eigen::Vector3d residual_torque_nm = Eigen::Vector3d::Zero();
  double ik_max_error_m = 0.0;
  double kinematic_ms = 0.0;
  double physics_ms = 0.0;
  int contactCount() const;
};

}  // namespace hoi
