#include "eval/coco_keypoints.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "core/test_support.h"
#include "base/error.h"
#include "io/sequence_info.h"

namespace hoi {
namespace {

SequenceInfo sequence() {
  SequenceInfo info = test::smallSequenceInfo(true);  // colour 64x48
  info.name = "coco";
  info.frame_count = 20;
  return info;
}

FingertipLabels sample() {
  FingertipLabels labels;
  labels.sequence = "coco";
  labels.image_width = 64;
  labels.image_height = 48;
  labels.frames[4][0] = {10.25, 20.5, kLabelledVisible, LabelPlacement::kByHand};
  labels.frames[4][3] = {30.0, 40.0, kLabelledOccluded, LabelPlacement::kByHand};
  labels.frames[11][4] = {0.0, 0.0, kLabelledVisible, LabelPlacement::kByHand};
  return labels;
}

TEST(CocoKeypoints, ExportFollowsCocoConventions) {
  const nlohmann::json coco = labelsToCoco(sample());
  ASSERT_EQ(coco["images"].size(), 2u);
  EXPECT_EQ(coco["images"][0]["id"], 4);
  EXPECT_EQ(coco["images"][0]["file_name"], "color/000004.png");
  const auto& a = coco["annotations"][0];
  EXPECT_EQ(a["image_id"], 4);
  EXPECT_EQ(a["num_keypoints"], 2);  // counted from v > 0
  EXPECT_EQ(a["keypoints"].size(), 15u);
  EXPECT_DOUBLE_EQ(a["keypoints"][0].get<double>(), 10.75);  // pixel centre -> COCO corner convention
  EXPECT_EQ(a["keypoints"][3], 0);                          // unlabelled: 0, 0, 0
  EXPECT_EQ(a["keypoints"][5], 0);
  EXPECT_EQ(a["keypoints"][11], kLabelledOccluded);
  EXPECT_EQ(coco["categories"][0]["keypoints"][2], "middle");
}

TEST(CocoKeypoints, RoundTripIsExact) {
  const FingertipLabels back = labelsFromCoco(labelsToCoco(sample()), "coco.json", sequence());
  EXPECT_EQ(back.frames, sample().frames);
}

TEST(CocoKeypoints, ImportMatchesKeypointsByNameNotPosition) {
  nlohmann::json coco = labelsToCoco(sample());
  // Reverse the keypoint order of the category and of every annotation, and add a wrist.
  coco["categories"][0]["keypoints"] = {"wrist", "pinky", "ring", "middle", "index", "thumb"};
  for (auto& a : coco["annotations"]) {
    nlohmann::json k = {0, 0, 0};
    for (int t = 4; t >= 0; --t) k.insert(k.end(), a["keypoints"].begin() + 3 * t, a["keypoints"].begin() + 3 * t + 3);
    a["keypoints"] = k;
  }
  coco["images"][0].erase("frame_index");  // falls back to the file name
  coco["images"][0]["id"] = 99;
  coco["annotations"][0]["image_id"] = 99;
  EXPECT_EQ(labelsFromCoco(coco, "c", sequence()).frames, sample().frames);
}

void expectRejected(const nlohmann::json& coco, const std::string& needle) {
  try {
    labelsFromCoco(coco, "c.json", sequence());
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

TEST(CocoKeypoints, BadImportsNameTheField) {
  nlohmann::json coco = labelsToCoco(sample());
  nlohmann::json twice = coco;
  twice["annotations"].push_back(twice["annotations"][0]);
  expectRejected(twice, "second hand annotation of frame 4");
  nlohmann::json count = coco;
  count["annotations"][0]["num_keypoints"] = 5;
  expectRejected(count, "num_keypoints");
  nlohmann::json outside = coco;
  outside["annotations"][0]["keypoints"][0] = 80.0;
  expectRejected(outside, "outside");
  nlohmann::json beyond = coco;
  beyond["images"][1]["frame_index"] = 20;
  expectRejected(beyond, "outside the sequence");
  nlohmann::json names = coco;
  names["categories"][0]["keypoints"][1] = "forefinger";
  expectRejected(names, "index");
}

}  // namespace
}  // namespace hoi
