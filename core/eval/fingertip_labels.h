#pragma once
// Fingertip labels for the pixel-error metric (docs/formats.md "Fingertip labels", annotations/README.md): keyed by
// sequence, frame index and fingertip name; each label has x, y in colour-image pixels (integer
// coordinates at pixel centres, as the camera projection), the COCO visibility v and how it was placed.
#include <array>
#include <filesystem>
#include <map>
#include <nlohmann/json_fwd.hpp>
#include <string>

#include "hand/hand_model.h"

namespace hoi {

struct GroundTruth;
struct SequenceInfo;

inline constexpr const char* kLabelsFormatTag = "hoi-labels/1";

// COCO visibility: 0 not labelled, 1 labelled but occluded, 2 labelled and visible.
inline constexpr int kNotLabelled = 0;
inline constexpr int kLabelledOccluded = 1;
inline constexpr int kLabelledVisible = 2;

enum class LabelPlacement { kByHand, kCopied, kInterpolated };
// "hand", "copied", "interpolated"
std::string labelPlacementName(LabelPlacement placement);

struct FingertipLabel {
  double x = 0.0;
  double y = 0.0;
  int visibility = kNotLabelled;
  LabelPlacement placement = LabelPlacement::kByHand;
  bool labelled() const { return visibility > kNotLabelled; }
  bool operator==(const FingertipLabel& o) const {
    return x == o.x && y == o.y && visibility == o.visibility && placement == o.placement;
  }
};
using FrameLabels = std::array<FingertipLabel, kFingerCount>;  // thumb, index, middle, ring, pinky

// Index of a fingerNames() entry ("thumb" .. "pinky"); -1 for an unknown name.
int fingertipIndexOf(const std::string& name);

struct FingertipLabels {
  std::string sequence;
  int image_width = 0;   // colour image the labels were placed on
  int image_height = 0;
  int sequence_frame_count = 0;  // frames of the sequence labelled (0: unknown); tells same-named sequences apart
  std::map<int, FrameLabels> frames;  // frame index -> labels; a frame without a labelled tip is absent

  // Null when frame `index` has no labels.
  const FrameLabels* frame(int index) const;
  int labelledTipCount(int index) const;
  // Drops frames whose five tips all have v = 0.
  void dropEmptyFrames();
  // Throws InputError naming `source`, the frame and the fingertip: v outside 0..2, NaN, a labelled
  // point outside the image, an image size that is not positive.
  void validate(const std::string& source) const;
};

nlohmann::json labelsToJson(const FingertipLabels& labels);
// Validates; throws InputError naming `source` and the field (unknown fingertip name, a frame index
// twice, bad v, outside the image, wrong format tag).
FingertipLabels labelsFromJson(const nlohmann::json& json, const std::string& source);
// A key twice in one object (e.g. a fingertip twice in a frame) is an error, as is a truncated file.
FingertipLabels readLabels(const std::filesystem::path& path);
// Atomic (temporary file in the same folder, then rename): a crash never leaves a partial file.
void writeLabels(const FingertipLabels& labels, const std::filesystem::path& path);

// Throws InputError naming `source` when the labels belong to another sequence: another name, another
// colour image size, another frame count, or frame indices beyond the sequence's length.
void requireLabelsMatchSequence(const FingertipLabels& labels, const SequenceInfo& info, const std::string& source);

// Labels from a generated sequence's ground truth: every tip labelled, v = 2 where the ground truth
// says it is visible, 1 otherwise.
FingertipLabels labelsFromGroundTruth(const GroundTruth& truth, int image_width, int image_height);

// Fills the frames strictly between labelled keyframes `first` and `last` by linear interpolation per
// tip where both keyframes label it; existing hand-placed labels in between are kept. Interpolated
// points are marked kInterpolated; v is the smaller of the two keyframes'. Returns the points written.
int interpolateLabels(FingertipLabels& labels, int first, int last);

}  // namespace hoi
