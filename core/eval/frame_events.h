#pragma once
// Frames worth a look on the timeline: where the result is implausible (Table 2), where the set of
// tips in contact changes, where a slide was prevented (Eq. 14), where the tracker lost the
// object, did not see the hand, or lost it (an unhealthy fit), and where it recovered.
#include <vector>

#include "pipeline/frame_result.h"

namespace hoi {

enum class FrameEventKind {
  kImplausible = 0,
  kContactChange = 1,
  kPreventedSlide = 2,
  kObjectLost = 3,
  kHandLost = 4,
  kTrackingLost = 5,  // seen, but the hand's fit is unhealthy (FrameResult::lost without a lost object or unseen hand)
  kRecovered = 6,     // the automatic start found the hand again
};
inline constexpr int kFrameEventKindCount = 7;
const char* frameEventName(FrameEventKind kind);

struct FrameEvent {
  int frame = 0;
  FrameEventKind kind = FrameEventKind::kImplausible;
};

// `held(frame)` says whether the object is held in a frame (ground truth, else the results'
// object_carried). Events are in frame order; a frame can carry several kinds.
template <class Held>
std::vector<FrameEvent> findFrameEvents(const std::vector<FrameResult>& frames, Held&& held) {
  std::vector<FrameEvent> events;
  const FrameResult* previous = nullptr;
  for (const FrameResult& r : frames) {
    if (held(r) && r.contactCount() < 2) events.push_back({r.index, FrameEventKind::kImplausible});
    if (previous) {
      bool changed = false;
      for (int t = 0; t < kFingerCount; ++t) changed = changed || r.tips[t].in_contact != previous->tips[t].in_contact;
      if (changed) events.push_back({r.index, FrameEventKind::kContactChange});
    }
    for (const TipResult& t : r.tips)
      if (r.physics_active && t.slide.branch == SlideBranch::kPrevented) {
        events.push_back({r.index, FrameEventKind::kPreventedSlide});
        break;
      }
    if (r.object_lost) events.push_back({r.index, FrameEventKind::kObjectLost});
    if (r.hand_lost) events.push_back({r.index, FrameEventKind::kHandLost});
    if (r.lost && !r.hand_lost && !r.object_lost) events.push_back({r.index, FrameEventKind::kTrackingLost});
    if (r.recovered) events.push_back({r.index, FrameEventKind::kRecovered});
    previous = &r;
  }
  return events;
}

}  // namespace hoi
