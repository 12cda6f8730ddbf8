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
                          bool tracker, int expected_frames, std::optional<HandModel> hand) {
  if (thread_) return false;
  cancel_ = false;
  done_ = 0;
  total_ = expected_frames;
  outcome_ = Outcome();
  outcome_.hand = std::move(hand);
  thread_ = std::make_unique<std::thread>([this, folder, options, mode, tracker] {
    try {
      const auto progress = [this](int done, int total) { done_ = done, total_ = total; };
      if (tracker) {
        TrackerInputs inputs = loadTrackerInputs(folder);  // its own reader: nothing shared
        if (outcome_.hand) {
          *inputs.hand = *outcome_.hand;
          inputs.default_hand = false;
        }
        calibrateDefaultHand(inputs, options);  // as hoi run: the default hand fitted to the first frames
        outcome_.hand = *inputs.hand;
        outcome_.frames = runTracker(inputs, options, mode, 0, {progress, &cancel_}, &outcome_.object_model);
      } else {
        PerturbedGtInputs inputs = loadPerturbedGtInputs(folder);
        outcome_.frames = runPerturbedGroundTruth(inputs, options, mode, 0, {progress, &cancel_});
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
