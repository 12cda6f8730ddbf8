#pragma once
// ground_truth.json of a generated sequence (docs/formats.md): per frame theta, fingertips (3D and
// colour pixels, visibility), object pose, contacts with forces, and whether the object is held.
#include <array>
#include <filesystem>
#include <optional>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

#include "hand/hand_model.h"
#include "physics/physics_options.h"

namespace hoi {

inline constexpr const char* kGroundTruthFormatTag = "hoi-ground-truth/1";

struct GroundTruthContact {
  bool in_contact = false;
  bool loaded = false;
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
  Eigen::Vector3d force = Eigen::Vector3d::Zero();
};

struct GroundTruthFrame {
  int index = 0;
  bool has_theta = false;
  HandPose theta = HandPose::Zero();
  std::array<Eigen::Vector3d, kFingerCount> tips_m;   // fingertip sphere centres, camera frame
  std::array<Eigen::Vector2d, kFingerCount> tips_px;  // in the colour image
  std::array<bool, kFingerCount> tips_visible{};
  Eigen::Matrix4d object_pose = Eigen::Matrix4d::Identity();
  std::array<GroundTruthContact, kFingerCount> contacts;
  bool held = false;
  // Whether the file said so: a recording's ground truth may hold its tips only, and then held and
  // the contacts are unknown, not false (the metrics fall back to the results' object_carried).
  bool held_known = true;
  bool contacts_known = true;
  Eigen::Vector3d object_linear_acceleration = Eigen::Vector3d::Zero();
  Eigen::Vector3d object_angular_velocity = Eigen::Vector3d::Zero();
  Eigen::Vector3d object_angular_acceleration = Eigen::Vector3d::Zero();
  bool object_on_support = false;  // touching the table (simulated sequences)
};

struct GroundTruth {
  std::string sequence;
  std::string object_name;
  std::string object_mesh_file;  // relative to the sequence folder, may be empty
  std::string hand_model_file;   // relative, may be empty
  double object_mass_kg = kPaperObjectMassKg;
  double friction_mu = kPaperFrictionMu;
  Eigen::Vector3d gravity = Eigen::Vector3d(0, kStandardGravityMS2, 0);  // camera frame
  // Simulated sequences (hoi bench, core/sim): the engine ("mujoco 2.2.2"; empty for the generated
  // scenarios), the camera kind ("third-person", "egocentric"), the hand that made the truth when it
  // is not hand_model (relative path), what tips_m are ("sphere centre", or "distal surface": the
  // distal end of the finger on its surface, where a person clicks), and the object's mass
  // properties from the simulator (canonical frame).
  std::string simulator;
  std::string camera;
  std::string true_hand_file;
  std::string tip_point = "sphere centre";
  std::optional<Eigen::Vector3d> object_centre_of_mass_m;
  std::optional<Eigen::Matrix3d> object_inertia_kg_m2;
  std::vector<GroundTruthFrame> frames;
};

nlohmann::json groundTruthToJson(const GroundTruth& truth);
GroundTruth groundTruthFromJson(const nlohmann::json& json, const std::string& source);
void writeGroundTruth(const GroundTruth& truth, const std::filesystem::path& path);
GroundTruth readGroundTruth(const std::filesystem::path& path);

}  // namespace hoi
