#pragma once
// The workbench's parameters and the re-solve they drive: the one registry over PipelineOptions
// (the paper's defaults; the tuning panel, --set and config files edit it), and the current frame
// solved again with them (resolved) next to what was shown before (ghost). No Qt.
#include <filesystem>
#include <optional>

#include "pipeline/frame_result.h"
#include "pipeline/parameter_registry.h"
#include "pipeline/pipeline_options.h"

namespace hoi {

class Tuning {
 public:
  Tuning() = default;
  Tuning(const Tuning&) = delete;  // the registry binds to options_
  Tuning& operator=(const Tuning&) = delete;

  ParameterRegistry& parameters() { return registry_; }
  const ParameterRegistry& parameters() const { return registry_; }
  const PipelineOptions& options() const { return options_; }
  // Throws InputError for an unknown name or a value out of its range; nothing changes then.
  void set(const std::string& name, double value) { registry_.set(name, value); }
  void resetToDefaults() { registry_.resetToDefaults(); }
  // A parameter file (hoi params --json): all of it or, on an InputError naming the file, nothing.
  void load(const std::filesystem::path& path);
  void save(const std::filesystem::path& path) const;  // atomic; throws InputError

  // The frame solved again; the ghost is what was shown before it: the previous re-solve of the same
  // frame, else `run_frame` (the run's own).
  void setResolved(FrameResult solved, const FrameResult& run_frame);
  // Null unless the re-solve is of frame `index`.
  const FrameResult* resolved(int index) const;
  const FrameResult* ghost(int index) const;
  void forgetResolved();

 private:
  PipelineOptions options_;
  ParameterRegistry registry_ = makeParameterRegistry(options_);
  std::optional<FrameResult> resolved_, ghost_;
};

}  // namespace hoi
