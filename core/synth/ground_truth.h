#pragma once
// ground_truth.json of a generated sequence (docs/formats.md): per frame theta, fingertips (3D and
// colour pixels, visibility), object pose, contacts with forces, and whether the object is held.
#include <array>
#include <filesystem>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

#include "hand/hand_model.h"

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
  Eigen::Vector3d object_linear_acceleration = Eigen::Vector3d::Zero();
  Eigen::Vector3d object_angular_velocity = Eigen::Vector3d::Zero();
  Eigen::Vector3d object_angular_acceleration = Eigen::Vector3d::Zero();
};

struct GroundTruth {
  std::string sequence;
  std::string object_name;
  std::string object_mesh_file;  // relative to the sequence folder, may be empty
  std::string hand_model_file;   // relative, may be empty
  double object_mass_kg = 0.2;
  double friction_mu = 0.7;
  Eigen::Vector3d gravity = Eigen::Vector3d(0, 9.81, 0);
  std::vector<GroundTruthFrame> frames;
};

nlohmann::json groundTruthToJson(const GroundTruth& truth);
GroundTruth groundTruthFromJson(const nlohmann::json& json, const std::string& source);
void writeGroundTruth(const GroundTruth& truth, const std::filesystem::path& path);
GroundTruth readGroundTruth(const std::filesystem::path& path);

}  // namespace hoi
