#pragma once
// Editing fingertip labels: every edit goes through one undo/redo stack, and every change (undo and
// redo included) is autosaved atomically when a file is set. Headless, so that the workbench's
// labelling mode and the tests drive the same code.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "eval/fingertip_labels.h"

namespace hoi {

class LabelEditor {
 public:
  // `autosave_path` empty: no autosave.
  explicit LabelEditor(FingertipLabels labels, std::filesystem::path autosave_path = {});

  const FingertipLabels& labels() const { return labels_; }
  const std::filesystem::path& autosavePath() const { return autosave_path_; }
  void setAutosavePath(std::filesystem::path path);

  // Each edit below is one undo step. They throw InputError for a fingertip outside 0..4 or a point
  // outside the image, and leave the labels unchanged then.
  // Places tip `tip` of `frame` at (x, y) by hand; v becomes 2 unless it was 1 (occluded stays).
  void place(int frame, int tip, double x, double y);
  // Moves a labelled point by (dx, dy) pixels, clamped to the image; no-op on an unlabelled tip.
  void nudge(int frame, int tip, double dx, double dy);
  // v 2 <-> 1; no-op on an unlabelled tip.
  void toggleOccluded(int frame, int tip);
  // v = 0.
  void remove(int frame, int tip);
  // Copies every labelled tip of `from_frame` to `to_frame` (marked copied), replacing what was there.
  // Returns false (and changes nothing) when `from_frame` has no labels.
  bool copyFrame(int from_frame, int to_frame);
  // interpolateLabels between the nearest frames before and after `frame` that hold hand-placed
  // labels. Returns the points written (0: no keyframe on one side; nothing changes).
  int interpolateAround(int frame);

  bool canUndo() const { return next_ > 0; }
  bool canRedo() const { return next_ < history_.size(); }
  bool undo();
  bool redo();

  // The first frame after `frame` (wrapping) with fewer than five labelled tips; -1 if none.
  int nextUnlabelledFrame(int frame, int frame_count) const;

  // Writes the labels now (atomically). Throws InputError when the file cannot be written; the
  // labels in memory stay as they are.
  void save() const;
  // Message of the last autosave that failed, empty when the last one succeeded.
  const std::string& autosaveError() const { return autosave_error_; }

 private:
  struct Step {
    // Frame labels before and after; nullopt: the frame had (or has) no labels.
    std::vector<std::pair<int, std::optional<FrameLabels>>> before, after;
  };
  std::optional<FrameLabels> snapshot(int frame) const;
  void restore(const std::vector<std::pair<int, std::optional<FrameLabels>>>& frames);
  // Applies `edited` (the new labels of the frames listed in `touched`) as one step and autosaves.
  void commit(const std::vector<int>& touched, FingertipLabels edited);
  void autosave();
  void requireTip(int tip) const;
  // Applies `change` to a copy of a labelled tip and commits it; no-op on an unlabelled tip.
  template <class Change>
  void editLabelledTip(int frame, int tip, Change&& change);

  FingertipLabels labels_;
  std::filesystem::path autosave_path_;
  std::vector<Step> history_;
  size_t next_ = 0;  // history_[0, next_) is done, [next_, end) can be redone
  std::string autosave_error_;
};

}  // namespace hoi
