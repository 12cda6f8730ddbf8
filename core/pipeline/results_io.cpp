#include "pipeline/results_io.h"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "base/error.h"
#include "base/json_io.h"
#include "object/deformation_graph.h"
#include "physics/friction_cone.h"

namespace hoi {
namespace {
nlohmann::json vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }
nlohmann::json coefficients(const Eigen::Vector4d& f) { return {f[0], f[1], f[2], f[3]}; }
// A contact's cone_coefficients, where the file holds all four.
void readCoefficients(const nlohmann::json& contact, Eigen::Vector4d* f) {
  if (contact.contains("cone_coefficients") && contact["cone_coefficients"].size() == 4)
    for (int e = 0; e < 4; ++e) (*f)[e] = contact["cone_coefficients"][e].get<double>();
}
Eigen::Vector3d vec3(const nlohmann::json& j, const std::string& where) {
  if (!j.is_array() || j.size() != 3) throw InputError(where, "must be 3 numbers");
  return {j[0].get<double>(), j[1].get<double>(), j[2].get<double>()};
}
// "object_deformation": the nodes' g and t in whole micrometres and R as a rotation vector in whole
// microradians (integers: a few characters each, where rounded doubles print seventeen digits).
nlohmann::json deformationToJson(const DeformationSnapshot& d) {
  nlohmann::json positions = nlohmann::json::array(), rotations = nlohmann::json::array(),
                 translations = nlohmann::json::array();
  const auto micro = [](const Eigen::Vector3d& v) {
    return nlohmann::json::array({std::llround(1e6 * v.x()), std::llround(1e6 * v.y()), std::llround(1e6 * v.z())});
  };
  for (const DeformationNode& g : d.nodes) {
    const Eigen::AngleAxisd r(g.rotation);
    positions.push_back(micro(g.position));
    rotations.push_back(micro(r.angle() * r.axis()));
    translations.push_back(micro(g.translation));
  }
  return {{"node_spacing_m", d.node_spacing_m},
          {"node_neighbours", d.node_neighbours},
          {"graph_neighbours", d.graph_neighbours},
          {"positions_um", std::move(positions)},
          {"rotations_urad", std::move(rotations)},
          {"translations_um", std::move(translations)}};
}

std::shared_ptr<const DeformationSnapshot> deformationFromJson(const nlohmann::json& j, const std::string& where) {
  if (!j.is_object())
    throw InputError(where, "must be an object with node_spacing_m, node_neighbours, graph_neighbours, positions_um, "
                            "rotations_urad and translations_um");
  auto d = std::make_shared<DeformationSnapshot>();
  d->node_spacing_m = requireNumber(j, "node_spacing_m", where);
  d->node_neighbours = requireInt(j, "node_neighbours", where);
  d->graph_neighbours = requireInt(j, "graph_neighbours", where);
  // Each list holds one [x, y, z] a node, all three of the same length.
  const auto vectors = [&](const char* key, double scale) {
    const auto& list = requireField(j, key, where);
    if (!list.is_array()) throw InputError(where + ": " + key, "must be a list of [x, y, z]");
    std::vector<Eigen::Vector3d> out;
    out.reserve(list.size());
    for (size_t k = 0; k < list.size(); ++k) {
      const auto& v = list[k];
      const std::string at = where + ": " + key + "[" + std::to_string(k) + "]";
      if (!v.is_array() || v.size() != 3) throw InputError(at, "must be 3 numbers");
      Eigen::Vector3d x;
      for (int i = 0; i < 3; ++i) {
        if (!v[i].is_number() || !std::isfinite(v[i].get<double>())) throw InputError(at, "must be 3 finite numbers");
        x[i] = scale * v[i].get<double>();
      }
      out.push_back(x);
    }
    return out;
  };
  const std::vector<Eigen::Vector3d> positions = vectors("positions_um", 1e-6), rotations = vectors("rotations_urad", 1e-6),
                                     translations = vectors("translations_um", 1e-6);
  if (rotations.size() != positions.size() || translations.size() != positions.size())
    throw InputError(where, "holds " + std::to_string(positions.size()) + " positions_um, " + std::to_string(rotations.size()) +
                                " rotations_urad and " + std::to_string(translations.size()) + " translations_um",
                     "give one of each a node");
  d->nodes.resize(positions.size());
  for (size_t k = 0; k < positions.size(); ++k) {
    DeformationNode& g = d->nodes[k];
    g.position = positions[k];
    const Eigen::Vector3d& w = rotations[k];
    if (w.norm() > 1e-12) g.rotation = Eigen::AngleAxisd(w.norm(), w / w.norm()).toRotationMatrix();
    g.translation = translations[k];
  }
  d->blendOptions(where);  // the spacing and the counts in their ranges
  return d;
}
}  // namespace

