#include "eval/metrics.h"

#include <map>

#include "io/error.h"

namespace hoi {

TipReference referenceFromGroundTruth(const GroundTruth& truth) {
  TipReference reference;
  reference.name = "ground truth";
  for (const auto& f : truth.frames) {
    ReferenceFrame r;
    r.index = f.index;
    r.tips_px = f.tips_px;
    r.labelled.fill(true);
    r.tips_m = f.tips_m;
    r.held = f.held;
    reference.frames.push_back(r);
  }
  return reference;
}

TipReference referenceFromLabels(const FingertipLabels& labels, const std::string& name, const GroundTruth* truth) {
  std::map<int, bool> held;
  if (truth)
    for (const auto& f : truth->frames) held[f.index] = f.held;
  TipReference reference;
  reference.name = name;
  for (const auto& [index, tips] : labels.frames) {
    ReferenceFrame r;
    r.index = index;
    for (int t = 0; t < kFingerCount; ++t) {
      r.tips_px[t] = Eigen::Vector2d(tips[t].x, tips[t].y);
      r.labelled[t] = tips[t].labelled();
    }
    if (const auto it = held.find(index); it != held.end()) r.held = it->second;
    reference.frames.push_back(r);
  }
  return reference;
}

ModeMetrics evaluateResults(const ResultSummary& results, const TipReference& reference, double contact_eps_m) {
  std::map<int, const ReferenceFrame*> by_index;
  for (const auto& f : reference.frames) by_index[f.index] = &f;
  ModeMetrics m;
  m.mode = results.mode;
  double px_sum = 0.0, mm_sum = 0.0;
  int tips_with_3d = 0, implausible = 0;
  bool held_known = false;
  std::array<int, 51> within{};
  for (const auto& r : results.frames) {
    const auto it = by_index.find(r.index);
    if (it == by_index.end()) continue;
    const ReferenceFrame& ref = *it->second;
    double frame_px = 0.0;
    int frame_tips = 0;
    for (int t = 0; t < kFingerCount; ++t) {
      if (!ref.labelled[t]) continue;
      const double px = (r.tips_px[t] - ref.tips_px[t]).norm();
      frame_px += px;
      ++frame_tips;
      for (int tau = 0; tau <= 50; ++tau) within[tau] += px <= tau;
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
    const std::optional<bool> held = ref.held ? ref.held : r.object_carried;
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
  if (held_known) m.implausible_ratio = m.held_frames > 0 ? static_cast<double>(implausible) / m.held_frames : 0.0;
  return m;
}

}  // namespace hoi
