#include "io/ground_truth.h"

#include <nlohmann/json.hpp>

#include "base/error.h"
#include "base/json_io.h"
#include "physics/physics_options.h"

namespace hoi {
namespace {
nlohmann::json vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }
Eigen::Vector3d vec3(const nlohmann::json& j, const std::string& where) {
  if (!j.is_array() || j.size() != 3 || !j[0].is_number() || !j[1].is_number() || !j[2].is_number())
    throw InputError(where, "must be 3 numbers");
  return {j[0].get<double>(), j[1].get<double>(), j[2].get<double>()};
}
}  // namespace

nlohmann::json groundTruthToJson(const GroundTruth& t) {
  nlohmann::json j;
  j["format"] = kGroundTruthFormatTag;
  j["sequence"] = t.sequence;
  j["fingertips"] = fingerNames();
  j["object"] = {{"name", t.object_name}, {"mesh", t.object_mesh_file}, {"mass_kg", t.object_mass_kg}};
  j["hand_model"] = t.hand_model_file;
  j["friction_mu"] = t.friction_mu;
  j["gravity_m_s2"] = vec(t.gravity);
  if (!t.simulator.empty()) j["simulator"] = t.simulator;
  if (!t.camera.empty()) j["camera"] = t.camera;
  if (!t.true_hand_file.empty()) j["true_hand_model"] = t.true_hand_file;
  if (t.tip_point != "sphere centre") j["tip_point"] = t.tip_point;
  if (t.object_centre_of_mass_m) j["object"]["centre_of_mass_m"] = vec(*t.object_centre_of_mass_m);
  if (t.object_inertia_kg_m2)
    for (int r = 0; r < 3; ++r) j["object"]["inertia_kg_m2"].push_back(vec(t.object_inertia_kg_m2->row(r).transpose()));
  nlohmann::json frames = nlohmann::json::array();
  for (const auto& f : t.frames) {
    nlohmann::json jf;
    jf["index"] = f.index;
    if (f.has_theta) jf["theta"] = std::vector<double>(f.theta.data(), f.theta.data() + kHandDofCount);
    for (int i = 0; i < kFingerCount; ++i) {
      jf["tips_m"].push_back(vec(f.tips_m[i]));
      jf["tips_px"].push_back({f.tips_px[i].x(), f.tips_px[i].y()});
      jf["tips_visible"].push_back(f.tips_visible[i]);
      const auto& c = f.contacts[i];
      jf["contacts"].push_back({{"finger", fingerNames()[i]}, {"in_contact", c.in_contact}, {"loaded", c.loaded},
                                {"point_m", vec(c.point)}, {"normal", vec(c.normal)}, {"force_n", vec(c.force)}});
    }
    jf["object_pose"] = matrixToJson(f.object_pose);
    jf["held"] = f.held;
    if (f.object_on_support) jf["object_on_support"] = true;
    jf["object_linear_acceleration_m_s2"] = vec(f.object_linear_acceleration);
    jf["object_angular_velocity_rad_s"] = vec(f.object_angular_velocity);
    jf["object_angular_acceleration_rad_s2"] = vec(f.object_angular_acceleration);
    frames.push_back(jf);
  }
  j["frames"] = frames;
  return j;
}

