#pragma once
// "Apply to the sequence": one mode run over a whole sequence folder on a worker thread, as `hoi run`
// does it (the depth tracker, or perturbed-gt from the ground truth), with progress and cancel. The
// thread owns its own reader; nothing is shared with the workbench's frames. No Qt: Session polls it.
#include <atomic>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "hand/hand_model.h"
#include "object/object_shape.h"
#include "pipeline/frame_result.h"
#include "pipeline/pipeline_options.h"
#include "pipeline/sequence_run.h"
#include "pipeline/tracking_pipeline.h"

namespace hoi {

class BackgroundRun {
 public:
  BackgroundRun() = default;
  ~BackgroundRun();  // cancels and waits
  BackgroundRun(const BackgroundRun&) = delete;
  BackgroundRun& operator=(const BackgroundRun&) = delete;

  // Starts the run of `mode` on the folder; `tracker` false: perturbed-gt. A tracker run uses `hand`
  // where given (the inspected run's own), else the default hand calibrated on the first frames.
  // False while another run is going. resume (may be null): the checkpoint of a cancelled run of
  // the same folder, options, mode and hand (Outcome::checkpoint), continued as `hoi run --resume`.
  bool start(const std::filesystem::path& folder, const PipelineOptions& options, RefinementMode mode, bool tracker,
             int expected_frames, std::optional<HandModel> hand, const RunCheckpoint* resume = nullptr);
  void cancel() { cancel_ = true; }
  bool running() const { return thread_ != nullptr; }
  bool finished() const { return thread_ && done_.load() < 0; }
  int done() const { return std::max(0, done_.load()); }
  int total() const { return total_.load(); }

  struct Outcome {
    bool completed = false;  // every frame, not cancelled, no error
    std::string error;
    std::vector<FrameResult> frames;
    std::shared_ptr<const ObjectShape> object_model;  // the tracker's fused model
    std::shared_ptr<const TriangleMesh> canonical_surface;  // object.nonrigid: before the deformation
    std::optional<HandModel> hand;                    // the hand it tracked with
    std::optional<RunCheckpoint> checkpoint;          // a cancelled run: where it stopped, to resume
  };
  // Once finished(): joins the thread and hands over what it computed; running() is false after.
  Outcome take();

 private:
  std::unique_ptr<std::thread> thread_;
  std::atomic<bool> cancel_{false};
  std::atomic<int> done_{0}, total_{0};
  Outcome outcome_;
  std::optional<RunCheckpoint> resume_;
};

}  // namespace hoi
