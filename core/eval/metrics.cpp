#include "eval/metrics.h"

#include <map>

#include "io/error.h"

namespace hoi {

ModeMetrics evaluateResults(const ResultSummary& results, const GroundTruth& truth, double contact_eps_m) {
  std::map<int, const GroundTruthFrame*> by_index;
  for (const auto& f : truth.frames) by_index[f.index] = &f;
  ModeMetrics m;
  m.mode = results.mode;
  double px_sum = 0.0, mm_sum = 0.0;
  int tip_count = 0, implausible = 0;
  std::array<int, 51> within{};
  for (const auto& r : results.frames) {
    const auto it = by_index.find(r.index);
    if (it == by_index.end()) continue;
    const GroundTruthFrame& gt = *it->second;
    ++m.frames;
    double frame_px = 0.0;
    for (int t = 0; t < kFingerCount; ++t) {
      const double px = (r.tips_px[t] - gt.tips_px[t]).norm();
      frame_px += px / kFingerCount;
      px_sum += px;
      mm_sum += 1000.0 * (r.tips_m[t] - gt.tips_m[t]).norm();
      ++tip_count;
      for (int tau = 0; tau <= 50; ++tau) within[tau] += px <= tau;
    }
    m.per_frame_px_error.push_back(frame_px);
    if (gt.held) {
      ++m.held_frames;
      int contacts = 0;
      for (int t = 0; t < kFingerCount; ++t) contacts += r.final_distance_m[t] <= contact_eps_m;
      implausible += contacts < 2;
    }
  }
  if (m.frames == 0)
    throw InputError("results " + results.mode, "share no frame index with the ground truth", "evaluate against the same sequence");
  m.mean_px_error = px_sum / tip_count;
  m.mean_tip_error_mm = mm_sum / tip_count;
  double auc = 0.0;
  for (int tau = 0; tau <= 50; ++tau) {
    m.pck[tau] = static_cast<double>(within[tau]) / tip_count;
    auc += m.pck[tau] / 51.0;
  }
  m.pck_auc = auc;
  m.implausible_ratio = m.held_frames > 0 ? static_cast<double>(implausible) / m.held_frames : 0.0;
  return m;
}

}  // namespace hoi
