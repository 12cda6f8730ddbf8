#pragma once
// Fingertip labels <-> COCO keypoints JSON (cocodataset.org "Keypoint Detection" format).
// One image per labelled frame: id = frame index, file_name = color/NNNNNN.png, and a "frame_index"
// field; one annotation per image with the five fingertips as keypoints [x, y, v] (v: 0 not
// labelled, 1 occluded, 2 visible; x = y = 0 when v = 0) and num_keypoints = the count with v > 0.
// COCO puts pixel corners at integer coordinates; hoi puts pixel centres there, so export adds 0.5
// and import subtracts it.
#include <nlohmann/json_fwd.hpp>
#include <string>

#include "eval/fingertip_labels.h"

namespace hoi {

struct SequenceInfo;

// `color_extension`: "png" or "jpg", for the file names.
nlohmann::json labelsToCoco(const FingertipLabels& labels, const std::string& color_extension = "png");

// Keypoints are matched by the names in the category's "keypoints" list (any order, other names are
// ignored); images by "frame_index", else the number in file_name, else the id. Throws InputError
// naming `source` and the field for a frame twice, a missing fingertip name, a bad v, a num_keypoints
// that disagrees with the visibilities, or a point outside the sequence's colour image.
FingertipLabels labelsFromCoco(const nlohmann::json& coco, const std::string& source, const SequenceInfo& info);

}  // namespace hoi
