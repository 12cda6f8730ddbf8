#pragma once
// Every parameter of the pipeline, grouped by stage, and the registry that names them.
#include <string>

#include "physics/physics_options.h"
#include "physics/tip_ik.h"
#include "pipeline/parameter_registry.h"
#include "tracking/depth_preprocessing.h"

namespace hoi {

// Imitation of a depth tracker's typical failures on sequences with ground truth ("perturbed-gt"
// kinematics). Angles in radians, lengths in metres; random walks are AR(1) with the given decay.
struct PerturbationOptions {
  int seed = 1;
  double joint_noise_rad = 0.01;          // white noise on every finger joint
  double wrist_noise_m = 0.0015;          // white noise on the wrist translation
  double wrist_rotation_noise_rad = 0.01;
  double occluded_lift_rad = 0.2;         // occluded fingers open by up to this much (tips drift off the surface)
  double occluded_drift_rad = 0.08;       // random-walk scale of occluded fingers' abduction and flexion (tangential drift)
  double drift_decay = 0.97;              // AR(1) factor of the drifts, per frame
  double jump_probability = 0.01;         // per finger and frame: a finger jumps
  double jump_rad = 0.25;                 // flexion offset of a jump, decaying with drift_decay
  double object_noise_m = 0.0008;         // object pose noise (the object tracker is good)
  double object_rotation_noise_rad = 0.005;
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
  void validate() const;
};

// Binds every field of `options` (which must outlive the registry) under "stage.field".
ParameterRegistry makeParameterRegistry(PipelineOptions& options);

}  // namespace hoi
