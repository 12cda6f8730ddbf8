#pragma once
// Description of a recorded RGB-D sequence: the sequence.json of a sequence folder (docs/formats.md).
#include <nlohmann/json_fwd.hpp>
#include <string>

#include "geometry/camera.h"

namespace hoi {

inline constexpr const char* kSequenceFormatTag = "hoi-sequence/1";

struct SequenceInfo {
  std::string name;
  double fps = 30.0;
  int frame_count = 0;  // -1 for a live stream of unknown length
  RgbdCameraRig cameras;
  double depth_scale_m = 0.001;          // metres per raw depth unit
  std::string color_extension = "png";  // "png" or "jpg" when cameras.color is set

  bool hasColor() const { return cameras.color.has_value(); }
  // Throws InputError naming the field (prefixed with `source`, e.g. the file) when invalid.
  void validate(const std::string& source) const;
};

// JSON <-> SequenceInfo. fromJson validates and names `source` and the field on error.
nlohmann::json sequenceInfoToJson(const SequenceInfo& info);
SequenceInfo sequenceInfoFromJson(const nlohmann::json& json, const std::string& source);

}  // namespace hoi