nlohmann::json frameResultToJson(const FrameResult& r) {
  nlohmann::json j;
  j["index"] = r.index;
  j["physics_active"] = r.physics_active;
  j["object_carried"] = r.object_carried;
  j["object_lost"] = r.object_lost;
  j["hand_lost"] = r.hand_lost;
  j["hand_explained_ratio"] = r.hand_explained_ratio;
  j["hand_unsupported_ratio"] = r.hand_unsupported_ratio;
  j["lost"] = r.lost;
  j["recovered"] = r.recovered;
  j["object_deformation_mm"] = r.object_deformation_mm;
  if (r.object_deformation) j["object_deformation"] = deformationToJson(*r.object_deformation);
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
                             {"cone_coefficients", coefficients(t.optimized.cone_coefficients)},
                             {"confidence", t.confidence.confidence},
                             {"supporting_points", t.confidence.supporting_points},
                             {"slide_branch", slideBranchName(t.slide.branch)},
                             {"target_tip_m", vec(t.slide.tip)},
                             {"final_tip_m", vec(t.final_tip)},
                             {"in_contact", t.in_contact}});
  }
  for (const SupportResult& s : r.supports)
    j["supports"].push_back({{"point_m", vec(s.contact.point_m)},
                             {"normal", vec(-s.contact.push_normal)},
                             {"force_n", vec(s.optimized.force)},
                             {"normal_force_n", s.optimized.normal_force_n},
                             {"cone_coefficients", coefficients(s.optimized.cone_coefficients)}});
  j["object_pose"] = matrixToJson(r.object_pose.matrix());
  j["energies"] = {{"force", r.energies.force}, {"torque", r.energies.torque}, {"regularization", r.energies.regularization},
                   {"tactile", r.energies.tactile}, {"smooth", r.energies.smooth}, {"total", r.energies.total()}};
  if (r.physics_active) {
    j["required_force_n"] = vec(r.required_force_n);
    j["required_torque_nm"] = vec(r.required_torque_nm);
    j["centre_of_mass_m"] = vec(r.centre_of_mass_m);
  }
  j["residual_force_n"] = vec(r.residual_force_n);
  j["residual_torque_nm"] = vec(r.residual_torque_nm);
  j["gravity_direction"] = vec(r.gravity_direction);
  j["ik_max_error_m"] = r.ik_max_error_m;
  j["contact_count"] = r.contactCount();
  j["timings_ms"] = {{"kinematic", r.kinematic_ms}, {"physics", r.physics_ms}};
  return j;
}

void writeResults(const std::filesystem::path& path, const std::string& sequence, const std::string& mode,
                  const std::string& kinematics, const nlohmann::json& parameters, const std::vector<FrameResult>& frames,
                  const std::string& object_model, const DistanceQuery& object_model_distance, const HandModel* hand,
                  const std::string& object_canonical_model) {
  nlohmann::json j;
  j["format"] = kResultsFormatTag;
  j["sequence"] = sequence;
  j["mode"] = mode;
  j["kinematics"] = kinematics;
  j["fingertips"] = fingerNames();
  j["parameters"] = parameters;
  if (!object_model.empty()) {
    j["object_model"] = object_model;
    j["object_model_distance"] = distanceQueryName(object_model_distance.kind);
    if (object_model_distance.kind == DistanceQuery::kGrid) {
      j["object_model_grid_spacing_m"] = object_model_distance.grid_spacing_m;
      j["object_model_grid_margin_m"] = object_model_distance.grid_margin_m;
    }
  }
  if (!object_canonical_model.empty()) j["object_canonical_model"] = object_canonical_model;
  if (hand) j["hand_model"] = hand->toJson();
  j["frames"] = nlohmann::json::array();
  for (const auto& f : frames) j["frames"].push_back(frameResultToJson(f));
  // Deformation graphs (object.nonrigid) are some 500 nodes of 9 numbers a frame: indented, one
  // number a line, they would make the file four times larger.
  const bool deformed = std::any_of(frames.begin(), frames.end(), [](const FrameResult& f) { return f.object_deformation != nullptr; });
  writeJsonFileAtomically(path, j, deformed ? -1 : 2);
}

