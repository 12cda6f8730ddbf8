#include "widgets/loaded_runs.h"

namespace hoi {

LoadedRun::LoadedRun(LoadedResults results, std::shared_ptr<const ObjectShape> model)
    : full(std::move(results)), summary(summarizeResults(full)), object_model(std::move(model)) {
  for (size_t k = 0; k < summary.frames.size(); ++k) position_of_frame[summary.frames[k].index] = k;
}

const FrameResult* LoadedRun::frame(int index) const {
  const auto it = position_of_frame.find(index);
  return it == position_of_frame.end() ? nullptr : &full.frames[it->second];
}

const ResultFrameSummary* LoadedRun::summaryFrame(int index) const {
  const auto it = position_of_frame.find(index);
  return it == position_of_frame.end() ? nullptr : &summary.frames[it->second];
}

void LoadedRun::append(FrameResult result) {
  const int index = result.index;
  ResultFrameSummary frame_summary = summarizeFrame(result, full.object_carried_known);
  if (const auto it = position_of_frame.find(index); it != position_of_frame.end()) {
    full.frames[it->second] = std::move(result);
    summary.frames[it->second] = std::move(frame_summary);
    return;
  }
  full.frames.push_back(std::move(result));
  summary.frames.push_back(std::move(frame_summary));
  position_of_frame[index] = full.frames.size() - 1;
}

size_t LoadedRuns::set(LoadedResults results, std::shared_ptr<const ObjectShape> object_model,
                       std::shared_ptr<const TriangleMesh> canonical_surface) {
  LoadedRun run(std::move(results), std::move(object_model));
  run.canonical_surface = std::move(canonical_surface);
  if (const auto k = find(run.summary.mode)) {
    runs_[*k] = std::move(run);
    return *k;
  }
  runs_.push_back(std::move(run));
  inspected_ = static_cast<int>(runs_.size()) - 1;
  return runs_.size() - 1;
}

void LoadedRuns::clear() {
  runs_.clear();
  inspected_ = -1;
}

std::optional<size_t> LoadedRuns::find(const std::string& mode) const {
  for (size_t k = 0; k < runs_.size(); ++k)
    if (runs_[k].summary.mode == mode) return k;
  return std::nullopt;
}

bool LoadedRuns::setInspected(int k) {
  if (k < -1 || k >= static_cast<int>(runs_.size())) return false;
  inspected_ = k;
  return true;
}

}  // namespace hoi
