#pragma once
// The paper's metrics (Sec. 5): fingertip pixel error (Table 1), percentage of correct tips and its
// area over 0..50 px (Fig. 5), implausible ratio (Table 2), and the 3D tip error where ground truth
// is exact. The reference is the ground truth of a generated sequence or hand-placed labels.
#include <array>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "eval/fingertip_labels.h"
#include "pipeline/results_io.h"
#include "io/ground_truth.h"

namespace hoi {

// What a result is compared with, per frame.
struct ReferenceFrame {
  int index = 0;
  std::array<Eigen::Vector2d, kFingerCount> tips_px;  // colour image
  std::array<bool, kFingerCount> labelled{};         // v > 0: counted in the pixel metrics
  std::optional<std::array<Eigen::Vector3d, kFingerCount>> tips_m;  // exact 3D tips (ground truth only)
  std::optional<bool> held;  // object held in this frame (ground truth only)
  // Per tip, from the ground truth: touching the object, and seen by the depth camera.
  std::optional<std::array<bool, kFingerCount>> touching, seen;
};
struct TipReference {
  std::string name;  // "ground truth" or the label file
  std::vector<ReferenceFrame> frames;
};

// Every tip counts (occluded ones too, as in labels converted from it), 3D tips and held flags exact.
TipReference referenceFromGroundTruth(const GroundTruth& truth);
// Tips with v > 0; 3D tips absent; held, touching and seen from `truth` when given (frames it covers),
// else unknown.
TipReference referenceFromLabels(const FingertipLabels& labels, const std::string& name,
                                 const GroundTruth* truth = nullptr);

// Where the pixel error lies: when in the sequence a frame is, and what its tip does. Only the held
// frames are the physics' (Stages II-III run while the object is carried); the rest is Stage I's.
enum class HoldPhase { kBeforeHold, kHeld, kAfterHold, kUnknown };  // unknown: no held flag
enum class TipState { kTouchingSeen, kTouchingHidden, kFreeSeen, kFreeHidden, kAny };  // kAny: no ground truth
std::string holdPhaseName(HoldPhase phase);  // "before the hold", "held", "after a hold", "hold unknown"
std::string tipStateName(TipState state);    // "touching, seen", ..., "any tip"
struct ErrorShare {
  HoldPhase phase = HoldPhase::kUnknown;
  TipState tip = TipState::kAny;
  int tips = 0;           // labelled tip-frames in this bucket
  double share_px = 0.0;  // the bucket's errors summed over all labelled tips: the shares add up to mean_px_error
  double mean_px = 0.0;   // the bucket's own mean
};

struct ModeMetrics {
  std::string mode;
  int frames = 0;                          // frames with at least one labelled tip
  int tips = 0;                            // labelled tips evaluated
  double mean_px_error = 0.0;              // Table 1
  std::optional<double> mean_tip_error_mm; // where the reference has 3D tips
  double pck_auc = 0.0;                    // mean over tau = 0..50 px of the fraction of tips within tau
  std::array<double, 51> pck{};            // fraction within tau px
  // Table 2: held frames with fewer than two contacts / held frames. Held comes from the reference,
  // else from the results' object_carried flag; unknown when neither says.
  std::optional<double> implausible_ratio;
  int held_frames = 0;
  std::vector<int> frame_indices;          // evaluated frames
  std::vector<double> per_frame_px_error;  // mean over the frame's labelled tips
  // Non-empty buckets, ordered by phase then tip state. A frame is before the hold until the first
  // held frame, and after a hold when it is not held and an earlier one was.
  std::vector<ErrorShare> px_error_breakdown;
};

// The buckets any of the modes has, in the breakdown's order (rows of the tables of `hoi eval
// --breakdown` and of the evaluation panel), and a mode's share of one (nullptr: the mode has none).
using ErrorBucket = std::pair<HoldPhase, TipState>;
std::vector<ErrorBucket> errorBuckets(const std::vector<ModeMetrics>& modes);
const ErrorShare* findErrorShare(const ModeMetrics& mode, const ErrorBucket& bucket);

// Frames are matched by index. Throws InputError when no frame is shared.
ModeMetrics evaluateResults(const ResultSummary& results, const TipReference& reference, double contact_eps_m);

}  // namespace hoi
