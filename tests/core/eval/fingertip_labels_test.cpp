#include "eval/fingertip_labels.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "core/test_support.h"
#include "base/error.h"
#include "base/json_io.h"
#include "io/sequence_info.h"
#include "io/ground_truth.h"

namespace hoi {
namespace {

FingertipLabels twoFrames() {
  FingertipLabels labels;
  labels.sequence = "small";
  labels.image_width = 64;
  labels.image_height = 48;
  labels.frames[3][0] = {10.0, 20.0, kLabelledVisible, LabelPlacement::kByHand};
  labels.frames[3][4] = {63.5, 47.5, kLabelledOccluded, LabelPlacement::kCopied};
  labels.frames[7][1] = {-0.5, 0.25, kLabelledVisible, LabelPlacement::kInterpolated};
  return labels;
}

TEST(FingertipLabels, JsonRoundTripKeepsEveryFieldKeyedByFrameAndName) {
  const FingertipLabels labels = twoFrames();
  const nlohmann::json j = labelsToJson(labels);
  EXPECT_EQ(j["format"], kLabelsFormatTag);
  EXPECT_EQ(j["frames"][0]["index"], 3);
  EXPECT_EQ(j["frames"][0]["tips"]["pinky"]["placed"], "copied");
  EXPECT_FALSE(j["frames"][0]["tips"].contains("index"));  // v = 0 is not written
  const FingertipLabels back = labelsFromJson(j, "mem");
  EXPECT_EQ(back.frames, labels.frames);
  EXPECT_EQ(back.sequence, "small");
  EXPECT_EQ(back.image_width, 64);
}

TEST(FingertipLabels, FileRoundTripAndAtomicWrite) {
  test::TempDir dir;
  writeLabels(twoFrames(), dir / "labels.json");
  EXPECT_EQ(readLabels(dir / "labels.json").frames, twoFrames().frames);
  for (const auto& entry : std::filesystem::directory_iterator(dir.path()))
    EXPECT_EQ(entry.path().filename(), "labels.json") << "no temporary file left behind";
}

void expectRejected(const std::string& text, const std::string& needle) {
  test::TempDir dir;
  test::writeTextFile(dir / "bad.json", text);
  try {
    readLabels(dir / "bad.json");
    FAIL() << "accepted: " << text;
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("bad.json"), std::string::npos) << e.what();
  }
}

TEST(FingertipLabels, BadFilesGiveMessagesNamingTheField) {
  const std::string head = R"({"format": "hoi-labels/1", "sequence": "s", "image_size": [64, 48], "frames": )";
  expectRejected(head + R"([{"index": 1, "tips": {"thumb": {"x": 1, "y": 2, "v": 2}}})", "malformed");  // truncated
  expectRejected(head + R"([{"index": 1, "tips": {"thumb": {"x": 1, "y": 2, "v": 2}}},
                             {"index": 1, "tips": {"index": {"x": 1, "y": 2, "v": 2}}}]})", "frame 1");
  expectRejected(head + R"([{"index": 1, "tips": {"wrist": {"x": 1, "y": 2, "v": 2}}}]})", "wrist");
  expectRejected(head + R"([{"index": 1, "tips": {"thumb": {"x": 64, "y": 2, "v": 2}}}]})", "outside");
  expectRejected(head + R"([{"index": 1, "tips": {"thumb": {"x": 1, "y": 2, "v": 3}}}]})", "v");
  expectRejected(head + R"([{"index": 1, "tips": {"thumb": {"x": 1, "y": 2, "v": 2},
                                                  "thumb": {"x": 5, "y": 2, "v": 2}}}]})", "twice");
  expectRejected(R"({"format": "hoi-results/1"})", "format");
  expectRejected(head + R"([{"index": 1, "tips": {"thumb": {"x": 1, "y": 2, "v": 2, "placed": true}}}]})", "placed");
}

TEST(FingertipLabels, LabelsOfAnotherSequenceAreRejected) {
  SequenceInfo info = test::smallSequenceInfo(true);  // colour 64x48
  info.name = "small";
  info.frame_count = 5;
  FingertipLabels labels = twoFrames();
  EXPECT_THROW(requireLabelsMatchSequence(labels, info, "l.json"), InputError);  // frame 7 >= 5 frames
  info.frame_count = 10;
  EXPECT_NO_THROW(requireLabelsMatchSequence(labels, info, "l.json"));
  info.name = "other";
  EXPECT_THROW(requireLabelsMatchSequence(labels, info, "l.json"), InputError);
  info.name = "small";
  labels.image_width = 640;
  EXPECT_THROW(requireLabelsMatchSequence(labels, info, "l.json"), InputError);
  // Same name and size, another length: another sequence.
  labels.image_width = 64;
  labels.sequence_frame_count = 60;
  EXPECT_THROW(requireLabelsMatchSequence(labels, info, "l.json"), InputError);
  labels.sequence_frame_count = 10;
  EXPECT_NO_THROW(requireLabelsMatchSequence(labels, info, "l.json"));
  EXPECT_EQ(labelsFromJson(labelsToJson(labels), "m").sequence_frame_count, 10);
}

TEST(FingertipLabels, InterpolationFillsGapsAndKeepsHandPlacedPoints) {
  FingertipLabels labels;
  labels.image_width = 100;
  labels.image_height = 100;
  labels.frames[0][0] = {0.0, 10.0, kLabelledVisible, LabelPlacement::kByHand};
  labels.frames[0][1] = {50.0, 50.0, kLabelledVisible, LabelPlacement::kByHand};
  labels.frames[4][0] = {40.0, 30.0, kLabelledOccluded, LabelPlacement::kByHand};
  labels.frames[2][0] = {99.0, 99.0, kLabelledVisible, LabelPlacement::kByHand};  // kept
  EXPECT_EQ(interpolateLabels(labels, 0, 4), 2);  // frames 1 and 3 for the thumb; index has no end key
  EXPECT_DOUBLE_EQ(labels.frames.at(1)[0].x, 10.0);
  EXPECT_DOUBLE_EQ(labels.frames.at(3)[0].y, 25.0);
  EXPECT_EQ(labels.frames.at(3)[0].visibility, kLabelledOccluded);
  EXPECT_EQ(labels.frames.at(3)[0].placement, LabelPlacement::kInterpolated);
  EXPECT_DOUBLE_EQ(labels.frames.at(2)[0].x, 99.0);
  EXPECT_FALSE(labels.frames.at(1)[1].labelled());
}

TEST(FingertipLabels, FromGroundTruthLabelsEveryTipWithItsVisibility) {
  GroundTruth truth;
  truth.sequence = "g";
  GroundTruthFrame f;
  f.index = 2;
  for (int t = 0; t < kFingerCount; ++t) f.tips_px[t] = Eigen::Vector2d(10.0 * t, 5.0);
  f.tips_visible = {true, false, true, true, true};
  truth.frames.push_back(f);
  const FingertipLabels labels = labelsFromGroundTruth(truth, 64, 48);
  ASSERT_TRUE(labels.frame(2));
  EXPECT_EQ(labels.labelledTipCount(2), kFingerCount);
  EXPECT_EQ(labels.frames.at(2)[1].visibility, kLabelledOccluded);
  EXPECT_EQ(labels.frames.at(2)[2].visibility, kLabelledVisible);
}

}  // namespace
}  // namespace hoi
