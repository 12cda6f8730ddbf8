#include "eval/metrics.h"

#include <algorithm>
#include <map>

#include "base/error.h"

namespace hoi {
namespace {

// What the ground truth says of a frame beyond its tips: held, and per tip touching and seen.
// What the file does not say stays unknown.
void copyTruthFlags(const GroundTruthFrame& truth, ReferenceFrame* reference) {
  if (truth.held_known) reference->held = truth.held;
  if (truth.contacts_known) {
    reference->touching.emplace();
    for (int t = 0; t < kFingerCount; ++t) (*reference->touching)[t] = truth.contacts[t].in_contact;
  }
  reference->seen = truth.tips_visible;
}

}  // namespace

TipReference referenceFromGroundTruth(const GroundTruth& truth) {
  TipReference reference;
  reference.name = "ground truth";
  for (const auto& f : truth.frames) {
    ReferenceFrame r;
    r.index = f.index;
    r.tips_px = f.tips_px;
    r.labelled.fill(true);
    r.tips_m = f.tips_m;
    copyTruthFlags(f, &r);
    reference.frames.push_back(r);
  }
  return reference;
}

TipReference referenceFromLabels(const FingertipLabels& labels, const std::string& name, const GroundTruth* truth) {
  std::map<int, const GroundTruthFrame*> truth_frames;
  if (truth)
    for (const auto& f : truth->frames) truth_frames[f.index] = &f;
  TipReference reference;
  reference.name = name;
  for (const auto& [index, tips] : labels.frames) {
    ReferenceFrame r;
    r.index = index;
    for (int t = 0; t < kFingerCount; ++t) {
      r.tips_px[t] = Eigen::Vector2d(tips[t].x, tips[t].y);
      r.labelled[t] = tips[t].labelled();
    }
    if (const auto it = truth_frames.find(index); it != truth_frames.end()) copyTruthFlags(*it->second, &r);
    reference.frames.push_back(r);
  }
  return reference;
}

std::string holdPhaseName(HoldPhase phase) {
  switch (phase) {
    case HoldPhase::kBeforeHold: return "before the hold";
    case HoldPhase::kHeld: return "held";
    case HoldPhase::kAfterHold: return "after a hold";
    case HoldPhase::kUnknown: return "hold unknown";
  }
  return "hold unknown";
}

std::string tipStateName(TipState state) {
  switch (state) {
    case TipState::kTouchingSeen: return "touching, seen";
    case TipState::kTouchingHidden: return "touching, hidden";
    case TipState::kFreeSeen: return "free, seen";
    case TipState::kFreeHidden: return "free, hidden";
    case TipState::kAny: return "any tip";
  }
  return "any tip";
}

std::vector<ErrorBucket> errorBuckets(const std::vector<ModeMetrics>& modes) {
  std::vector<ErrorBucket> buckets;
  for (const ModeMetrics& m : modes)
    for (const ErrorShare& b : m.px_error_breakdown) buckets.emplace_back(b.phase, b.tip);
  std::sort(buckets.begin(), buckets.end());
  buckets.erase(std::unique(buckets.begin(), buckets.end()), buckets.end());
  return buckets;
}

const ErrorShare* findErrorShare(const ModeMetrics& mode, const ErrorBucket& bucket) {
  for (const ErrorShare& b : mode.px_error_breakdown)
    if (b.phase == bucket.first && b.tip == bucket.second) return &b;
  return nullptr;
}

namespace {

TipState tipState(const ReferenceFrame& ref, int tip) {
  if (!ref.touching || !ref.seen) return TipState::kAny;
  const bool touching = (*ref.touching)[tip], seen = (*ref.seen)[tip];
  if (touching) return seen ? TipState::kTouchingSeen : TipState::kTouchingHidden;
  return seen ? TipState::kFreeSeen : TipState::kFreeHidden;
}

}  // namespace

ModeMetrics evaluateResults(const ResultSummary& results, const TipReference& reference, double contact_eps_m) {
  std::map<int, const ReferenceFrame*> by_index;
  for (const auto& f : reference.frames) by_index[f.index] = &f;
  ModeMetrics m;
  m.mode = results.mode;
  double px_sum = 0.0, mm_sum = 0.0;
  int tips_with_3d = 0, implausible = 0;
  bool held_known = false;
  std::array<int, 51> within{};
  std::map<ErrorBucket, ErrorShare> buckets;
  bool held_before = false;
  for (const auto& r : results.frames) {
    const auto it = by_index.find(r.index);
    if (it == by_index.end()) continue;
    const ReferenceFrame& ref = *it->second;
    const std::optional<bool> held = ref.held ? ref.held : r.object_carried;
    HoldPhase phase = HoldPhase::kUnknown;
    if (held) phase = *held ? HoldPhase::kHeld : held_before ? HoldPhase::kAfterHold : HoldPhase::kBeforeHold;
    held_before = held_before || held.value_or(false);
    double frame_px = 0.0;
    int frame_tips = 0;
    for (int t = 0; t < kFingerCount; ++t) {
      if (!ref.labelled[t]) continue;
      const double px = (r.tips_px[t] - ref.tips_px[t]).norm();
      frame_px += px;
      ++frame_tips;
      for (int tau = 0; tau <= 50; ++tau) within[tau] += px <= tau;
      ErrorShare& bucket = buckets[{phase, tipState(ref, t)}];
      ++bucket.tips;
      bucket.share_px += px;  // a sum until the end
      if (ref.tips_m) {
        mm_sum += 1000.0 * (r.tips_m[t] - (*ref.tips_m)[t]).norm();
        ++tips_with_3d;
      }
    }
    if (frame_tips == 0) continue;
    px_sum += frame_px;
    m.tips += frame_tips;
    ++m.frames;
    m.frame_indices.push_back(r.index);
    m.per_frame_px_error.push_back(frame_px / frame_tips);
    if (held) held_known = true;
    if (held.value_or(false)) {
      ++m.held_frames;
      int contacts = 0;
      for (int t = 0; t < kFingerCount; ++t) contacts += r.final_distance_m[t] <= contact_eps_m;
      implausible += contacts < 2;
    }
  }
  if (m.frames == 0)
    throw InputError("results " + results.mode, "share no labelled frame index with " + reference.name,
                     "evaluate against the same sequence");
  m.mean_px_error = px_sum / m.tips;
  if (tips_with_3d > 0) m.mean_tip_error_mm = mm_sum / tips_with_3d;
  double auc = 0.0;
  for (int tau = 0; tau <= 50; ++tau) {
    m.pck[tau] = static_cast<double>(within[tau]) / m.tips;
    auc += m.pck[tau] / 51.0;
  }
  m.pck_auc = auc;
  for (auto& [key, bucket] : buckets) {
    bucket.phase = key.first;
    bucket.tip = key.second;
    bucket.mean_px = bucket.share_px / bucket.tips;
    bucket.share_px /= m.tips;
    m.px_error_breakdown.push_back(bucket);
  }
  if (held_known) m.implausible_ratio = m.held_frames > 0 ? static_cast<double>(implausible) / m.held_frames : 0.0;
  return m;
}

}  // namespace hoi
