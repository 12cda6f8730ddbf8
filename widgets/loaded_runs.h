#pragma once
// The runs the workbench has loaded, one per mode (results.json of `hoi run`, Apply to the sequence,
// a live capture): each the whole file, the summary the metrics read, the object model its physics
// used, and where each frame index sits. One vector of LoadedRun; no Qt.
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "object/object_shape.h"
#include "pipeline/results_io.h"

namespace hoi {

struct LoadedRun {
  LoadedResults full;      // everything the file holds (contacts, forces, energies, parameters)
  ResultSummary summary;   // what the metrics need (eval/metrics.h)
  std::shared_ptr<const ObjectShape> object_model;  // the run's own model (the tracker's fused surface); null: the sequence's
  // object.nonrigid: the fused surface before the deformation, which each frame's
  // object_deformation warps (null: none; the frames' graphs are still drawn)
  std::shared_ptr<const TriangleMesh> canonical_surface;
  std::map<int, size_t> position_of_frame;          // frame index -> position in full.frames and summary.frames

  LoadedRun(LoadedResults results, std::shared_ptr<const ObjectShape> model);
  const FrameResult* frame(int index) const;
  const ResultFrameSummary* summaryFrame(int index) const;
  // A frame that a live run adds (replacing one of the same index).
  void append(FrameResult result);
};

class LoadedRuns {
 public:
  // Adds a run, replacing the run of the same mode in its place; returns its position. A new mode
  // becomes the inspected one (the most refined mode loaded is shown in 3D).
  size_t set(LoadedResults results, std::shared_ptr<const ObjectShape> object_model = nullptr,
             std::shared_ptr<const TriangleMesh> canonical_surface = nullptr);
  void clear();
  size_t size() const { return runs_.size(); }
  bool empty() const { return runs_.empty(); }
  const LoadedRun& operator[](size_t k) const { return runs_.at(k); }
  LoadedRun& operator[](size_t k) { return runs_.at(k); }
  std::vector<LoadedRun>::const_iterator begin() const { return runs_.begin(); }
  std::vector<LoadedRun>::const_iterator end() const { return runs_.end(); }
  std::optional<size_t> find(const std::string& mode) const;
  // The run the 3D view and the inspector show (-1: none); out of range is ignored (false).
  int inspected() const { return inspected_; }
  bool setInspected(int k);
  const LoadedRun* inspectedRun() const { return inspected_ >= 0 ? &runs_[static_cast<size_t>(inspected_)] : nullptr; }

 private:
  std::vector<LoadedRun> runs_;
  int inspected_ = -1;
};

}  // namespace hoi
