#pragma once
// Hand calibration (docs/tracker.md, "Hand calibration"): the size of the user's hand from the first
// frames of a sequence. A hand that is not the model's size leaves the fingertips centimetres off
// even where the wrist is right. The model is scaled (HandModel::scaled) by a length and a width
// factor; each candidate tracks the frames from the same start, and the one whose fits are best on
// average wins: one minus the hand points' mean distance to the model's surface (capped at
// calibrate.band_m, in bands), minus the share of the model the depth does not support within that
// band (HandHealth::unsupported_ratio). A hand too big floats over the background and wraps its
// points loosely, one too small leaves them off its surface. The length is searched first at the
// model's width, then the width at that length.
#include <string>
#include <vector>
#include <Eigen/Geometry>

#include "geometry/camera.h"
#include "hand/hand_model.h"
#include "io/frame.h"
#include "tracking/kinematic_tracker.h"

namespace hoi {

struct HandCalibrationOptions {
  // `hoi run` (and `hoi bench`, the workbench's apply) calibrate the tracker's hand by themselves
  // when it is the default hand (no --hand, no hand model with the sequence, as on a recording;
  // the benchmark's sequences bring one): chosen on the dev split (docs/tracker.md).
  bool automatic = true;
  int frames = 10;                // frames tracked per candidate (from the start frame on)
  double max_scale_change = 0.15;  // candidates within 1 +- this
  int steps = 3;                  // candidates on each side of 1, per factor
  double band_m = 0.004;          // the score's band (tighter than the tracker's health band)
  static constexpr const char* kParameterStage = "calibrate";  // its parameters are calibrate.*
  template <class Self, class Fields> static void describe(Self& self, Fields& f) {
    f.flag("automatic", self.automatic,
           "hand calibration: hoi run fits the default hand's size by itself (no --hand, no hand model with the sequence)");
    f.integer("frames", self.frames, 1, 1000, "hand calibration: frames tracked per candidate size");
    f.real("max_scale_change", self.max_scale_change, 0.01, 0.4, "hand calibration: candidate length and width scales within 1 +- this");
    f.integer("steps", self.steps, 1, 20, "hand calibration: candidates on each side of 1, per scale");
    f.real("band_m", self.band_m, 0.001, 0.02,
           "hand calibration: a hand point this near the model is explained, a model point with depth this far behind unsupported (m)");
  }
  void validate() const;          // throws InputError naming "calibrate.<field>"
};

struct HandSizeCandidate {
  double length_scale = 1.0, width_scale = 1.0;
  double score = 0.0;  // mean fit score over the frames (see above; a frame without the hand: -1)
};

struct HandCalibration {
  HandModel hand;  // the calibrated model (the input scaled)
  double length_scale = 1.0, width_scale = 1.0;
  double score = 0.0, unscaled_score = 0.0;  // of the winner and of the input's own size
  int frames = 0;
  std::vector<HandSizeCandidate> candidates;  // every candidate tried, in the order tried
  std::string summary() const;                // one line for the CLI
};

// frames: the calibration frames in order, the first at the start pose (start_theta and
// start_object_pose). The tracker runs with `tracker` (recovery off: it would compare other
// hypotheses, not sizes). Throws InputError when there are no frames or the hand is never seen.
HandCalibration calibrateHandSize(const HandModel& hand, const std::vector<Frame>& frames, double depth_scale_m,
                                  const RgbdCameraRig& cameras, const HandPose& start_theta,
                                  const Eigen::Isometry3d& start_object_pose, const DepthPreprocessOptions& preprocess,
                                  TrackerOptions tracker, const HandCalibrationOptions& options);

}  // namespace hoi