namespace {
GroundTruth parseGroundTruth(const nlohmann::json& j, const std::string& source) {
  GroundTruth t;
  if (requireString(j, "format", source) != kGroundTruthFormatTag)
    throw InputError(source + ": format", std::string("expected \"") + kGroundTruthFormatTag + "\"");
  if (!j.is_object()) throw InputError(source, "must contain a JSON object");
  t.sequence = optionalString(j, "sequence", "", source);
  if (j.contains("object")) {
    const std::string object = source + ": object";
    t.object_name = optionalString(j["object"], "name", "", object);
    t.object_mesh_file = optionalString(j["object"], "mesh", "", object);
    t.object_mass_kg = optionalNumber(j["object"], "mass_kg", kPaperObjectMassKg, object);
    if (t.object_mass_kg < kMinObjectMassKg || t.object_mass_kg > kMaxObjectMassKg)
      throw InputError(object + ".mass_kg", "is " + formatNumber(t.object_mass_kg) + " kg",
                       "give the object's mass in kilograms, from " + formatNumber(kMinObjectMassKg) + " to " +
                           formatNumber(kMaxObjectMassKg));
  }
  t.hand_model_file = optionalString(j, "hand_model", "", source);
  t.friction_mu = optionalNumber(j, "friction_mu", kPaperFrictionMu, source);
  if (t.friction_mu < 0.0 || t.friction_mu > kMaxFrictionMu)
    throw InputError(source + ": friction_mu", "is " + formatNumber(t.friction_mu),
                     "give the friction coefficient, from 0 to " + formatNumber(kMaxFrictionMu));
  if (j.contains("gravity_m_s2")) {
    t.gravity = vec3(j["gravity_m_s2"], source + ": gravity_m_s2");
    if (!t.gravity.allFinite() || t.gravity.norm() > kMaxGravityMS2)
      throw InputError(source + ": gravity_m_s2", "has a magnitude of " + formatNumber(t.gravity.norm()) + " m/s^2",
                       "give gravity in m/s^2 in the camera frame, at most " + formatNumber(kMaxGravityMS2) +
                           " (the Earth's is 9.81)");
  }
  t.simulator = optionalString(j, "simulator", "", source);
  t.camera = optionalString(j, "camera", "", source);
  t.true_hand_file = optionalString(j, "true_hand_model", "", source);
  t.tip_point = optionalString(j, "tip_point", "sphere centre", source);
  if (t.tip_point != "sphere centre" && t.tip_point != "distal surface")
    throw InputError(source + ": tip_point", "is \"" + t.tip_point + "\"", "use \"sphere centre\" or \"distal surface\"");
  if (j.contains("object") && j["object"].contains("centre_of_mass_m"))
    t.object_centre_of_mass_m = vec3(j["object"]["centre_of_mass_m"], source + ": object.centre_of_mass_m");
  if (j.contains("object") && j["object"].contains("inertia_kg_m2")) {
    const auto& rows = j["object"]["inertia_kg_m2"];
    const std::string where = source + ": object.inertia_kg_m2";
    if (!rows.is_array() || rows.size() != 3) throw InputError(where, "must be a 3x3 list of rows");
    Eigen::Matrix3d inertia;
    for (int r = 0; r < 3; ++r) inertia.row(r) = vec3(rows[r], where).transpose();
    t.object_inertia_kg_m2 = inertia;
  }
  const auto& frames = requireField(j, "frames", source);
  if (!frames.is_array()) throw InputError(source + ": frames", "must be a list");
  int previous = -1;
  for (size_t k = 0; k < frames.size(); ++k) {
    const auto& jf = frames[k];
    const std::string where = source + ": frames[" + std::to_string(k) + "]";
    GroundTruthFrame f;
    f.index = requireInt(jf, "index", where);
    if (f.index <= previous) throw InputError(where + ".index", "indices must increase");
    previous = f.index;
    if (jf.contains("theta")) {
      const auto theta = jf["theta"].get<std::vector<double>>();
      if (theta.size() != kHandDofCount) throw InputError(where + ".theta", "must have 28 values");
      f.theta = Eigen::Map<const HandPose>(theta.data());
      f.has_theta = true;
    }
    const auto& tips = requireField(jf, "tips_m", where);
    const auto& px = requireField(jf, "tips_px", where);
    if (tips.size() != kFingerCount || px.size() != kFingerCount) throw InputError(where, "needs 5 fingertips");
    for (int i = 0; i < kFingerCount; ++i) {
      f.tips_m[i] = vec3(tips[i], where + ".tips_m");
      f.tips_px[i] = Eigen::Vector2d(px[i].at(0).get<double>(), px[i].at(1).get<double>());
      f.tips_visible[i] = jf.contains("tips_visible") ? jf["tips_visible"].at(i).get<bool>() : true;
      if (jf.contains("contacts")) {
        const auto& c = jf["contacts"].at(i);
        f.contacts[i].in_contact = optionalBool(c, "in_contact", false, where + ".contacts");
        f.contacts[i].loaded = optionalBool(c, "loaded", false, where + ".contacts");
        f.contacts[i].point = vec3(c.at("point_m"), where + ".contacts.point_m");
        f.contacts[i].normal = vec3(c.at("normal"), where + ".contacts.normal");
        f.contacts[i].force = vec3(c.at("force_n"), where + ".contacts.force_n");
      }
    }
    f.object_pose = matrixFromJson(requireField(jf, "object_pose", where), where + ".object_pose");
    f.held = optionalBool(jf, "held", false, where);
    f.held_known = jf.contains("held");
    f.contacts_known = jf.contains("contacts");
    f.object_on_support = optionalBool(jf, "object_on_support", false, where);
    if (jf.contains("object_linear_acceleration_m_s2"))
      f.object_linear_acceleration = vec3(jf["object_linear_acceleration_m_s2"], where);
    if (jf.contains("object_angular_velocity_rad_s"))
      f.object_angular_velocity = vec3(jf["object_angular_velocity_rad_s"], where);
    if (jf.contains("object_angular_acceleration_rad_s2"))
      f.object_angular_acceleration = vec3(jf["object_angular_acceleration_rad_s2"], where);
    t.frames.push_back(f);
  }
  return t;
}
}  // namespace

GroundTruth groundTruthFromJson(const nlohmann::json& j, const std::string& source) {
  return parseJsonReporting(source, [&] { return parseGroundTruth(j, source); });
}

void writeGroundTruth(const GroundTruth& truth, const std::filesystem::path& path) {
  writeJsonFileAtomically(path, groundTruthToJson(truth));
}

GroundTruth readGroundTruth(const std::filesystem::path& path) {
  // readJsonFile names the file on a parse error, groundTruthFromJson on a field of the wrong shape.
  return groundTruthFromJson(readJsonFile(path), path.string());
}

}  // namespace hoi