namespace {

SlideBranch parseSlideBranch(const std::string& name, const std::string& where) {
  for (SlideBranch b : {SlideBranch::kAllowed, SlideBranch::kPrevented, SlideBranch::kSmoothed})
    if (name == slideBranchName(b)) return b;
  throw InputError(where + ": slide_branch", "unknown branch \"" + name + "\"");
}

}  // namespace

FrameResult frameResultFromJson(const nlohmann::json& jf, double friction_mu, const std::string& where_frames) {
  FrameResult r;
  r.index = requireInt(jf, "index", where_frames);
  const std::string where = where_frames + " " + std::to_string(r.index);
  r.physics_active = jf.value("physics_active", false);
  r.object_carried = jf.value("object_carried", false);
  r.object_lost = jf.value("object_lost", false);  // both absent in files of older versions
  r.hand_lost = jf.value("hand_lost", false);
  r.hand_explained_ratio = jf.value("hand_explained_ratio", 1.0);
  r.hand_unsupported_ratio = jf.value("hand_unsupported_ratio", 0.0);
  r.lost = jf.value("lost", false);
  r.recovered = jf.value("recovered", false);
  r.object_deformation_mm = jf.value("object_deformation_mm", 0.0);
  if (!std::isfinite(r.object_deformation_mm) || r.object_deformation_mm < 0.0)
    throw InputError(where + ": object_deformation_mm", "must be a finite length of at least 0 mm");
  if (jf.contains("object_deformation")) r.object_deformation = deformationFromJson(jf["object_deformation"], where + ": object_deformation");
  const auto pose = [&](const char* key, HandPose* theta) {
    const auto& j = requireField(jf, key, where);
    if (!j.is_array() || j.size() != kHandDofCount) throw InputError(where + ": " + key, "must hold 28 numbers");
    for (int k = 0; k < kHandDofCount; ++k) (*theta)[k] = j[k].get<double>();
    if (!theta->allFinite()) throw InputError(where + ": " + key, "holds NaN or infinity");
  };
  pose("theta", &r.theta);
  if (jf.contains("theta_kinematic")) pose("theta_kinematic", &r.theta_kinematic); else r.theta_kinematic = r.theta;
  const auto& tips_m = requireField(jf, "tips_m", where);
  const auto& tips_px = requireField(jf, "tips_px", where);
  const auto& contacts = requireField(jf, "contacts", where);
  if (tips_m.size() != kFingerCount || tips_px.size() != kFingerCount || contacts.size() != kFingerCount)
    throw InputError(where, "tips_m, tips_px and contacts must hold five entries (thumb .. pinky)");
  for (int f = 0; f < kFingerCount; ++f) {
    r.tips_m[f] = vec3(tips_m[f], where + ": tips_m");
    if (!tips_px[f].is_array() || tips_px[f].size() != 2) throw InputError(where + ": tips_px", "must be pairs of numbers");
    r.tips_px[f] = Eigen::Vector2d(tips_px[f][0].get<double>(), tips_px[f][1].get<double>());
    if (!r.tips_m[f].allFinite() || !r.tips_px[f].allFinite()) throw InputError(where, "NaN fingertips");
    const auto& c = contacts[f];
    const std::string cw = where + " " + fingerNames()[f];
    TipResult& t = r.tips[f];
    t.candidate.tip_point = vec3(requireField(c, "candidate_point_m", cw), cw + ": candidate_point_m");
    t.candidate.surface_point = vec3(requireField(c, "surface_point_m", cw), cw + ": surface_point_m");
    t.candidate.push_normal = -vec3(requireField(c, "normal", cw), cw + ": normal");
    t.candidate.distance_m = c.value("kinematic_distance_m", 0.0);
    t.optimized.distance_before_m = c.value("distance_before_m", 0.0);
    t.optimized.distance_after_m = c.value("distance_after_m", 0.0);
    t.optimized.force = c.contains("force_n") ? vec3(c["force_n"], cw + ": force_n") : Eigen::Vector3d::Zero();
    t.optimized.normal_force_n = c.value("normal_force_n", 0.0);
    readCoefficients(c, &t.optimized.cone_coefficients);
    const Eigen::Vector3d outward = -t.candidate.push_normal;
    if (outward.norm() > 0.5) t.optimized.cone = frictionConeBasis(t.candidate.push_normal, friction_mu);
    t.optimized.refined_tip = refinedTipPosition(t.candidate, t.optimized.distance_after_m);
    t.confidence.confidence = c.value("confidence", 0.0);
    t.confidence.supporting_points = c.value("supporting_points", 0);
    t.slide.branch = parseSlideBranch(c.value("slide_branch", std::string("allowed")), cw);
    t.slide.tip = c.contains("target_tip_m") ? vec3(c["target_tip_m"], cw + ": target_tip_m") : t.candidate.tip_point;
    t.final_tip = c.contains("final_tip_m") ? vec3(c["final_tip_m"], cw + ": final_tip_m") : t.candidate.tip_point;
    t.final_distance_m = requireNumber(c, "final_distance_m", cw);
    t.in_contact = c.value("in_contact", false);
  }
  r.object_pose.matrix() = matrixFromJson(requireField(jf, "object_pose", where), where + ": object_pose");
  if (jf.contains("supports")) {
    const auto& supports = jf["supports"];
    if (!supports.is_array() || static_cast<int>(supports.size()) > kMaxSupportContacts)
      throw InputError(where + ": supports", "must be a list of at most " + std::to_string(kMaxSupportContacts) + " contacts");
    for (size_t k = 0; k < supports.size(); ++k) {
      const auto& c = supports[k];
      const std::string sw = where + ": supports[" + std::to_string(k) + "]";
      SupportResult s;
      s.contact.point_m = vec3(requireField(c, "point_m", sw), sw + ": point_m");
      s.contact.push_normal = -vec3(requireField(c, "normal", sw), sw + ": normal");
      if (!s.contact.point_m.allFinite() || !(s.contact.push_normal.norm() > 0.5) || !s.contact.push_normal.allFinite())
        throw InputError(sw, "holds NaN or a zero normal", "re-run the sequence");
      s.optimized.force = vec3(requireField(c, "force_n", sw), sw + ": force_n");
      s.optimized.normal_force_n = requireNumber(c, "normal_force_n", sw);
      readCoefficients(c, &s.optimized.cone_coefficients);
      s.optimized.cone = frictionConeBasis(s.contact.push_normal, friction_mu);
      s.optimized.refined_tip = s.contact.point_m;
      r.supports.push_back(s);
    }
  }
  if (jf.contains("energies")) {
    const auto& e = jf["energies"];
    r.energies = {e.value("force", 0.0), e.value("torque", 0.0), e.value("regularization", 0.0), e.value("tactile", 0.0),
                  e.value("smooth", 0.0)};
  }
  if (jf.contains("required_force_n")) r.required_force_n = vec3(jf["required_force_n"], where + ": required_force_n");
  if (jf.contains("required_torque_nm")) r.required_torque_nm = vec3(jf["required_torque_nm"], where + ": required_torque_nm");
  if (jf.contains("centre_of_mass_m")) r.centre_of_mass_m = vec3(jf["centre_of_mass_m"], where + ": centre_of_mass_m");
  if (jf.contains("residual_force_n")) r.residual_force_n = vec3(jf["residual_force_n"], where + ": residual_force_n");
  if (jf.contains("residual_torque_nm")) r.residual_torque_nm = vec3(jf["residual_torque_nm"], where + ": residual_torque_nm");
  if (jf.contains("gravity_direction")) {  // absent in files of older versions: +y
    const std::string gw = where + ": gravity_direction";
    r.gravity_direction = vec3(jf["gravity_direction"], gw);
    if (!r.gravity_direction.allFinite() || std::abs(r.gravity_direction.norm() - 1.0) > 1e-3)
      throw InputError(gw, "must be a unit vector", "write the direction of gravity in the camera frame");
  }
  r.ik_max_error_m = jf.value("ik_max_error_m", 0.0);
  if (jf.contains("timings_ms")) {
    r.kinematic_ms = jf["timings_ms"].value("kinematic", 0.0);
    r.physics_ms = jf["timings_ms"].value("physics", 0.0);
  }
  return r;
}

