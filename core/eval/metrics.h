#pragma once
// The paper's metrics (Sec. 5): fingertip pixel error (Table 1), percentage of correct tips and its
// area over 0..50 px (Fig. 5), implausible ratio (Table 2), and the 3D tip error where ground truth
// is exact.
#include <array>
#include <string>
#include <vector>

#include "pipeline/results_io.h"
#include "synth/ground_truth.h"

namespace hoi {

struct ModeMetrics {
  std::string mode;
  int frames = 0;
  double mean_px_error = 0.0;
  double mean_tip_error_mm = 0.0;
  double pck_auc = 0.0;                    // mean over tau = 0..50 px of the fraction of tips within tau
  std::array<double, 51> pck{};            // fraction within tau px
  double implausible_ratio = 0.0;          // held frames with fewer than two contacts / held frames
  int held_frames = 0;
  std::vector<double> per_frame_px_error;  // mean over the five tips, per evaluated frame
};

// Frames are matched by index; labels with visibility 0 (or absent) are skipped.
ModeMetrics evaluateResults(const ResultSummary& results, const GroundTruth& truth, double contact_eps_m);

}  // namespace hoi
