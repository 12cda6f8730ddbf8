// widgets/tuning.h: the parameters and the re-solve's frame and ghost.
#include <gtest/gtest.h>

#include <fstream>
#include <unistd.h>

#include "base/error.h"
#include "widgets/tuning.h"

namespace hoi {
namespace {

TEST(Tuning, ABadValueOrABadFileChangesNothing) {
  Tuning tuning;
  tuning.set("optimizer.friction_mu", 0.4);
  EXPECT_DOUBLE_EQ(tuning.options().optimizer.friction_mu, 0.4);
  EXPECT_THROW(tuning.set("optimizer.friction_mu", -3.0), InputError);
  EXPECT_THROW(tuning.set("optimizer.no_such_weight", 1.0), InputError);
  EXPECT_DOUBLE_EQ(tuning.options().optimizer.friction_mu, 0.4);
  const std::filesystem::path file =
      std::filesystem::temp_directory_path() / ("hoi_tuning_test_" + std::to_string(::getpid()) + ".json");
  {
    std::ofstream out(file);
    out << R"({"optimizer.friction_mu": 0.9, "preprocess.min_depth_m": 2.0, "preprocess.max_depth_m": 1.0})";
  }
  EXPECT_THROW(tuning.load(file), InputError);  // max below min: the whole file is refused
  EXPECT_DOUBLE_EQ(tuning.options().optimizer.friction_mu, 0.4);
  tuning.save(file);
  tuning.resetToDefaults();
  EXPECT_DOUBLE_EQ(tuning.options().optimizer.friction_mu, kPaperFrictionMu);
  tuning.load(file);
  EXPECT_DOUBLE_EQ(tuning.options().optimizer.friction_mu, 0.4);
  std::filesystem::remove(file);
}

TEST(Tuning, TheGhostIsWhatWasShownBefore) {
  Tuning tuning;
  FrameResult run_frame, first, second;
  run_frame.index = first.index = second.index = 4;
  run_frame.physics_active = false;
  first.physics_active = true;
  first.residual_force_n.x() = 1.0;
  second.residual_force_n.x() = 2.0;
  tuning.setResolved(first, run_frame);
  ASSERT_NE(tuning.resolved(4), nullptr);
  EXPECT_FALSE(tuning.ghost(4)->physics_active);  // the run's own frame
  tuning.setResolved(second, run_frame);
  EXPECT_DOUBLE_EQ(tuning.resolved(4)->residual_force_n.x(), 2.0);
  EXPECT_DOUBLE_EQ(tuning.ghost(4)->residual_force_n.x(), 1.0);  // the previous re-solve
  EXPECT_EQ(tuning.resolved(5), nullptr);
  EXPECT_EQ(tuning.ghost(5), nullptr);
  tuning.forgetResolved();
  EXPECT_EQ(tuning.resolved(4), nullptr);
}

}  // namespace
}  // namespace hoi
