#include "pipeline/run_checkpoint.h"

#include <gtest/gtest.h>

#include <fstream>

#include "base/error.h"
#include "base/state_stream.h"
#include "core/test_support.h"
#include "pipeline/tracking_pipeline.h"
#include "synth/scenario_writer.h"

namespace hoi {
namespace {

// The first 24 frames of movebox squeezed into 40: the hand reaches and grasps the box, the tracker
// loses and recovers it (the whole state a checkpoint must hold), the physics runs from frame 12.
const std::filesystem::path& shortMovebox() {
  static test::TempDir dir;
  static const std::filesystem::path folder = [] {
    SynthesisOptions options;
    options.scenario = "movebox";
    options.frame_count = 40;
    options.first_frames = 24;
    synthesizeScenario(options, dir / "movebox");
    return dir / "movebox";
  }();
  return folder;
}

// A frame as results.json holds it, without the timings (they differ from run to run).
nlohmann::json withoutTimings(const FrameResult& frame) {
  nlohmann::json json = frameResultToJson(frame);
  for (auto it = json.begin(); it != json.end();)
    it = it.key().size() > 3 && it.key().substr(it.key().size() - 3) == "_ms" ? json.erase(it) : std::next(it);
  return json;
}

void expectSameFrames(const std::vector<FrameResult>& resumed, const std::vector<FrameResult>& whole, int from) {
  ASSERT_EQ(resumed.size(), whole.size()) << "resumed from " << from;
  for (size_t i = 0; i < whole.size(); ++i)
    ASSERT_EQ(withoutTimings(resumed[i]), withoutTimings(whole[i])) << "frame " << i << " resumed from " << from;
}

// The checkpoints a run leaves every `every` frames.
struct Recorded {
  std::vector<FrameResult> frames;
  std::vector<RunCheckpoint> checkpoints;
};
template <class Run>
Recorded recordRun(int every, Run run) {
  Recorded recorded;
  RunControl control;
  control.checkpoint_every_frames = every;
  control.checkpoint = [&](const std::vector<FrameResult>& frames, const std::string& state) {
    recorded.checkpoints.push_back({frames, state});
  };
  recorded.frames = run(control);
  return recorded;
}

// The tracker resumed from a checkpoint while it fuses and from one after the model is complete
// (the physics running on the distance grid) gives the uninterrupted run's frames exactly.
TEST(RunCheckpoint, TheTrackerResumedGivesTheUninterruptedRun) {
  PipelineOptions options;
  options.tracker.completion.complete_at_frame = 10;
  auto run = [&](const RunControl& control) {
    TrackerInputs inputs = loadTrackerInputs(shortMovebox());
    return runTracker(inputs, options, RefinementMode::kFull, 24, control);
  };
  const Recorded whole = recordRun(6, run);
  ASSERT_EQ(whole.frames.size(), 24u);
  ASSERT_EQ(whole.checkpoints.size(), 3u);  // after frames 6, 12 and 18
  EXPECT_TRUE(whole.frames[14].physics_active);
  for (size_t k : {0u, 1u}) {
    RunControl control;
    control.resume = &whole.checkpoints[k];
    expectSameFrames(run(control), whole.frames, static_cast<int>(whole.checkpoints[k].frames.size()));
  }
  // A checkpoint of another mode is refused by name.
  RunControl control;
  control.resume = &whole.checkpoints[2];
  TrackerInputs inputs = loadTrackerInputs(shortMovebox());
  try {
    runTracker(inputs, options, RefinementMode::kBaseline, 24, control);
    FAIL() << "a full run's checkpoint resumed a bl run";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("the mode differs"), std::string::npos) << e.what();
  }
}

TEST(RunCheckpoint, PerturbedGroundTruthResumedGivesTheUninterruptedRun) {
  PipelineOptions options;
  auto run = [&](const RunControl& control) {
    PerturbedGtInputs inputs = loadPerturbedGtInputs(shortMovebox());
    return runPerturbedGroundTruth(inputs, options, RefinementMode::kFull, 0, control);
  };
  const Recorded whole = recordRun(8, run);
  ASSERT_EQ(whole.checkpoints.size(), 2u);
  RunControl control;
  control.resume = &whole.checkpoints[1];
  expectSameFrames(run(control), whole.frames, 16);
}

// A cancelled run checkpoints where it stopped, and what it returns is what the checkpoint holds.
TEST(RunCheckpoint, ACancelledRunCheckpointsWhereItStopped) {
  std::atomic<bool> cancel{false};
  PipelineOptions options;
  Recorded recorded;
  RunControl control([&](int done, int) { cancel = done == 7; }, &cancel);
  control.checkpoint = [&](const std::vector<FrameResult>& frames, const std::string& state) {
    recorded.checkpoints.push_back({frames, state});
  };
  PerturbedGtInputs inputs = loadPerturbedGtInputs(shortMovebox());
  const std::vector<FrameResult> done = runPerturbedGroundTruth(inputs, options, RefinementMode::kFull, 0, control);
  ASSERT_EQ(done.size(), 7u);
  ASSERT_EQ(recorded.checkpoints.size(), 1u);
  EXPECT_EQ(recorded.checkpoints[0].frames.size(), 7u);
}

// The files: frames survive the journal's JSON exactly; a kill between the journal and the
// checkpoint leaves extra lines, which are dropped; a cut journal or checkpoint is named.
TEST(RunCheckpoint, FilesRoundTripAndNameWhatIsBroken) {
  PipelineOptions options;
  const Recorded whole = recordRun(10, [&](const RunControl& control) {
    PerturbedGtInputs inputs = loadPerturbedGtInputs(shortMovebox());
    return runPerturbedGroundTruth(inputs, options, RefinementMode::kFull, 0, control);
  });
  ASSERT_EQ(whole.checkpoints.size(), 2u);
  const test::TempDir dir;
  const nlohmann::json header = {{"mode", "full"}};
  {
    RunCheckpointFiles files(dir / "r.json");
    files.discard();
    files.save(header, whole.checkpoints[0].frames, whole.checkpoints[0].state);
    files.save(header, whole.checkpoints[1].frames, whole.checkpoints[1].state);
  }
  // A kill after the journal's append and before the checkpoint's rename: one more line.
  std::ofstream(dir / "r.json.journal", std::ios::app) << frameResultToJson(whole.frames[20]).dump() << "\n";
  RunCheckpointFiles files(dir / "r.json");
  const RunCheckpointFiles::Loaded loaded = files.load(options.optimizer.friction_mu);
  EXPECT_EQ(loaded.header, header);
  EXPECT_EQ(loaded.checkpoint.state, whole.checkpoints[1].state);
  ASSERT_EQ(loaded.checkpoint.frames.size(), 20u);
  for (size_t i = 0; i < 20; ++i) EXPECT_EQ(frameResultToJson(loaded.checkpoint.frames[i]), frameResultToJson(whole.frames[i]));
  // Saving on appends after frame 20, the extra line gone.
  files.save(header, whole.frames, "state");
  EXPECT_EQ(RunCheckpointFiles(dir / "r.json").load(options.optimizer.friction_mu).checkpoint.frames.size(), 24u);

  auto expectError = [&](const std::string& expected) {
    try {
      RunCheckpointFiles(dir / "r.json").load(options.optimizer.friction_mu);
      FAIL() << "loaded a broken checkpoint, expected: " << expected;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
    }
  };
  std::filesystem::resize_file(dir / "r.json.journal", 1000);
  expectError("r.json.journal: is shorter than its checkpoint says");
  std::filesystem::resize_file(dir / "r.json.checkpoint", 30);
  expectError("r.json.checkpoint: is truncated or corrupt");
  files.discard();
  expectError("there is no interrupted run to resume");
}

TEST(StateStream, RoundTripsAndRefusesWhatDoesNotAddUp) {
  StateWriter out;
  const Eigen::Isometry3d pose = Eigen::Translation3d(0.1, -0.2, 0.5) * Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ());
  out.write(std::string("tag"));
  out.write(pose);
  out.write(std::optional<double>(2.5));
  out.write(std::vector<float>{1.0f, -2.0f});
  out.write(true);
  StateReader in(out.bytes(), "state.bin");
  Eigen::Isometry3d read_pose;
  std::optional<double> value;
  std::vector<float> floats;
  bool flag = false;
  in.expect(std::string("tag"), "the tag");
  in.read(read_pose);
  in.read(value);
  in.read(floats);
  in.read(flag);
  EXPECT_TRUE(in.atEnd());
  EXPECT_EQ(read_pose.matrix(), pose.matrix());
  EXPECT_EQ(value, 2.5);
  EXPECT_EQ(floats, (std::vector<float>{1.0f, -2.0f}));
  EXPECT_TRUE(flag);
  // A length beyond the bytes left, a non-rigid pose, a wrong tag.
  StateWriter lying;
  lying.write(static_cast<std::uint64_t>(1) << 40);
  std::vector<float> huge;
  StateReader lying_in(lying.bytes(), "state.bin");
  EXPECT_THROW(lying_in.read(huge), InputError);
  StateWriter sheared;
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m(0, 1) = 0.5;
  sheared.write(m);
  StateReader sheared_in(sheared.bytes(), "state.bin");
  EXPECT_THROW(sheared_in.read(read_pose), InputError);
  StateReader tag_in(out.bytes(), "state.bin");
  EXPECT_THROW(tag_in.expect(std::string("other"), "the tag"), InputError);
}

}  // namespace
}  // namespace hoi
