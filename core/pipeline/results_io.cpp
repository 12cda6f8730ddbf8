#include "pipeline/results_io.h"

#include <algorithm>
#include <nlohmann/json.hpp>

#include "io/error.h"
#include "io/json_io.h"

namespace hoi {
namespace {
nlohmann::json vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }
Eigen::Vector3d vec3(const nlohmann::json& j, const std::string& where) {
  if (!j.is_array() || j.size() != 3) throw InputError(where, "must be 3 numbers");
  return {j[0].get<double>(), j[1].get<double>(), j[2].get<double>()};
}
}  // namespace

nlohmann::json frameResultToJson(const FrameResult& r) {
  nlohmann::json j;
  j["index"] = r.index;
  j["physics_active"] = r.physics_active;
  j["object_carried"] = r.object_carried;
  j["theta"] = std::vector<double>(r.theta.data(), r.theta.data() + kHandDofCount);
  j["theta_kinematic"] = std::vector<double>(r.theta_kinematic.data(), r.theta_kinematic.data() + kHandDofCount);
  for (int f = 0; f < kFingerCount; ++f) {
    j["tips_m"].push_back(vec(r.tips_m[f]));
    j["tips_px"].push_back({r.tips_px[f].x(), r.tips_px[f].y()});
    const TipResult& t = r.tips[f];
    j["contacts"].push_back({{"finger", fingerNames()[f]},
                             {"candidate_point_m", vec(t.candidate.tip_point)},
                             {"surface_point_m", vec(t.candidate.surface_point)},
                             {"normal", vec(-t.candidate.push_normal)},
                             {"distance_before_m", t.optimized.distance_before_m},
                             {"distance_after_m", t.optimized.distance_after_m},
                             {"kinematic_distance_m", t.candidate.distance_m},
                             {"final_distance_m", t.final_distance_m},
                             {"force_n", vec(t.optimized.force)},
                             {"normal_force_n", t.optimized.normal_force_n},
                             {"cone_coefficients", {t.optimized.cone_coefficients[0], t.optimized.cone_coefficients[1],
                                                    t.optimized.cone_coefficients[2], t.optimized.cone_coefficients[3]}},
                             {"confidence", t.confidence.confidence},
                             {"supporting_points", t.confidence.supporting_points},
                             {"slide_branch", slideBranchName(t.slide.branch)},
                             {"target_tip_m", vec(t.slide.tip)},
                             {"final_tip_m", vec(t.final_tip)},
                             {"in_contact", t.in_contact}});
  }
  j["object_pose"] = matrixToJson(r.object_pose.matrix());
  j["energies"] = {{"force", r.energies.force}, {"torque", r.energies.torque}, {"regularization", r.energies.regularization},
                   {"tactile", r.energies.tactile}, {"smooth", r.energies.smooth}, {"total", r.energies.total()}};
  j["residual_force_n"] = vec(r.residual_force_n);
  j["residual_torque_nm"] = vec(r.residual_torque_nm);
  j["ik_max_error_m"] = r.ik_max_error_m;
  j["contact_count"] = r.contactCount();
  j["timings_ms"] = {{"kinematic", r.kinematic_ms}, {"physics", r.physics_ms}};
  return j;
}

void writeResults(const std::filesystem::path& path, const std::string& sequence, const std::string& mode,
                  const std::string& kinematics, const nlohmann::json& parameters, const std::vector<FrameResult>& frames) {
  nlohmann::json j;
  j["format"] = kResultsFormatTag;
  j["sequence"] = sequence;
  j["mode"] = mode;
  j["kinematics"] = kinematics;
  j["fingertips"] = fingerNames();
  j["parameters"] = parameters;
  j["frames"] = nlohmann::json::array();
  for (const auto& f : frames) j["frames"].push_back(frameResultToJson(f));
  writeJsonFileAtomically(path, j);
}

ResultSummary readResults(const std::filesystem::path& path) {
  const nlohmann::json j = readJsonFile(path);
  const std::string source = path.string();
  try {
    if (requireString(j, "format", source) != kResultsFormatTag)
      throw InputError(source + ": format", std::string("expected \"") + kResultsFormatTag + "\"");
    ResultSummary s;
    s.sequence = j.value("sequence", std::string());
    s.mode = requireString(j, "mode", source);
    s.kinematics = j.value("kinematics", std::string());
    std::vector<double> timings;
    for (const auto& jf : requireField(j, "frames", source)) {
      ResultFrameSummary f;
      f.index = jf.at("index").get<int>();
      for (int t = 0; t < kFingerCount; ++t) {
        f.tips_m[t] = vec3(jf.at("tips_m").at(t), source + ": frames.tips_m");
        f.tips_px[t] = Eigen::Vector2d(jf.at("tips_px").at(t).at(0).get<double>(), jf.at("tips_px").at(t).at(1).get<double>());
        f.final_distance_m[t] = jf.at("contacts").at(t).at("final_distance_m").get<double>();
      }
      if (jf.contains("object_carried")) f.object_carried = jf["object_carried"].get<bool>();
      if (!f.tips_m[0].allFinite()) throw InputError(source + ": frame " + std::to_string(f.index), "NaN fingertips");
      if (jf.contains("timings_ms")) timings.push_back(jf["timings_ms"].value("physics", 0.0));
      s.frames.push_back(f);
    }
    if (!timings.empty()) {
      std::nth_element(timings.begin(), timings.begin() + timings.size() / 2, timings.end());
      s.median_physics_ms = timings[timings.size() / 2];
    }
    return s;
  } catch (const nlohmann::json::exception& e) {
    throw InputError(source, std::string("malformed results: ") + e.what());
  }
}

}  // namespace hoi
