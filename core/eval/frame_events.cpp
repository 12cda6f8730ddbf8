#include "eval/frame_events.h"

namespace hoi {

const char* frameEventName(FrameEventKind kind) {
  switch (kind) {
    case FrameEventKind::kImplausible: return "implausible";
    case FrameEventKind::kContactChange: return "contact change";
    case FrameEventKind::kPreventedSlide: return "prevented slide";
    case FrameEventKind::kObjectLost: return "object lost";
    case FrameEventKind::kHandLost: return "hand not seen";
    case FrameEventKind::kTrackingLost: return "hand lost";
    case FrameEventKind::kRecovered: return "recovered";
  }
  return "event";
}

}  // namespace hoi
