// widgets/sequence_truth.h: the optional truth beside a sequence's frames.
#include <gtest/gtest.h>

#include <fstream>
#include <unistd.h>

#include "widgets/sequence_truth.h"

namespace hoi {
namespace {

struct Folder {
  std::filesystem::path path = std::filesystem::temp_directory_path() / ("hoi_truth_test_" + std::to_string(::getpid()));
  Folder() { std::filesystem::create_directories(path); }
  ~Folder() { std::filesystem::remove_all(path); }
};

TEST(SequenceTruth, AFolderWithoutATruthHasNoneAndNoWarning) {
  Folder folder;
  const SequenceTruth truth = loadSequenceTruth(folder.path);
  EXPECT_FALSE(truth.ground_truth.has_value());
  EXPECT_FALSE(truth.hand.has_value());
  EXPECT_EQ(truth.object, nullptr);
  EXPECT_TRUE(truth.warning.empty());
}

TEST(SequenceTruth, AMalformedTruthIsAWarningNamingTheFile) {
  Folder folder;
  std::ofstream(folder.path / "ground_truth.json") << "{\"format\": \"hoi-ground-truth/1\", \"frames\": [";
  const SequenceTruth truth = loadSequenceTruth(folder.path);
  EXPECT_FALSE(truth.ground_truth.has_value());
  EXPECT_NE(truth.warning.find("ground_truth.json"), std::string::npos) << truth.warning;
}

}  // namespace
}  // namespace hoi
