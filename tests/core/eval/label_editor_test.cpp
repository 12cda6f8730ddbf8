#include "eval/label_editor.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <thread>

#include "core/test_support.h"
#include "base/error.h"

namespace hoi {
namespace {

FingertipLabels emptyLabels() {
  FingertipLabels labels;
  labels.sequence = "edit";
  labels.image_width = 640;
  labels.image_height = 480;
  return labels;
}

TEST(LabelEditor, UndoRedoThroughOneStackAndEveryStepAutosaved) {
  test::TempDir dir;
  const auto path = dir / "labels.json";
  LabelEditor editor(emptyLabels(), path);
  editor.place(5, 0, 100.0, 200.0);
  EXPECT_EQ(readLabels(path).frames.at(5)[0].x, 100.0);
  editor.nudge(5, 0, 10.0, -1.0);
  EXPECT_EQ(readLabels(path).frames.at(5)[0].x, 110.0);
  editor.toggleOccluded(5, 0);
  EXPECT_EQ(readLabels(path).frames.at(5)[0].visibility, kLabelledOccluded);
  editor.place(5, 0, 50.0, 60.0);  // moving keeps "occluded"
  EXPECT_EQ(editor.labels().frames.at(5)[0].visibility, kLabelledOccluded);
  editor.remove(5, 0);
  EXPECT_EQ(readLabels(path).frames.count(5), 0u);

  ASSERT_TRUE(editor.undo());  // the removal
  EXPECT_EQ(readLabels(path).frames.at(5)[0].x, 50.0);
  ASSERT_TRUE(editor.undo());  // the move
  ASSERT_TRUE(editor.undo());  // the toggle
  EXPECT_EQ(readLabels(path).frames.at(5)[0].visibility, kLabelledVisible);
  EXPECT_EQ(readLabels(path).frames.at(5)[0].x, 110.0);
  ASSERT_TRUE(editor.undo());  // the nudge
  ASSERT_TRUE(editor.undo());  // the placement
  EXPECT_FALSE(editor.canUndo());
  EXPECT_TRUE(readLabels(path).frames.empty());
  ASSERT_TRUE(editor.redo());
  EXPECT_EQ(readLabels(path).frames.at(5)[0].x, 100.0);
  editor.place(6, 1, 1.0, 2.0);  // a new edit drops the redo branch
  EXPECT_FALSE(editor.canRedo());
  EXPECT_EQ(readLabels(path).frames.size(), 2u);
}

TEST(LabelEditor, RejectedEditChangesNothing) {
  LabelEditor editor(emptyLabels());
  EXPECT_THROW(editor.place(0, 0, 700.0, 10.0), InputError);  // outside the 640x480 image
  EXPECT_THROW(editor.place(0, 5, 10.0, 10.0), InputError);   // no sixth fingertip
  EXPECT_TRUE(editor.labels().frames.empty());
  EXPECT_FALSE(editor.canUndo());
}

TEST(LabelEditor, CopyInterpolateAndNextUnlabelledFrame) {
  LabelEditor editor(emptyLabels());
  for (int t = 0; t < kFingerCount; ++t) editor.place(0, t, 10.0 * t, 10.0);
  EXPECT_TRUE(editor.copyFrame(0, 1));
  EXPECT_EQ(editor.labels().frames.at(1)[3].placement, LabelPlacement::kCopied);
  EXPECT_FALSE(editor.copyFrame(9, 2));  // nothing to copy
  editor.place(4, 0, 40.0, 50.0);
  EXPECT_EQ(editor.interpolateAround(2), 3);  // thumb on frames 1, 2, 3 (the copied one is replaced)
  EXPECT_DOUBLE_EQ(editor.labels().frames.at(2)[0].x, 20.0);
  EXPECT_DOUBLE_EQ(editor.labels().frames.at(1)[0].y, 20.0);
  ASSERT_TRUE(editor.undo());  // the interpolation is one step
  EXPECT_EQ(editor.labels().frames.count(2), 0u);
  EXPECT_EQ(editor.labels().frames.at(1)[0].placement, LabelPlacement::kCopied);
  EXPECT_EQ(editor.nextUnlabelledFrame(0, 5), 2);
  EXPECT_EQ(editor.nextUnlabelledFrame(4, 5), 2);  // wraps past frames 0 and 1 (complete)
}

TEST(LabelEditor, FailedAutosaveIsReportedAndKeepsTheEdit) {
  LabelEditor editor(emptyLabels(), "/nonexistent-folder/labels.json");
  editor.place(0, 0, 1.0, 1.0);
  EXPECT_FALSE(editor.autosaveError().empty());
  EXPECT_EQ(editor.labels().frames.size(), 1u);
}

// Saves in a child process that is killed at random moments: the file on disk is always a complete,
// valid label file (the last one written or the one before), never a partial one.
TEST(LabelEditor, KillDuringSaveLeavesTheLastSavedFileIntact) {
  test::TempDir dir;
  const auto path = dir / "labels.json";
  FingertipLabels big = emptyLabels();
  for (int f = 0; f < 2000; ++f)
    for (int t = 0; t < kFingerCount; ++t) big.frames[f][t] = {1.0 + t, 2.0 + f % 400, kLabelledVisible, LabelPlacement::kByHand};
  writeLabels(big, path);
  for (int attempt = 0; attempt < 5; ++attempt) {
    const pid_t child = fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
      FingertipLabels labels = big;
      for (int round = 0;; ++round) {
        labels.frames[0][0].x = 1.0 + round % 600;
        try {
          writeLabels(labels, path);
        } catch (...) {
          _exit(1);
        }
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(30 + 37 * attempt));
    kill(child, SIGKILL);
    int status = 0;
    waitpid(child, &status, 0);
    const FingertipLabels on_disk = readLabels(path);  // throws if partial
    EXPECT_EQ(on_disk.frames.size(), big.frames.size());
  }
}

}  // namespace
}  // namespace hoi
