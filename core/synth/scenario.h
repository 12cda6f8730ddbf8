#pragma once
// Scripted hand-object scenarios with exact ground truth, named after the paper's sequences:
//   movebox (480 frames): reach, grasp with thumb and three fingers, lift, carry, turn, put down;
//   rotatebottle (390): the bottle turns in the hand, fingers regrasp, a lightly loaded tip slides;
//   handletoy (550): regrasps, and stretches where loaded fingers are hidden behind the toy.
// The hand is the project's sphere-mesh hand; grasps come from tip IK onto surface targets, so
// loaded contacts are exactly on the surface and do not slide over it, and no sphere of the hand
// sinks into the object (the IK's SphereClearance; the hand opens and closes along the contact
// normals). Contact forces are the
// minimum-norm forces inside the friction cones that explain the object's motion under gravity.
#include <array>
#include <memory>
#include <string>
#include <vector>

#include "hand/hand_model.h"
#include "object/object_shape.h"
#include "physics/physics_options.h"
#include "io/ground_truth.h"

namespace hoi {

struct ScenarioFrame {
  int index = 0;
  HandPose theta = HandPose::Zero();
  Eigen::Isometry3d object_pose = Eigen::Isometry3d::Identity();  // canonical -> camera (W^t)
  bool held = false;                                              // the object is off its support
  std::array<GroundTruthContact, kFingerCount> contacts;  // camera frame; force on the object (N)
  Eigen::Vector3d object_linear_acceleration = Eigen::Vector3d::Zero();   // m/s^2, camera frame
  Eigen::Vector3d object_angular_velocity = Eigen::Vector3d::Zero();      // rad/s
  Eigen::Vector3d object_angular_acceleration = Eigen::Vector3d::Zero();  // rad/s^2
  double force_residual_n = 0.0;
  double torque_residual_nm = 0.0;
  bool forces_within_cones = true;
};

struct Scenario {
  std::string name;
  double fps = 30.0;
  HandModel hand;
  std::unique_ptr<ObjectShape> object;
  double object_mass_kg = kPaperObjectMassKg;
  double friction_mu = kPaperFrictionMu;
  double table_height_y_m = 0.10;  // the support plane y = const in the camera frame (y down)
  Eigen::Vector3d gravity = Eigen::Vector3d(0.0, kStandardGravityMS2, 0.0);
  std::vector<ScenarioFrame> frames;
};

const std::vector<std::string>& benchmarkScenarioNames();
// frame_count 0: the paper's length. Throws InputError for an unknown name or bad count.
Scenario buildScenario(const std::string& name, int frame_count = 0);

}  // namespace hoi
