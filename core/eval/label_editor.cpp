#include "eval/label_editor.h"

#include <algorithm>

#include "base/error.h"

namespace hoi {

LabelEditor::LabelEditor(FingertipLabels labels, std::filesystem::path autosave_path)
    : labels_(std::move(labels)), autosave_path_(std::move(autosave_path)) {}

void LabelEditor::setAutosavePath(std::filesystem::path path) { autosave_path_ = std::move(path); }

void LabelEditor::requireTip(int tip) const {
  if (tip < 0 || tip >= kFingerCount)
    throw InputError("fingertip " + std::to_string(tip), "must be 0 (thumb) .. 4 (pinky)");
}

std::optional<FrameLabels> LabelEditor::snapshot(int frame) const {
  const FrameLabels* f = labels_.frame(frame);
  return f ? std::optional<FrameLabels>(*f) : std::nullopt;
}

void LabelEditor::restore(const std::vector<std::pair<int, std::optional<FrameLabels>>>& frames) {
  for (const auto& [index, tips] : frames) {
    if (tips)
      labels_.frames[index] = *tips;
    else
      labels_.frames.erase(index);
  }
}

void LabelEditor::commit(const std::vector<int>& touched, FingertipLabels edited) {
  edited.dropEmptyFrames();
  edited.validate("labels");  // throws before anything changes
  Step step;
  for (int index : touched) {
    const FrameLabels* after = edited.frame(index);
    step.before.emplace_back(index, snapshot(index));
    step.after.emplace_back(index, after ? std::optional<FrameLabels>(*after) : std::nullopt);
  }
  bool changed = false;
  for (size_t i = 0; i < step.before.size(); ++i) changed = changed || step.before[i].second != step.after[i].second;
  if (!changed) return;
  labels_ = std::move(edited);
  history_.resize(next_);
  history_.push_back(std::move(step));
  next_ = history_.size();
  autosave();
}

void LabelEditor::place(int frame, int tip, double x, double y) {
  requireTip(tip);
  FingertipLabels edited = labels_;
  FingertipLabel& l = edited.frames[frame][tip];
  const int visibility = l.visibility == kLabelledOccluded ? kLabelledOccluded : kLabelledVisible;
  l = {x, y, visibility, LabelPlacement::kByHand};
  commit({frame}, std::move(edited));
}

template <class Change>
void LabelEditor::editLabelledTip(int frame, int tip, Change&& change) {
  requireTip(tip);
  const FrameLabels* f = labels_.frame(frame);
  if (!f || !(*f)[tip].labelled()) return;  // nothing to edit: no step
  FingertipLabels edited = labels_;
  change(edited.frames[frame][tip]);
  commit({frame}, std::move(edited));
}

void LabelEditor::nudge(int frame, int tip, double dx, double dy) {
  editLabelledTip(frame, tip, [&](FingertipLabel& l) {
    l.x = std::clamp(l.x + dx, -0.5, labels_.image_width - 0.5);
    l.y = std::clamp(l.y + dy, -0.5, labels_.image_height - 0.5);
    l.placement = LabelPlacement::kByHand;
  });
}

void LabelEditor::toggleOccluded(int frame, int tip) {
  editLabelledTip(frame, tip, [](FingertipLabel& l) {
    l.visibility = l.visibility == kLabelledVisible ? kLabelledOccluded : kLabelledVisible;
  });
}

void LabelEditor::remove(int frame, int tip) {
  editLabelledTip(frame, tip, [](FingertipLabel& l) { l = FingertipLabel{}; });
}

bool LabelEditor::copyFrame(int from_frame, int to_frame) {
  const FrameLabels* from = labels_.frame(from_frame);
  if (!from || from_frame == to_frame) return false;
  FingertipLabels edited = labels_;
  FrameLabels copied{};
  for (int t = 0; t < kFingerCount; ++t) {
    if (!(*from)[t].labelled()) continue;
    copied[t] = (*from)[t];
    copied[t].placement = LabelPlacement::kCopied;
  }
  edited.frames[to_frame] = copied;
  commit({to_frame}, std::move(edited));
  return true;
}

int LabelEditor::interpolateAround(int frame) {
  auto isKeyframe = [](const FrameLabels& tips) {
    return std::any_of(tips.begin(), tips.end(),
                       [](const FingertipLabel& l) { return l.labelled() && l.placement == LabelPlacement::kByHand; });
  };
  int before = -1, after = -1;
  for (auto it = labels_.frames.begin(); it != labels_.frames.end(); ++it) {
    if (!isKeyframe(it->second)) continue;
    if (it->first < frame) before = it->first;
    if (it->first > frame) {
      after = it->first;
      break;
    }
  }
  if (before < 0 || after < 0) return 0;
  FingertipLabels edited = labels_;
  const int written = interpolateLabels(edited, before, after);
  if (written == 0) return 0;
  std::vector<int> touched;
  for (int index = before + 1; index < after; ++index) touched.push_back(index);
  commit(touched, std::move(edited));
  return written;
}

bool LabelEditor::undo() {
  if (!canUndo()) return false;
  --next_;
  restore(history_[next_].before);
  autosave();
  return true;
}

bool LabelEditor::redo() {
  if (!canRedo()) return false;
  restore(history_[next_].after);
  ++next_;
  autosave();
  return true;
}

int LabelEditor::nextUnlabelledFrame(int frame, int frame_count) const {
  for (int step = 1; step <= frame_count; ++step) {
    const int index = ((frame + step) % frame_count + frame_count) % frame_count;
    if (labels_.labelledTipCount(index) < kFingerCount) return index;
  }
  return -1;
}

void LabelEditor::save() const {
  if (autosave_path_.empty()) throw InputError("labels", "have no file yet", "choose where to save them");
  writeLabels(labels_, autosave_path_);
}

void LabelEditor::autosave() {
  if (autosave_path_.empty()) return;
  try {
    save();
    autosave_error_.clear();
  } catch (const InputError& e) {
    autosave_error_ = e.what();
  }
}

}  // namespace hoi
