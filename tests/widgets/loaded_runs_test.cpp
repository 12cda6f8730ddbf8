// widgets/loaded_runs.h: one vector of runs, one per mode.
#include <gtest/gtest.h>

#include "widgets/loaded_runs.h"

namespace hoi {
namespace {

LoadedResults runOf(const std::string& mode, std::vector<int> frame_indices) {
  LoadedResults r;
  r.sequence = "seq";
  r.mode = mode;
  for (int index : frame_indices) {
    FrameResult f;
    f.index = index;
    r.frames.push_back(f);
  }
  return r;
}

TEST(LoadedRuns, ARunOfAModeAlreadyLoadedReplacesItInItsPlace) {
  LoadedRuns runs;
  EXPECT_EQ(runs.inspected(), -1);
  EXPECT_EQ(runs.set(runOf("bl", {0, 1, 2})), 0u);
  EXPECT_EQ(runs.set(runOf("full", {0, 1})), 1u);
  EXPECT_EQ(runs.inspected(), 1);  // the new mode is shown
  ASSERT_TRUE(runs.setInspected(0));
  EXPECT_EQ(runs.set(runOf("full", {5})), 1u);
  EXPECT_EQ(runs.size(), 2u);
  EXPECT_EQ(runs.inspected(), 0);  // a replaced mode keeps the inspected one
  EXPECT_EQ(runs[1].full.frames.size(), 1u);
  EXPECT_EQ(runs[1].summary.frames.size(), 1u);
  EXPECT_EQ(*runs.find("bl"), 0u);
  EXPECT_FALSE(runs.find("pgt").has_value());
  EXPECT_FALSE(runs.setInspected(2));
  EXPECT_EQ(runs.inspected(), 0);
  runs.clear();
  EXPECT_TRUE(runs.empty());
  EXPECT_EQ(runs.inspectedRun(), nullptr);
}

TEST(LoadedRuns, FramesAreFoundByTheirIndexAndLiveFramesAppendOrReplace) {
  LoadedRuns runs;
  runs.set(runOf("full", {10, 12}));
  LoadedRun& run = runs[0];
  ASSERT_NE(run.frame(12), nullptr);
  EXPECT_EQ(run.frame(12)->index, 12);
  EXPECT_EQ(run.summaryFrame(12)->index, 12);
  EXPECT_EQ(run.frame(11), nullptr);
  FrameResult late;
  late.index = 13;
  late.physics_active = true;
  run.append(late);
  FrameResult again;
  again.index = 10;
  again.object_carried = true;
  run.append(again);
  EXPECT_EQ(run.full.frames.size(), 3u);
  EXPECT_TRUE(run.frame(13)->physics_active);
  EXPECT_TRUE(run.summaryFrame(13)->physics_active);
  EXPECT_TRUE(run.frame(10)->object_carried);
  EXPECT_EQ(run.summaryFrame(10)->object_carried, std::optional<bool>(true));
}

}  // namespace
}  // namespace hoi
