// widgets/sequence_labels.h: the open sequence's fingertip labels and where they autosave.
#include <gtest/gtest.h>

#include <fstream>
#include <unistd.h>

#include "base/error.h"
#include "widgets/sequence_labels.h"

namespace hoi {
namespace {

struct Folder {
  std::filesystem::path path = std::filesystem::temp_directory_path() / ("hoi_labels_test_" + std::to_string(::getpid()));
  Folder() { std::filesystem::create_directories(path); }
  ~Folder() { std::filesystem::remove_all(path); }
};

SequenceInfo colourSequence() {
  SequenceInfo info;
  info.name = "grasp";
  info.frame_count = 10;
  info.cameras.depth = {320, 240, 200, 200, 160, 120};
  info.cameras.color = PinholeIntrinsics{640, 480, 400, 400, 320, 240};
  return info;
}

TEST(SequenceLabels, AFolderWithoutLabelsStartsEmptyAndAutosavesThereAfterTheFirstEdit) {
  Folder folder;
  SequenceLabels labels;
  labels.openDefault(colourSequence(), folder.path);
  EXPECT_TRUE(labels.warning().empty());
  EXPECT_EQ(labels.editor().autosavePath(), folder.path / "fingertip_labels.json");
  labels.editor().place(3, 1, 100, 200);
  EXPECT_TRUE(std::filesystem::exists(folder.path / "fingertip_labels.json"));
  SequenceLabels again;
  again.openDefault(colourSequence(), folder.path);
  EXPECT_EQ(again.editor().labels().frames.size(), labels.editor().labels().frames.size());
}

TEST(SequenceLabels, ABadFileIsAWarningAndIsNeverOverwritten) {
  Folder folder;
  const auto path = folder.path / "fingertip_labels.json";
  std::ofstream(path) << "{ not json";
  SequenceLabels labels;
  labels.openDefault(colourSequence(), folder.path);
  EXPECT_NE(labels.warning().find("fingertip_labels.json"), std::string::npos) << labels.warning();
  EXPECT_TRUE(labels.editor().autosavePath().empty());
  labels.editor().place(3, 1, 100, 200);
  std::ifstream in(path);
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(in), {}), "{ not json");
}

TEST(SequenceLabels, AFailedSaveAsKeepsThePreviousAutosavePath) {
  Folder folder;
  SequenceLabels labels;
  labels.openDefault(colourSequence(), folder.path);
  EXPECT_THROW(labels.saveAs(folder.path / "no" / "such" / "dir" / "labels.json"), InputError);
  EXPECT_EQ(labels.editor().autosavePath(), folder.path / "fingertip_labels.json");
}

TEST(SequenceLabels, AStreamHasLabelsWithoutAutosave) {
  SequenceLabels labels;
  labels.openDefault(colourSequence(), std::nullopt);
  EXPECT_TRUE(labels.editor().autosavePath().empty());
  EXPECT_EQ(labels.editor().labels().image_width, 640);
}

}  // namespace
}  // namespace hoi
