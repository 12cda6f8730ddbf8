#include "eval/coco_keypoints.h"

#include <map>
#include <nlohmann/json.hpp>

#include "base/error.h"
#include "base/json_io.h"
#include "io/sequence_folder.h"
#include "io/sequence_info.h"

namespace hoi {

namespace {

constexpr double kCocoPixelOffset = 0.5;  // COCO pixel corners at integers, hoi pixel centres
constexpr int kHandCategoryId = 1;

std::string colorFileName(int index, const std::string& extension) {
  return "color/" + frameFileName(index, extension);
}

// Frame index of a COCO image: "frame_index", else the digits of the file name's stem, else the id.
int frameIndexOfImage(const nlohmann::json& image, const std::string& field) {
  if (image.contains("frame_index")) return requireInt(image, "frame_index", field);
  if (image.contains("file_name") && image["file_name"].is_string()) {
    const std::string stem = std::filesystem::path(image["file_name"].get<std::string>()).stem().string();
    if (!stem.empty() && stem.find_first_not_of("0123456789") == std::string::npos) return std::stoi(stem);
  }
  return requireInt(image, "id", field);
}

}  // namespace

nlohmann::json labelsToCoco(const FingertipLabels& labels, const std::string& color_extension) {
  nlohmann::json coco;
  coco["info"] = {{"description", "fingertip labels of sequence " + labels.sequence}, {"version", kLabelsFormatTag}};
  nlohmann::json names = nlohmann::json::array();
  for (const std::string& name : fingerNames()) names.push_back(name);
  coco["categories"] = {{{"id", kHandCategoryId}, {"name", "hand"}, {"supercategory", "person"},
                         {"keypoints", names}, {"skeleton", nlohmann::json::array()}}};
  coco["images"] = nlohmann::json::array();
  coco["annotations"] = nlohmann::json::array();
  for (const auto& [index, tips] : labels.frames) {
    coco["images"].push_back({{"id", index},
                              {"frame_index", index},
                              {"file_name", colorFileName(index, color_extension)},
                              {"width", labels.image_width},
                              {"height", labels.image_height}});
    nlohmann::json keypoints = nlohmann::json::array();
    int count = 0;
    double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
    for (const FingertipLabel& l : tips) {
      if (!l.labelled()) {
        keypoints.insert(keypoints.end(), {0, 0, 0});
        continue;
      }
      const double x = l.x + kCocoPixelOffset, y = l.y + kCocoPixelOffset;
      keypoints.insert(keypoints.end(), {x, y, l.visibility});
      ++count;
      x0 = std::min(x0, x), y0 = std::min(y0, y), x1 = std::max(x1, x), y1 = std::max(y1, y);
    }
    coco["annotations"].push_back({{"id", index + 1},
                                   {"image_id", index},
                                   {"category_id", kHandCategoryId},
                                   {"keypoints", keypoints},
                                   {"num_keypoints", count},
                                   {"bbox", {x0, y0, x1 - x0, y1 - y0}},
                                   {"area", (x1 - x0) * (y1 - y0)},
                                   {"iscrowd", 0}});
  }
  return coco;
}

namespace {
FingertipLabels parseCoco(const nlohmann::json& coco, const std::string& source, const SequenceInfo& info) {
  if (!coco.is_object()) throw InputError(source, "must be a COCO JSON object with images, annotations, categories");
  FingertipLabels labels;
  labels.sequence = info.name;
  labels.sequence_frame_count = std::max(0, info.frame_count);
  if (!info.hasColor())
    throw InputError(info.name, "has no colour stream", "fingertip labels are placed on colour images");
  labels.image_width = info.cameras.color->width;
  labels.image_height = info.cameras.color->height;

  // Category id -> position of each fingertip in its keypoint list.
  std::map<int, std::array<int, kFingerCount>> slots_of_category;
  for (const auto& category : requireField(coco, "categories", source)) {
    const int id = requireInt(category, "id", source + ": categories");
    std::array<int, kFingerCount> slots;
    slots.fill(-1);
    const auto& names = requireField(category, "keypoints", source + ": category " + std::to_string(id));
    for (size_t k = 0; k < names.size(); ++k) {
      const int t = names[k].is_string() ? fingertipIndexOf(names[k].get<std::string>()) : -1;
      if (t >= 0) slots[t] = static_cast<int>(k);
    }
    for (int t = 0; t < kFingerCount; ++t)
      if (slots[t] < 0)
        throw InputError(source + ": category " + std::to_string(id) + ": keypoints",
                         "has no \"" + fingerNames()[t] + "\"",
                         "name the keypoints thumb, index, middle, ring, pinky");
    slots_of_category[id] = slots;
  }

  std::map<int, int> frame_of_image;
  for (const auto& image : requireField(coco, "images", source)) {
    const int id = requireInt(image, "id", source + ": images");
    const int frame = frameIndexOfImage(image, source + ": image " + std::to_string(id));
    if (frame < 0 || (info.frame_count > 0 && frame >= info.frame_count))
      throw InputError(source + ": image " + std::to_string(id),
                       "is frame " + std::to_string(frame) + ", outside the sequence's " +
                           std::to_string(info.frame_count) + " frames",
                       "import it with the sequence it was labelled on");
    if (image.contains("width") && image.contains("height") &&
        (image["width"] != labels.image_width || image["height"] != labels.image_height))
      throw InputError(source + ": image " + std::to_string(id), "has another size than the sequence's colour image",
                       "import it with the sequence it was labelled on");
    frame_of_image[id] = frame;
  }

  for (const auto& annotation : requireField(coco, "annotations", source)) {
    const std::string field = source + ": annotation " + std::to_string(annotation.value("id", -1));
    const int image_id = requireInt(annotation, "image_id", field);
    const auto image = frame_of_image.find(image_id);
    if (image == frame_of_image.end()) throw InputError(field + ": image_id", "names no image of the file");
    const auto category = slots_of_category.find(requireInt(annotation, "category_id", field));
    if (category == slots_of_category.end()) throw InputError(field + ": category_id", "names no category of the file");
    const int frame = image->second;
    if (labels.frames.count(frame))
      throw InputError(field, "is a second hand annotation of frame " + std::to_string(frame),
                       "keep one annotation per frame");
    const auto& keypoints = requireField(annotation, "keypoints", field);
    FrameLabels tips{};
    for (int t = 0; t < kFingerCount; ++t) {
      const size_t k = static_cast<size_t>(category->second[t]) * 3;
      if (!keypoints.is_array() || keypoints.size() < k + 3 || !keypoints[k].is_number() ||
          !keypoints[k + 1].is_number() || !keypoints[k + 2].is_number_integer())
        throw InputError(field + ": keypoints", "must hold [x, y, v] for every keypoint of the category");
      FingertipLabel& l = tips[t];
      l.visibility = keypoints[k + 2].get<int>();
      if (l.visibility < 0 || l.visibility > 2)
        throw InputError(field + ": keypoints " + fingerNames()[t], "v must be 0, 1 or 2");
      if (l.visibility == 0) continue;
      l.x = keypoints[k].get<double>() - kCocoPixelOffset;
      l.y = keypoints[k + 1].get<double>() - kCocoPixelOffset;
    }
    int labelled_keypoints = 0;  // over the whole list: num_keypoints counts every keypoint with v > 0
    for (size_t k = 2; k < keypoints.size(); k += 3)
      labelled_keypoints += keypoints[k].is_number() && keypoints[k].get<double>() > 0;
    if (annotation.contains("num_keypoints") && annotation["num_keypoints"] != labelled_keypoints)
      throw InputError(field + ": num_keypoints",
                       "is " + annotation["num_keypoints"].dump() + " but " + std::to_string(labelled_keypoints) +
                           " keypoints have v > 0",
                       "num_keypoints counts the keypoints with v > 0");
    labels.frames[frame] = tips;
  }
  labels.validate(source);
  labels.dropEmptyFrames();
  return labels;
}
}  // namespace

FingertipLabels labelsFromCoco(const nlohmann::json& coco, const std::string& source, const SequenceInfo& info) {
  return parseJsonReporting(source, [&] { return parseCoco(coco, source, info); });
}

}  // namespace hoi