LoadedResults readLoadedResults(const std::filesystem::path& path) {
  const nlohmann::json j = readJsonFile(path);
  const std::string source = path.string();
  try {
    if (requireString(j, "format", source) != kResultsFormatTag)
      throw InputError(source + ": format", std::string("expected \"") + kResultsFormatTag + "\"");
    LoadedResults loaded;
    loaded.sequence = j.value("sequence", std::string());
    loaded.mode = requireString(j, "mode", source);
    parseRefinementMode(loaded.mode);  // throws for an unknown mode
    loaded.kinematics = j.value("kinematics", std::string());
    const nlohmann::json parameters = j.value("parameters", nlohmann::json::object());
    loaded.parameters_json = parameters.dump();
    if (parameters.contains("optimizer") && parameters["optimizer"].is_object()) {
      loaded.friction_mu = parameters["optimizer"].value("friction_mu", loaded.friction_mu);
      loaded.max_candidate_distance_m = parameters["optimizer"].value("max_candidate_distance_m", loaded.max_candidate_distance_m);
    }
    if (parameters.contains("tsdf") && parameters["tsdf"].is_object()) {
      const double size = parameters["tsdf"].value("volume_size_m", 0.3), resolution = parameters["tsdf"].value("resolution", 128.0);
      if (size > 0 && resolution > 0) loaded.object_model_spacing_m = size / resolution;
    }
    if (j.contains("object_model")) {
      const std::string model = requireString(j, "object_model", source);
      const std::filesystem::path model_path(model);
      loaded.object_model_path = model_path.is_absolute() ? model_path : path.parent_path() / model_path;
      const std::string distance = j.value("object_model_distance", std::string("nearest_vertex"));  // older files
      if (distance == "exact") {
        loaded.object_model_distance = {DistanceQuery::kExact};
      } else if (distance == "nearest_vertex") {
        loaded.object_model_distance = {DistanceQuery::kNearestVertex};
      } else if (distance == "grid") {
        loaded.object_model_distance.kind = DistanceQuery::kGrid;
        for (auto [field, value] : {std::pair{"object_model_grid_spacing_m", &loaded.object_model_distance.grid_spacing_m},
                                    std::pair{"object_model_grid_margin_m", &loaded.object_model_distance.grid_margin_m}}) {
          *value = requireNumber(j, field, source);
          if (!(*value > 0.0 && *value <= 1.0))
            throw InputError(source + ": " + field, "is " + formatNumber(*value) + " m", "a grid's spacing and margin lie in (0, 1] m");
        }
      } else {
        throw InputError(source + ": object_model_distance", "is \"" + distance + "\"", "use exact, nearest_vertex or grid");
      }
    }
    if (j.contains("object_canonical_model")) {
      const std::filesystem::path canonical(requireString(j, "object_canonical_model", source));
      loaded.object_canonical_model_path = canonical.is_absolute() ? canonical : path.parent_path() / canonical;
    }
    if (j.contains("hand_model")) loaded.hand_model = HandModel::fromJson(j["hand_model"], source + ": hand_model");
    const auto& frames = requireField(j, "frames", source);
    if (!frames.is_array()) throw InputError(source + ": frames", "must be a list");
    loaded.frames.reserve(frames.size());
    loaded.object_carried_known = !frames.empty() && frames[0].contains("object_carried");
    for (const auto& jf : frames) {
      FrameResult r = frameResultFromJson(jf, loaded.friction_mu, source + ": frame");
      r.mode = parseRefinementMode(loaded.mode);
      loaded.frames.push_back(std::move(r));
    }
    return loaded;
  } catch (const nlohmann::json::exception& e) {
    throw InputError(source, std::string("malformed results: ") + e.what());
  }
}

