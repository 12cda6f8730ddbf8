#include "io/sequence_info.h"

#include <cmath>
#include <nlohmann/json.hpp>

#include "geometry/rigid_transform.h"
#include "base/error.h"
#include "base/json_io.h"

namespace hoi {
namespace {

nlohmann::json intrinsicsToJson(const PinholeIntrinsics& k) {
  return {{"width", k.width}, {"height", k.height}, {"fx", k.fx},
          {"fy", k.fy},       {"cx", k.cx},         {"cy", k.cy}};
}

PinholeIntrinsics intrinsicsFromJson(const nlohmann::json& j, const std::string& context) {
  PinholeIntrinsics k;
  k.width = requireInt(j, "width", context);
  k.height = requireInt(j, "height", context);
  k.fx = requireNumber(j, "fx", context);
  k.fy = requireNumber(j, "fy", context);
  k.cx = requireNumber(j, "cx", context);
  k.cy = requireNumber(j, "cy", context);
  return k;
}

}  // namespace

void SequenceInfo::validate(const std::string& source) const {
  const std::string prefix = source.empty() ? std::string() : source + ": ";
  if (!std::isfinite(fps) || fps <= 0.0 || fps > 1000.0)
    throw InputError(prefix + "fps", "must be in (0, 1000], got " + std::to_string(fps));
  if (frame_count < -1)
    throw InputError(prefix + "frame_count", "must be >= 0, got " + std::to_string(frame_count));
  if (!std::isfinite(depth_scale_m) || depth_scale_m <= 0.0 || depth_scale_m > 0.1)
    throw InputError(prefix + "depth.scale_m_per_unit",
                     "must be in (0, 0.1] metres per unit, got " + std::to_string(depth_scale_m));
  try {
    cameras.validate();
  } catch (const InputError& e) {
    throw InputError(prefix + e.where(), e.problem(), e.remedy());
  }
  if (hasColor() && color_extension != "png" && color_extension != "jpg")
    throw InputError(prefix + "color.format", "must be \"png\" or \"jpg\", got \"" +
                                                  color_extension + "\"");
}

nlohmann::json sequenceInfoToJson(const SequenceInfo& info) {
  nlohmann::json j;
  j["format"] = kSequenceFormatTag;
  j["name"] = info.name;
  j["fps"] = info.fps;
  j["frame_count"] = info.frame_count;
  j["depth"] = intrinsicsToJson(info.cameras.depth);
  j["depth"]["scale_m_per_unit"] = info.depth_scale_m;
  if (info.cameras.color) {
    j["color"] = intrinsicsToJson(*info.cameras.color);
    j["color"]["format"] = info.color_extension;
    j["depth_to_color"] = matrixToJson(info.cameras.depth_to_color.matrix());
  }
  return j;
}

namespace {
SequenceInfo parseSequenceInfo(const nlohmann::json& j, const std::string& source) {
  if (!j.is_object()) throw InputError(source, "must contain a JSON object");
  const std::string format = requireString(j, "format", source);
  if (format != kSequenceFormatTag)
    throw InputError(source + ": format", "unknown format tag \"" + format + "\"",
                     std::string("expected \"") + kSequenceFormatTag + "\"");
  SequenceInfo info;
  info.name = j.contains("name") && j["name"].is_string() ? j["name"].get<std::string>() : "";
  info.fps = requireNumber(j, "fps", source);
  info.frame_count = requireInt(j, "frame_count", source);
  const auto& depth = requireField(j, "depth", source);
  info.cameras.depth = intrinsicsFromJson(depth, source + ": depth");
  info.depth_scale_m = requireNumber(depth, "scale_m_per_unit", source + ": depth");
  if (j.contains("color") && !j["color"].is_null()) {
    info.cameras.color = intrinsicsFromJson(j["color"], source + ": color");
    info.color_extension = optionalString(j["color"], "format", "png", source + ": color");
    if (j.contains("depth_to_color")) {
      const Eigen::Matrix4d m = matrixFromJson(j["depth_to_color"], source + ": depth_to_color");
      validateRigid(m, source + ": depth_to_color");
      info.cameras.depth_to_color.matrix() = m;
    }
  }
  info.validate(source);
  return info;
}
}  // namespace

SequenceInfo sequenceInfoFromJson(const nlohmann::json& j, const std::string& source) {
  return parseJsonReporting(source, [&] { return parseSequenceInfo(j, source); });
}

}  // namespace hoi
