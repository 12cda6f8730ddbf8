#pragma once
// results.json (docs/formats.md): one run of one mode over a sequence.
#include <filesystem>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>
#include <vector>

#include "object/object_shape.h"
#include "physics/physics_options.h"
#include "pipeline/frame_result.h"

namespace hoi {

inline constexpr const char* kResultsFormatTag = "hoi-results/1";

struct RunResults {
  std::string sequence;
  std::string mode;
  std::string kinematics;
  nlohmann::json* parameters = nullptr;  // not owned; written when set
  std::vector<FrameResult> frames;
};

nlohmann::json frameResultToJson(const FrameResult& frame);
// Writes atomically. `parameters` is the registry's JSON. object_model: the object surface the
// physics used when it is not the sequence's own (the tracker's fused model, a PLY), as a path
// relative to the results file's folder (or absolute); empty: none. object_model_distance: how the
// physics queried it (exactly for a known, closed model; the fused model's nearest vertex; or the
// distance grid sampled from it, with its spacing and margin).
// hand (may be null): the hand model the run tracked with (a calibrated one, say), written whole as
// "hand_model" so that the workbench draws and re-solves the run with it. object_canonical_model
// (object.nonrigid): the fused surface before the deformation, a PLY named as object_model, which
// each frame's "object_deformation" warps; empty: none.
void writeResults(const std::filesystem::path& path, const std::string& sequence, const std::string& mode,
                  const std::string& kinematics, const nlohmann::json& parameters, const std::vector<FrameResult>& frames,
                  const std::string& object_model = {},
                  const DistanceQuery& object_model_distance = {DistanceQuery::kNearestVertex},
                  const HandModel* hand = nullptr, const std::string& object_canonical_model = {});

// What evaluation needs from a results file.
struct ResultFrameSummary {
  int index = 0;
  std::array<Eigen::Vector3d, kFingerCount> tips_m;
  std::array<Eigen::Vector2d, kFingerCount> tips_px;
  std::array<double, kFingerCount> final_distance_m{};
  std::optional<bool> object_carried;  // absent in files of older versions
  // For the metrics beyond the tips (eval/physical_metrics): the refined pose, W^t, and what the
  // contacts left unexplained of the object's motion (Eqs. 6-8) where the physics ran.
  HandPose theta = HandPose::Zero();
  Eigen::Isometry3d object_pose = Eigen::Isometry3d::Identity();
  bool physics_active = false;
  Eigen::Vector3d residual_force_n = Eigen::Vector3d::Zero();
  Eigen::Vector3d residual_torque_nm = Eigen::Vector3d::Zero();
};
struct ResultSummary {
  std::string sequence, mode, kinematics;
  std::optional<HandModel> hand_model;  // the hand the run tracked with, where the file holds it
  std::vector<ResultFrameSummary> frames;
  double median_physics_ms = 0.0;
};
// Throws InputError naming the file and field.
ResultSummary readResults(const std::filesystem::path& path);

// Everything a results file holds, for the workbench: the frames as the pipeline produced them
// (frameResultToJson read back; cone bases are rebuilt from the normals and the run's mu).
struct LoadedResults {
  std::string sequence, mode, kinematics;
  std::string parameters_json;  // the registry's JSON of the run ("{}" when absent)
  double friction_mu = kPaperFrictionMu;  // optimizer.friction_mu of the run
  double max_candidate_distance_m = 0.05;  // optimizer.max_candidate_distance_m of the run
  bool object_carried_known = true;  // files of older versions lack object_carried
  std::filesystem::path object_model_path;  // the run's own object surface (resolved), empty: the sequence's
  // object.nonrigid: the surface the frames' object_deformation warps (resolved), empty: none
  std::filesystem::path object_canonical_model_path;
  double object_model_spacing_m = 0.3 / 128;  // its mesh spacing (the run's TSDF voxel)
  DistanceQuery object_model_distance{DistanceQuery::kNearestVertex};  // how the run queried it
  std::optional<HandModel> hand_model;  // the hand the run tracked with ("hand_model"; absent in older files)
  std::vector<FrameResult> frames;
};
// Throws InputError naming the file, the frame and the field.
LoadedResults readLoadedResults(const std::filesystem::path& path);
FrameResult frameResultFromJson(const nlohmann::json& json, double friction_mu, const std::string& where);
// The part evaluation needs.
ResultSummary summarizeResults(const LoadedResults& results);
ResultFrameSummary summarizeFrame(const FrameResult& frame, bool object_carried_known = true);

}  // namespace hoi