ResultFrameSummary summarizeFrame(const FrameResult& r, bool object_carried_known) {
  ResultFrameSummary f;
  f.index = r.index;
  f.tips_m = r.tips_m;
  f.tips_px = r.tips_px;
  for (int t = 0; t < kFingerCount; ++t) f.final_distance_m[t] = r.tips[t].final_distance_m;
  if (object_carried_known) f.object_carried = r.object_carried;
  f.theta = r.theta;
  f.object_pose = r.object_pose;
  f.physics_active = r.physics_active;
  f.residual_force_n = r.residual_force_n;
  f.residual_torque_nm = r.residual_torque_nm;
  return f;
}

ResultSummary summarizeResults(const LoadedResults& loaded) {
  ResultSummary s;
  s.sequence = loaded.sequence;
  s.mode = loaded.mode;
  s.kinematics = loaded.kinematics;
  s.hand_model = loaded.hand_model;
  std::vector<double> timings;
  for (const FrameResult& r : loaded.frames) {
    timings.push_back(r.physics_ms);
    s.frames.push_back(summarizeFrame(r, loaded.object_carried_known));
  }
  if (!timings.empty()) {
    std::nth_element(timings.begin(), timings.begin() + timings.size() / 2, timings.end());
    s.median_physics_ms = timings[timings.size() / 2];
  }
  return s;
}

ResultSummary readResults(const std::filesystem::path& path) { return summarizeResults(readLoadedResults(path)); }

}  // namespace hoi
