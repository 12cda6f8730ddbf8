#include "eval/metrics.h"

#include <gtest/gtest.h>

#include "eval/fingertip_labels.h"
#include "base/error.h"

namespace hoi {
namespace {

// Result frame with tips at (10 t, 0) px and 3D tips at (t, 0, 0) cm; tips 0 and 1 in contact.
ResultFrameSummary resultFrame(int index, double shift_px) {
  ResultFrameSummary r;
  r.index = index;
  for (int t = 0; t < kFingerCount; ++t) {
    r.tips_px[t] = Eigen::Vector2d(10.0 * t + shift_px, 0.0);
    r.tips_m[t] = Eigen::Vector3d(0.01 * t, 0, 0);
    r.final_distance_m[t] = t < 2 ? 0.001 : 0.02;
  }
  return r;
}

// Frames 0..count-1 with tips at (10 t, 0) px, 3D tips 2 mm from resultFrame's; held after frame 0.
GroundTruth truthFrames(size_t count) {
  GroundTruth truth;
  for (size_t i = 0; i < count; ++i) {
    GroundTruthFrame f;
    f.index = static_cast<int>(i);
    for (int t = 0; t < kFingerCount; ++t) {
      f.tips_px[t] = Eigen::Vector2d(10.0 * t, 0.0);
      f.tips_m[t] = Eigen::Vector3d(0.01 * t, 0.002, 0);  // 2 mm off
    }
    f.held = i > 0;
    truth.frames.push_back(f);
  }
  return truth;
}

TEST(Metrics, HandComputedPixelErrorPckAndImplausibleRatio) {
  ResultSummary results;
  results.mode = "full";
  results.frames = {resultFrame(0, 3.0), resultFrame(1, 20.0), resultFrame(2, 0.0)};
  results.frames[2].final_distance_m[1] = 0.01;  // frame 2 held with one contact: implausible
  const GroundTruth truth = truthFrames(3);
  const ModeMetrics m = evaluateResults(results, referenceFromGroundTruth(truth), 0.004);
  EXPECT_EQ(m.frames, 3);
  EXPECT_EQ(m.tips, 15);
  EXPECT_NEAR(m.mean_px_error, (3.0 + 20.0 + 0.0) / 3.0, 1e-12);
  ASSERT_TRUE(m.mean_tip_error_mm);
  EXPECT_NEAR(*m.mean_tip_error_mm, 2.0, 1e-9);
  // Within tau: frame 2 from 0 px, frame 0 from 3 px, frame 1 from 20 px.
  EXPECT_NEAR(m.pck[0], 5.0 / 15, 1e-12);
  EXPECT_NEAR(m.pck[2], 5.0 / 15, 1e-12);
  EXPECT_NEAR(m.pck[3], 10.0 / 15, 1e-12);
  EXPECT_NEAR(m.pck[20], 1.0, 1e-12);
  double auc = 0;
  for (int tau = 0; tau <= 50; ++tau) auc += (tau >= 20 ? 15 : tau >= 3 ? 10 : 5) / 15.0 / 51.0;
  EXPECT_NEAR(m.pck_auc, auc, 1e-12);
  ASSERT_TRUE(m.implausible_ratio);
  EXPECT_EQ(m.held_frames, 2);
  EXPECT_NEAR(*m.implausible_ratio, 0.5, 1e-12);
  EXPECT_EQ(m.per_frame_px_error, (std::vector<double>{3.0, 20.0, 0.0}));
}

TEST(Metrics, LabelsConvertedFromGroundTruthGiveTheSameNumbers) {
  ResultSummary results;
  results.mode = "bl";
  results.frames = {resultFrame(0, 1.5), resultFrame(1, 7.0), resultFrame(2, 30.0)};
  GroundTruth truth = truthFrames(3);
  truth.frames[1].tips_visible = {true, false, false, true, true};
  const FingertipLabels labels = labelsFromGroundTruth(truth, 640, 480);
  const ModeMetrics a = evaluateResults(results, referenceFromGroundTruth(truth), 0.004);
  const ModeMetrics b = evaluateResults(results, referenceFromLabels(labels, "labels", &truth), 0.004);
  EXPECT_DOUBLE_EQ(a.mean_px_error, b.mean_px_error);
  EXPECT_EQ(a.pck, b.pck);
  EXPECT_EQ(a.implausible_ratio, b.implausible_ratio);
  EXPECT_FALSE(b.mean_tip_error_mm);  // labels are 2D
}

TEST(Metrics, OnlyLabelledTipsCountAndHeldComesFromTheResultsWithoutGroundTruth) {
  FingertipLabels labels;
  labels.image_width = 640;
  labels.image_height = 480;
  labels.frames[1][2] = {20.0, 4.0, kLabelledOccluded, LabelPlacement::kByHand};  // result tip at (23, 0)
  ResultSummary results;
  results.mode = "cso";
  results.frames = {resultFrame(0, 0.0), resultFrame(1, 3.0)};
  results.frames[1].object_carried = true;
  const ModeMetrics m = evaluateResults(results, referenceFromLabels(labels, "labels"), 0.004);
  EXPECT_EQ(m.frames, 1);
  EXPECT_EQ(m.tips, 1);
  EXPECT_NEAR(m.mean_px_error, 5.0, 1e-12);  // (23, 0) against (20, 4)
  ASSERT_TRUE(m.implausible_ratio);
  EXPECT_EQ(*m.implausible_ratio, 0.0);  // two contacts
  results.frames[1].object_carried.reset();
  EXPECT_FALSE(evaluateResults(results, referenceFromLabels(labels, "labels"), 0.004).implausible_ratio);
  // Without ground truth, what a tip does is unknown; the hold comes from the results too.
  ASSERT_EQ(m.px_error_breakdown.size(), 1u);
  EXPECT_EQ(m.px_error_breakdown[0].phase, HoldPhase::kHeld);
  EXPECT_EQ(m.px_error_breakdown[0].tip, TipState::kAny);
  EXPECT_NEAR(m.px_error_breakdown[0].share_px, 5.0, 1e-12);
}

TEST(Metrics, TheBreakdownSaysWhenAndOnWhichTipsThePixelErrorLiesAndAddsUpToTheMean) {
  // Frame 0 before the hold, 1-2 held, 3 after it; tips 0-1 touch, tips 0, 2, 4 are seen. Every tip
  // of a frame is off by the frame's shift: 3, 20, 0 and 5 px.
  GroundTruth truth = truthFrames(4);
  truth.frames[3].held = false;
  for (auto& f : truth.frames) {
    f.contacts[0].in_contact = f.contacts[1].in_contact = true;
    f.tips_visible = {true, false, true, false, true};
  }
  ResultSummary results;
  results.mode = "full";
  results.frames = {resultFrame(0, 3.0), resultFrame(1, 20.0), resultFrame(2, 0.0), resultFrame(3, 5.0)};
  const ModeMetrics m = evaluateResults(results, referenceFromGroundTruth(truth), 0.004);
  ASSERT_EQ(m.px_error_breakdown.size(), 12u);  // 3 phases x 4 tip states
  double sum = 0.0;
  for (const ErrorShare& b : m.px_error_breakdown) sum += b.share_px;
  EXPECT_NEAR(sum, m.mean_px_error, 1e-12);
  const auto find = [&](HoldPhase phase, TipState tip) {
    for (const ErrorShare& b : m.px_error_breakdown)
      if (b.phase == phase && b.tip == tip) return b;
    ADD_FAILURE() << holdPhaseName(phase) << " / " << tipStateName(tip) << " missing";
    return ErrorShare{};
  };
  const ErrorShare held_free_seen = find(HoldPhase::kHeld, TipState::kFreeSeen);  // tips 2 and 4 of frames 1-2
  EXPECT_EQ(held_free_seen.tips, 4);
  EXPECT_NEAR(held_free_seen.mean_px, 10.0, 1e-12);
  EXPECT_NEAR(held_free_seen.share_px, 40.0 / 20, 1e-12);
  const ErrorShare before = find(HoldPhase::kBeforeHold, TipState::kTouchingHidden);  // tip 1 of frame 0
  EXPECT_EQ(before.tips, 1);
  EXPECT_NEAR(before.share_px, 3.0 / 20, 1e-12);
  const ErrorShare after = find(HoldPhase::kAfterHold, TipState::kFreeHidden);  // tip 3 of frame 3
  EXPECT_EQ(after.tips, 1);
  EXPECT_NEAR(after.mean_px, 5.0, 1e-12);
  EXPECT_EQ(m.px_error_breakdown.front().phase, HoldPhase::kBeforeHold);
  EXPECT_EQ(m.px_error_breakdown.back().phase, HoldPhase::kAfterHold);
  // Labels converted from the same truth, with the truth at hand, give the same buckets.
  const ModeMetrics labelled =
      evaluateResults(results, referenceFromLabels(labelsFromGroundTruth(truth, 640, 480), "labels", &truth), 0.004);
  ASSERT_EQ(labelled.px_error_breakdown.size(), 12u);
  EXPECT_NEAR(labelled.px_error_breakdown[5].share_px, m.px_error_breakdown[5].share_px, 1e-12);
}

// A ground truth that does not say whether the object is held (a recording's, with tips only) leaves
// the hold unknown, and the results' object_carried decides it, as without a ground truth.
TEST(Metrics, AHoldTheGroundTruthDoesNotStateComesFromTheResults) {
  GroundTruth truth = truthFrames(2);
  for (auto& f : truth.frames) f.held_known = f.contacts_known = false;
  const TipReference reference = referenceFromGroundTruth(truth);
  EXPECT_FALSE(reference.frames[1].held.has_value());
  EXPECT_FALSE(reference.frames[1].touching.has_value());
  ResultSummary results;
  results.mode = "full";
  results.frames = {resultFrame(0, 0.0), resultFrame(1, 0.0)};
  for (auto& r : results.frames) r.final_distance_m.fill(0.02);  // no contact
  results.frames[1].object_carried = true;
  const ModeMetrics m = evaluateResults(results, reference, 0.004);
  EXPECT_EQ(m.held_frames, 1);
  ASSERT_TRUE(m.implausible_ratio);
  EXPECT_EQ(*m.implausible_ratio, 1.0);
  truth.frames[1].held_known = true;  // the truth says frame 1 is held, frame 0 says nothing
  EXPECT_EQ(evaluateResults(results, referenceFromGroundTruth(truth), 0.004).held_frames, 1);
}

TEST(Metrics, NoSharedFrameIsAClearError) {
  ResultSummary results;
  results.mode = "bl";
  results.frames = {resultFrame(10, 0.0)};
  EXPECT_THROW(evaluateResults(results, referenceFromGroundTruth(truthFrames(1)), 0.004), InputError);
}

}  // namespace
}  // namespace hoi
