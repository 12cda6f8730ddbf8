#pragma once
// The metrics (docs/benchmarks.md, "Reading the report") where the ground truth is exact, beyond the tips:
// the object pose error, the force and torque the contacts leave unexplained (the residuals of Eqs.
// 6-8), how deep the hand sinks into the true object, and how far loaded contacts slide over it
// (what Eqs. 13-14 are meant to prevent).
#include <optional>
#include <string>

#include "hand/hand_model.h"
#include "object/object_shape.h"
#include "pipeline/results_io.h"
#include "io/ground_truth.h"

namespace hoi {

struct PhysicalMetrics {
  std::string mode;  // the results' mode, or "ground truth" for the reference's own figures
  int frames = 0;    // frames shared with the ground truth
  // Mean over the frames of |t - t_gt| of W and of the angle of R_gt^T R (none for the reference).
  std::optional<double> object_translation_error_mm, object_rotation_error_deg;
  // Over the frames where the physics ran: the median |sum F + m g - m dv/dt| (N) and torque residual
  // (N m) of the optimised contacts. None when the physics ran in no frame (bl) or for the reference.
  int physics_frames = 0;
  std::optional<double> median_residual_force_n, median_residual_torque_nm;
  // The deepest hand sphere of each frame inside the true object at the true pose (0 when none
  // enters), in mm: mean over the frames and the largest. None without an object or a hand model.
  std::optional<double> mean_penetration_mm, max_penetration_mm;
  // Tips whose ground-truth contact is loaded in two consecutive frames: how far the tip's sphere
  // centre moved in the object's frame (the results' own W) from one to the next, mean mm per such
  // tip-frame. None when no contact is loaded twice in a row.
  int loaded_tip_frames = 0;
  std::optional<double> mean_loaded_slide_mm;
};

// `object` (the sequence's true object, canonical frame) and `hand` (the sphere-mesh the results'
// theta poses: the results' own hand_model where they hold one, else this) may be null: no
// penetration then. Frames are matched by index; throws InputError when
// none is shared.
PhysicalMetrics evaluatePhysicalAccuracy(const ResultSummary& results, const GroundTruth& truth,
                                         const ObjectShape* object, const HandModel* hand);
// The ground truth's own penetration and slide, for scale (a recorded hand may sink into its object;
// the generated scenarios keep theirs outside, and their loaded contacts do not slide).
PhysicalMetrics groundTruthPhysicalAccuracy(const GroundTruth& truth, const ObjectShape* object, const HandModel* hand);

}  // namespace hoi
