#pragma once
// Every parameter of the pipeline, grouped by stage, and the registry that names them.
#include <string>

#include "physics/physics_options.h"
#include "physics/tip_ik.h"
#include "pipeline/parameter_registry.h"
#include "tracking/depth_preprocessing.h"
#include "tracking/hand_calibration.h"
#include "tracking/kinematic_tracker.h"

namespace hoi {

// Imitation of a depth tracker on sequences with ground truth ("perturbed-gt" kinematics), seeded.
// Like an articulated ICP tracker it starts each frame from the previous result (the refined pose
// when the physics runs: the paper's feedback) and: locks the finger joints the depth constrains onto
// the truth (with noise), leaves the others without data, so they random-walk (tangential drift)
// and relax towards the hand prior's open pose (tips leave the surface: missing contacts), and now
// and then lets a finger jump. A joint is constrained when a sphere it moves is seen in the frame's
// depth (a tip hidden behind the object while its finger's base is seen keeps most of its finger
// on the data, as the depth tracker's does). Angles in radians, lengths in metres.
struct PerturbationOptions {
  int seed = 1;
  // The three noise magnitudes are calibrated to the depth tracker's errors on the generated sequences
  // (its wrist 0.5-1.2 mm off, its seen tips 1.0-1.4 mm; docs/method.md): a third of the first ones.
  double joint_noise_rad = 0.0033;          // noise on every finger joint (white) and wrist joint (correlated)
  double wrist_noise_m = 0.0005;            // noise on the wrist translation (standard deviation)
  double wrist_rotation_noise_rad = 0.0033;
  double visible_convergence = 0.6;         // fraction of the way to the truth a seen finger moves a frame
  double occluded_prior_pull = 0.01;        // fraction of the way to the prior's mean pose a hidden finger relaxes a frame
  double prior_flexion_rad = 0.4;           // the prior's mean flexion of every finger joint
  double occluded_drift_rad = 0.006;        // random-walk step of hidden fingers' abduction and flexion a frame
  double seen_tolerance_m = 0.006;          // a sphere is seen when nothing at its centre's depth pixel is nearer than its front surface by more
  bool joints_seen_by_spheres = true;       // false: a finger is seen exactly when its tip is (ground truth's tips_visible)
  double jump_probability = 0.003;          // per finger and frame: a finger jumps
  double jump_rad = 0.25;                   // flexion offset of a jump
  double object_noise_m = 0.0008;           // object pose noise (the object tracker is good)
  double object_rotation_noise_rad = 0.005;
  double pose_noise_correlation = 0.99;     // frame-to-frame correlation of the wrist and object noise (0: white)
  double joint_noise_correlation = 0.95;    // ... of a seen finger joint's noise (0: white)
  static constexpr const char* kParameterStage = "perturb";  // its parameters are perturb.*
  template <class Self, class Fields> static void describe(Self& self, Fields& f) {
    f.integer("seed", self.seed, 0, 1000000, "perturbed-gt: random seed");
    f.real("joint_noise_rad", self.joint_noise_rad, 0, 1, "perturbed-gt: white joint noise");
    f.real("wrist_noise_m", self.wrist_noise_m, 0, 0.1, "perturbed-gt: wrist translation noise");
    f.real("wrist_rotation_noise_rad", self.wrist_rotation_noise_rad, 0, 1, "perturbed-gt: wrist rotation noise");
    f.real("visible_convergence", self.visible_convergence, 0, 1, "perturbed-gt: pull of seen fingers to the truth a frame");
    f.real("occluded_prior_pull", self.occluded_prior_pull, 0, 1, "perturbed-gt: relaxation of hidden fingers to the open prior a frame");
    f.real("prior_flexion_rad", self.prior_flexion_rad, -1, 2, "perturbed-gt: the prior's mean flexion");
    f.real("occluded_drift_rad", self.occluded_drift_rad, 0, 1, "perturbed-gt: random-walk step of hidden fingers a frame");
    f.real("seen_tolerance_m", self.seen_tolerance_m, 0, 0.1, "perturbed-gt: depth margin in front of a sphere that still counts it seen");
    f.flag("joints_seen_by_spheres", self.joints_seen_by_spheres,
           "perturbed-gt: a finger joint is seen when a sphere it moves is seen (else: when the tip is)");
    f.real("jump_probability", self.jump_probability, 0, 1, "perturbed-gt: finger jump probability a frame");
    f.real("jump_rad", self.jump_rad, 0, 3, "perturbed-gt: size of a finger jump");
    f.real("object_noise_m", self.object_noise_m, 0, 0.1, "perturbed-gt: object translation noise");
    f.real("object_rotation_noise_rad", self.object_rotation_noise_rad, 0, 1, "perturbed-gt: object rotation noise");
    f.real("pose_noise_correlation", self.pose_noise_correlation, 0, 1,
           "perturbed-gt: frame-to-frame correlation of the wrist and object noise (0: white)");
    f.real("joint_noise_correlation", self.joint_noise_correlation, 0, 1,
           "perturbed-gt: frame-to-frame correlation of a seen finger joint's noise (0: white)");
  }
  void validate() const;
};

struct PipelineOptions {
  DepthPreprocessOptions preprocess;
  ContactStatusOptions contact;
  ObjectDynamicsOptions dynamics;
  ContactOptimizerOptions optimizer;
  ConfidenceOptions confidence;
  SlidePreventionOptions slide;
  TipIkOptions ik;
  ContactEvaluationOptions eval;
  PerturbationOptions perturb;
  TrackerOptions tracker;  // Stage I: segment.*, object_icp.*, hand_icp.*, tsdf.*, tracker.*
  HandCalibrationOptions calibrate;  // `hoi calibrate-hand`, `hoi bench --calibrate-hand`
  void validate() const;
};

// Binds every field of `options` (which must outlive the registry) under "stage.field".
ParameterRegistry makeParameterRegistry(PipelineOptions& options);

}  // namespace hoi
