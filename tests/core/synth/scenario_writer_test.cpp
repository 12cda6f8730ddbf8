#include "synth/scenario_writer.h"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "core/test_support.h"
#include "base/error.h"
#include "io/sequence_folder.h"

namespace hoi {
namespace {
namespace fs = std::filesystem;

std::string fileBytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(ScenarioWriter, DemoWritesAReadableSequenceWithHandAndObjectInView) {
  test::TempDir dir;
  SynthesisOptions options;
  options.frame_count = 4;
  EXPECT_EQ(synthesizeScenario(options, dir / "demo"), 4);
  SequenceFolderSource source(dir / "demo");
  EXPECT_EQ(source.info().frame_count, 4);
  EXPECT_EQ(source.info().cameras.depth.width, 320);
  EXPECT_EQ(source.info().cameras.color->width, 640);
  source.verifyAllFrames();
  // Something stands in front of the wall (0.8 m) in the middle of the view.
  const Frame frame = source.read(3);
  int foreground = 0;
  for (int v = 0; v < 240; ++v)
    for (int u = 0; u < 320; ++u) {
      const double z = frame.depth.at<uint16_t>(v, u) * source.info().depth_scale_m;
      if (z > 0.2 && z < 0.7) ++foreground;
    }
  EXPECT_GT(foreground, 500);
}

TEST(ScenarioWriter, SameOptionsSameBytes) {
  test::TempDir dir;
  SynthesisOptions options;
  options.frame_count = 2;
  synthesizeScenario(options, dir / "a");
  synthesizeScenario(options, dir / "b");
  for (const char* file : {"depth/000001.png", "color/000001.png", "sequence.json"})
    EXPECT_EQ(fileBytes(dir / "a" / file), fileBytes(dir / "b" / file)) << file;
}

TEST(ScenarioWriter, UnknownScenarioIsNamed) {
  test::TempDir dir;
  SynthesisOptions options;
  options.scenario = "juggle";
  EXPECT_THROW(synthesizeScenario(options, dir / "x"), InputError);
}

}  // namespace
}  // namespace hoi
