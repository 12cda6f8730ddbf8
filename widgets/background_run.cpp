#include "widgets/background_run.h"

#include "pipeline/sequence_run.h"

namespace hoi {

BackgroundRun::~BackgroundRun() {
  if (thread_) {
    cancel_ = true;
    thread_->join();
  }
}

bool BackgroundRun::start(const std::filesystem::path& folder, const PipelineOptions& options, RefinementMode mode,
                          bool tracker, int expected_frames, std::optional<HandModel> hand,
                          const RunCheckpoint* resume) {
  if (thread_) return false;
  cancel_ = false;
  done_ = 0;
  total_ = expected_frames;
  outcome_ = Outcome();
  outcome_.hand = std::move(hand);
  resume_.reset();
  if (resume) resume_ = *resume;
  thread_ = std::make_unique<std::thread>([this, folder, options, mode, tracker] {
    try {
      RunControl control([this](int done, int total) { done_ = done, total_ = total; }, &cancel_);
      control.resume = resume_ ? &*resume_ : nullptr;
      control.checkpoint = [this](const std::vector<FrameResult>& frames, const std::string& state) {
        outcome_.checkpoint = RunCheckpoint{frames, state};  // only when cancelled: checkpoint_every_frames is 0
      };
      if (tracker) {
        TrackerInputs inputs = loadTrackerInputs(folder);  // its own reader: nothing shared
        if (outcome_.hand) {
          *inputs.hand = *outcome_.hand;
          inputs.default_hand = false;
        }
        if (!resume_) calibrateDefaultHand(inputs, options);  // as hoi run: the default hand fitted to the first frames
        outcome_.hand = *inputs.hand;
        TrackerObjectModel object;
        outcome_.frames = runTracker(inputs, options, mode, 0, control, &object);
        outcome_.object_model = std::move(object.fused);
        outcome_.canonical_surface = std::move(object.canonical_surface);
      } else {
        PerturbedGtInputs inputs = loadPerturbedGtInputs(folder);
        outcome_.frames = runPerturbedGroundTruth(inputs, options, mode, 0, control);
      }
    } catch (const std::exception& e) {
      outcome_.error = e.what();
    }
    done_ = -1;  // finished
  });
  return true;
}

BackgroundRun::Outcome BackgroundRun::take() {
  if (!thread_) return Outcome();
  thread_->join();
  thread_.reset();
  outcome_.completed = !cancel_ && outcome_.error.empty() && static_cast<int>(outcome_.frames.size()) == total_.load();
  Outcome out = std::move(outcome_);
  outcome_ = Outcome();
  return out;
}

}  // namespace hoi
