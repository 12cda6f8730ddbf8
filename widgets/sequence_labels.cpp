#include "widgets/sequence_labels.h"

#include <algorithm>

#include "base/error.h"
#include "eval/fingertip_labels.h"

namespace hoi {

SequenceLabels::SequenceLabels() : editor_(std::make_unique<LabelEditor>(FingertipLabels{})) {}

void SequenceLabels::openDefault(const SequenceInfo& info, const std::optional<std::filesystem::path>& folder) {
  FingertipLabels empty;
  empty.sequence = info.name;
  empty.sequence_frame_count = std::max(0, info.frame_count);
  if (info.hasColor()) {
    empty.image_width = info.cameras.color->width;
    empty.image_height = info.cameras.color->height;
  }
  warning_.clear();
  if (!folder) {
    editor_ = std::make_unique<LabelEditor>(empty);
    return;
  }
  const std::filesystem::path path = *folder / "fingertip_labels.json";
  if (!std::filesystem::exists(path)) {
    editor_ = std::make_unique<LabelEditor>(empty, path);
    return;
  }
  try {
    FingertipLabels labels = readLabels(path);
    requireLabelsMatchSequence(labels, info, path.string());
    editor_ = std::make_unique<LabelEditor>(std::move(labels), path);
  } catch (const InputError& e) {
    editor_ = std::make_unique<LabelEditor>(empty);  // no autosave: the bad file stays as it is
    warning_ = std::string(e.what()) + "\nLabels start empty and are not saved until you choose Labels > Save as.";
  }
}

void SequenceLabels::open(const std::filesystem::path& path, const SequenceInfo& info) {
  FingertipLabels labels = readLabels(path);
  requireLabelsMatchSequence(labels, info, path.string());
  editor_ = std::make_unique<LabelEditor>(std::move(labels), path);
  warning_.clear();
}

void SequenceLabels::saveAs(const std::filesystem::path& path) {
  const std::filesystem::path previous = editor_->autosavePath();
  editor_->setAutosavePath(path);
  try {
    editor_->save();
  } catch (const InputError&) {
    editor_->setAutosavePath(previous);
    throw;
  }
  warning_.clear();
}

}  // namespace hoi
