#include "eval/frame_events.h"

#include <gtest/gtest.h>

namespace hoi {
namespace {

FrameResult frame(int index, std::array<bool, kFingerCount> contact, bool prevented = false) {
  FrameResult r;
  r.index = index;
  r.physics_active = true;
  for (int t = 0; t < kFingerCount; ++t) {
    r.tips[t].in_contact = contact[t];
    r.tips[t].slide.branch = prevented && t == 0 ? SlideBranch::kPrevented : SlideBranch::kAllowed;
  }
  return r;
}

TEST(FrameEvents, ImplausibleContactChangesAndPreventedSlides) {
  const std::vector<FrameResult> frames = {
      frame(0, {true, true, false, false, false}),
      frame(1, {true, true, false, false, false}, true),  // prevented slide
      frame(2, {true, false, false, false, false}),       // contact change, implausible if held
      frame(3, {true, false, false, false, false}),       // implausible if held
  };
  const auto held = [](const FrameResult& r) { return r.index >= 2; };
  const auto events = findFrameEvents(frames, held);
  std::vector<std::pair<int, FrameEventKind>> got;
  for (const auto& e : events) got.emplace_back(e.frame, e.kind);
  const std::vector<std::pair<int, FrameEventKind>> expected = {{1, FrameEventKind::kPreventedSlide},
                                                                {2, FrameEventKind::kImplausible},
                                                                {2, FrameEventKind::kContactChange},
                                                                {3, FrameEventKind::kImplausible}};
  EXPECT_EQ(got, expected);
  EXPECT_STREQ(frameEventName(FrameEventKind::kContactChange), "contact change");
  // Not held: a single contact is no event.
  EXPECT_EQ(findFrameEvents(std::vector<FrameResult>{frames[3]}, [](const FrameResult&) { return false; }).size(), 0u);
}

TEST(FrameEvents, AnUnhealthyFitIsHandLostAndARecoveryIsMarked) {
  std::vector<FrameResult> frames(4);
  for (int k = 0; k < 4; ++k) frames[k].index = k;
  frames[1].lost = true;  // seen, unhealthy
  frames[2].lost = true;  // not seen: only "hand not seen"
  frames[2].hand_lost = true;
  frames[3].recovered = true;
  std::vector<std::pair<int, FrameEventKind>> got;
  for (const auto& e : findFrameEvents(frames, [](const FrameResult&) { return false; })) got.emplace_back(e.frame, e.kind);
  const std::vector<std::pair<int, FrameEventKind>> expected = {
      {1, FrameEventKind::kTrackingLost}, {2, FrameEventKind::kHandLost}, {3, FrameEventKind::kRecovered}};
  EXPECT_EQ(got, expected);
  EXPECT_STREQ(frameEventName(FrameEventKind::kTrackingLost), "hand lost");
  EXPECT_STREQ(frameEventName(FrameEventKind::kRecovered), "recovered");
}

}  // namespace
}  // namespace hoi
