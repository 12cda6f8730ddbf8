#include "eval/fingertip_labels.h"

#include <cmath>
#include <nlohmann/json.hpp>
#include <set>

#include "base/error.h"
#include "base/json_io.h"
#include "io/sequence_info.h"
#include "io/ground_truth.h"

namespace hoi {

std::string labelPlacementName(LabelPlacement placement) {
  switch (placement) {
    case LabelPlacement::kByHand: return "hand";
    case LabelPlacement::kCopied: return "copied";
    case LabelPlacement::kInterpolated: return "interpolated";
  }
  return "hand";
}

namespace {

LabelPlacement parsePlacement(const std::string& name, const std::string& field) {
  if (name == "hand") return LabelPlacement::kByHand;
  if (name == "copied") return LabelPlacement::kCopied;
  if (name == "interpolated") return LabelPlacement::kInterpolated;
  throw InputError(field, "unknown placement \"" + name + "\"", "use hand, copied or interpolated");
}

std::string tipField(const std::string& source, int frame, int tip) {
  return source + ": frame " + std::to_string(frame) + " " + fingerNames()[tip];
}

}  // namespace

int fingertipIndexOf(const std::string& name) {
  for (int t = 0; t < kFingerCount; ++t)
    if (name == fingerNames()[t]) return t;
  return -1;
}

const FrameLabels* FingertipLabels::frame(int index) const {
  const auto it = frames.find(index);
  return it == frames.end() ? nullptr : &it->second;
}

int FingertipLabels::labelledTipCount(int index) const {
  const FrameLabels* f = frame(index);
  int n = 0;
  if (f)
    for (const auto& tip : *f) n += tip.labelled();
  return n;
}

void FingertipLabels::dropEmptyFrames() {
  for (auto it = frames.begin(); it != frames.end();) {
    bool any = false;
    for (const auto& tip : it->second) any = any || tip.labelled();
    it = any ? std::next(it) : frames.erase(it);
  }
}

void FingertipLabels::validate(const std::string& source) const {
  if (image_width <= 0 || image_height <= 0)
    throw InputError(source + ": image_size", "must be two positive integers (the colour image width and height)");
  for (const auto& [index, tips] : frames) {
    if (index < 0) throw InputError(source + ": frame " + std::to_string(index), "frame indices start at 0");
    for (int t = 0; t < kFingerCount; ++t) {
      const FingertipLabel& l = tips[t];
      if (l.visibility < kNotLabelled || l.visibility > kLabelledVisible)
        throw InputError(tipField(source, index, t) + ": v", "must be 0, 1 or 2 (COCO visibility)");
      if (!l.labelled()) continue;
      if (!std::isfinite(l.x) || !std::isfinite(l.y))
        throw InputError(tipField(source, index, t), "x and y must be finite numbers");
      // Integer coordinates are pixel centres: the image covers [-0.5, width - 0.5].
      if (l.x < -0.5 || l.x > image_width - 0.5 || l.y < -0.5 || l.y > image_height - 0.5)
        throw InputError(tipField(source, index, t),
                         "lies outside the " + std::to_string(image_width) + "x" + std::to_string(image_height) +
                             " image (x " + std::to_string(l.x) + ", y " + std::to_string(l.y) + ")",
                         "move it inside the image or delete it");
    }
  }
}

nlohmann::json labelsToJson(const FingertipLabels& labels) {
  nlohmann::json j;
  j["format"] = kLabelsFormatTag;
  j["sequence"] = labels.sequence;
  j["image_size"] = {labels.image_width, labels.image_height};
  if (labels.sequence_frame_count > 0) j["sequence_frames"] = labels.sequence_frame_count;
  j["frames"] = nlohmann::json::array();
  for (const auto& [index, tips] : labels.frames) {
    nlohmann::json jtips = nlohmann::json::object();
    for (int t = 0; t < kFingerCount; ++t) {
      if (!tips[t].labelled()) continue;
      jtips[fingerNames()[t]] = {{"x", tips[t].x},
                                    {"y", tips[t].y},
                                    {"v", tips[t].visibility},
                                    {"placed", labelPlacementName(tips[t].placement)}};
    }
    if (!jtips.empty()) j["frames"].push_back({{"index", index}, {"tips", jtips}});
  }
  return j;
}

namespace {
FingertipLabels parseLabels(const nlohmann::json& j, const std::string& source) {
  if (!j.is_object()) throw InputError(source, "must be a JSON object with format, sequence, image_size, frames");
  const std::string format = requireString(j, "format", source);
  if (format != kLabelsFormatTag)
    throw InputError(source + ": format", "is \"" + format + "\", expected \"" + kLabelsFormatTag + "\"",
                     "is this a fingertip label file? COCO files are read with `hoi labels from-coco`");
  FingertipLabels labels;
  labels.sequence = requireString(j, "sequence", source);
  const nlohmann::json& size = requireField(j, "image_size", source);
  if (!size.is_array() || size.size() != 2 || !size[0].is_number_integer() || !size[1].is_number_integer())
    throw InputError(source + ": image_size", "must be [width, height] in pixels");
  labels.image_width = size[0].get<int>();
  labels.image_height = size[1].get<int>();
  if (j.contains("sequence_frames")) labels.sequence_frame_count = requireInt(j, "sequence_frames", source);
  const nlohmann::json& frames = requireField(j, "frames", source);
  if (!frames.is_array()) throw InputError(source + ": frames", "must be a list of {index, tips}");
  for (const auto& jf : frames) {
    const int index = requireInt(jf, "index", source + ": frames");
    const std::string frame_field = source + ": frame " + std::to_string(index);
    if (labels.frames.count(index))
      throw InputError(frame_field, "appears twice", "merge the two entries into one");
    FrameLabels tips{};
    const nlohmann::json& jtips = requireField(jf, "tips", frame_field);
    if (!jtips.is_object()) throw InputError(frame_field + ": tips", "must map fingertip names to {x, y, v}");
    for (const auto& [name, jl] : jtips.items()) {
      const int t = fingertipIndexOf(name);
      if (t < 0)
        throw InputError(frame_field + ": tips", "unknown fingertip \"" + name + "\"",
                         "use thumb, index, middle, ring or pinky");
      const std::string field = frame_field + " " + name;
      FingertipLabel& l = tips[t];
      l.visibility = requireInt(jl, "v", field);
      if (l.visibility != kNotLabelled) {
        l.x = requireNumber(jl, "x", field);
        l.y = requireNumber(jl, "y", field);
      }
      l.placement = parsePlacement(optionalString(jl, "placed", "hand", field), field + ": placed");
    }
    labels.frames[index] = tips;
  }
  labels.validate(source);
  labels.dropEmptyFrames();
  return labels;
}
}  // namespace

FingertipLabels labelsFromJson(const nlohmann::json& j, const std::string& source) {
  return parseJsonReporting(source, [&] { return parseLabels(j, source); });
}

FingertipLabels readLabels(const std::filesystem::path& path) {
  return labelsFromJson(readJsonFileRejectingDuplicateKeys(path), path.string());
}

void writeLabels(const FingertipLabels& labels, const std::filesystem::path& path) {
  labels.validate(path.string());
  writeJsonFileAtomically(path, labelsToJson(labels));
}

void requireLabelsMatchSequence(const FingertipLabels& labels, const SequenceInfo& info, const std::string& source) {
  if (!labels.sequence.empty() && !info.name.empty() && labels.sequence != info.name)
    throw InputError(source + ": sequence", "labels belong to sequence \"" + labels.sequence + "\", not \"" + info.name + "\"",
                     "open the label file of this sequence");
  if (info.hasColor()) {
    const auto& color = *info.cameras.color;
    if (labels.image_width != color.width || labels.image_height != color.height)
      throw InputError(source + ": image_size",
                       std::to_string(labels.image_width) + "x" + std::to_string(labels.image_height) +
                           " differs from the sequence's colour image " + std::to_string(color.width) + "x" +
                           std::to_string(color.height),
                       "these labels were placed on another sequence");
  }
  if (labels.sequence_frame_count > 0 && info.frame_count > 0 && labels.sequence_frame_count != info.frame_count)
    throw InputError(source + ": sequence_frames",
                     "labels were placed on a sequence of " + std::to_string(labels.sequence_frame_count) +
                         " frames; this one has " + std::to_string(info.frame_count),
                     "these labels belong to another sequence of the same name");
  if (info.frame_count > 0 && !labels.frames.empty() && labels.frames.rbegin()->first >= info.frame_count)
    throw InputError(source + ": frame " + std::to_string(labels.frames.rbegin()->first),
                     "is beyond the sequence's " + std::to_string(info.frame_count) + " frames",
                     "these labels were placed on another sequence");
}

FingertipLabels labelsFromGroundTruth(const GroundTruth& truth, int image_width, int image_height) {
  FingertipLabels labels;
  labels.sequence = truth.sequence;
  labels.image_width = image_width;
  labels.image_height = image_height;
  for (const auto& f : truth.frames) {
    FrameLabels tips{};
    bool any = false;
    for (int t = 0; t < kFingerCount; ++t) {
      const Eigen::Vector2d& px = f.tips_px[t];
      if (px.x() < -0.5 || px.x() > image_width - 0.5 || px.y() < -0.5 || px.y() > image_height - 0.5) continue;
      tips[t] = {px.x(), px.y(), f.tips_visible[t] ? kLabelledVisible : kLabelledOccluded, LabelPlacement::kByHand};
      any = true;
    }
    if (any) labels.frames[f.index] = tips;
  }
  return labels;
}

int interpolateLabels(FingertipLabels& labels, int first, int last) {
  if (first > last) std::swap(first, last);
  const FrameLabels* a = labels.frame(first);
  const FrameLabels* b = labels.frame(last);
  if (!a || !b || last - first < 2) return 0;
  const FrameLabels from = *a, to = *b;
  int written = 0;
  for (int index = first + 1; index < last; ++index) {
    const double s = static_cast<double>(index - first) / (last - first);
    FrameLabels tips = labels.frame(index) ? *labels.frame(index) : FrameLabels{};
    for (int t = 0; t < kFingerCount; ++t) {
      if (!from[t].labelled() || !to[t].labelled()) continue;
      if (tips[t].labelled() && tips[t].placement == LabelPlacement::kByHand) continue;
      tips[t] = {(1 - s) * from[t].x + s * to[t].x, (1 - s) * from[t].y + s * to[t].y,
                 std::min(from[t].visibility, to[t].visibility), LabelPlacement::kInterpolated};
      ++written;
    }
    labels.frames[index] = tips;
  }
  labels.dropEmptyFrames();
  return written;
}

}  // namespace hoi
