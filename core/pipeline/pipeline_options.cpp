#include "pipeline/pipeline_options.h"

#include <cmath>

#include "io/error.h"

namespace hoi {

void PerturbationOptions::validate() const {
  auto check = [](double v, double lo, double hi, const char* name) { requireInRange(v, lo, hi, name); };
  check(joint_noise_rad, 0, 1, "perturb.joint_noise_rad");
  check(wrist_noise_m, 0, 0.1, "perturb.wrist_noise_m");
  check(wrist_rotation_noise_rad, 0, 1, "perturb.wrist_rotation_noise_rad");
  check(visible_convergence, 0, 1, "perturb.visible_convergence");
  check(occluded_prior_pull, 0, 1, "perturb.occluded_prior_pull");
  check(prior_flexion_rad, -1, 2, "perturb.prior_flexion_rad");
  check(occluded_drift_rad, 0, 1, "perturb.occluded_drift_rad");
  check(seen_tolerance_m, 0, 0.1, "perturb.seen_tolerance_m");
  check(jump_probability, 0, 1, "perturb.jump_probability");
  check(jump_rad, 0, 3, "perturb.jump_rad");
  check(object_noise_m, 0, 0.1, "perturb.object_noise_m");
  check(object_rotation_noise_rad, 0, 1, "perturb.object_rotation_noise_rad");
  check(pose_noise_correlation, 0, 1, "perturb.pose_noise_correlation");
  check(joint_noise_correlation, 0, 1, "perturb.joint_noise_correlation");
}

void PipelineOptions::validate() const {
  preprocess.validate();
  contact.validate();
  dynamics.validate();
  optimizer.validate();
  confidence.validate();
  slide.validate();
  ik.validate();
  eval.validate();
  calibrate.validate();
  perturb.validate();
  tracker.validate();
}

ParameterRegistry makeParameterRegistry(PipelineOptions& o) {
  ParameterRegistry r;
  r.addDouble("preprocess.min_depth_m", &o.preprocess.min_depth_m, 0.0, 10.0, "nearest depth kept (m)");
  r.addDouble("preprocess.max_depth_m", &o.preprocess.max_depth_m, 0.0, 20.0, "farthest depth kept (m)");
  r.addInt("preprocess.bilateral_radius_px", &o.preprocess.bilateral_radius_px, 0, 10, "bilateral window radius (px)");
  r.addDouble("preprocess.bilateral_sigma_space_px", &o.preprocess.bilateral_sigma_space_px, 0.1, 20.0, "bilateral spatial sigma (px)");
  r.addDouble("preprocess.bilateral_sigma_depth_m", &o.preprocess.bilateral_sigma_depth_m, 1e-4, 1.0, "bilateral range sigma (m)");
  registerOptions(r, "contact", o.contact);
  registerOptions(r, "dynamics", o.dynamics);
  registerOptions(r, "optimizer", o.optimizer);
  registerOptions(r, "confidence", o.confidence);
  registerOptions(r, "slide", o.slide);
  registerOptions(r, "ik", o.ik);
  registerOptions(r, "eval", o.eval);
  r.addInt("perturb.seed", &o.perturb.seed, 0, 1000000, "perturbed-gt: random seed");
  r.addDouble("perturb.joint_noise_rad", &o.perturb.joint_noise_rad, 0, 1, "perturbed-gt: white joint noise");
  r.addDouble("perturb.wrist_noise_m", &o.perturb.wrist_noise_m, 0, 0.1, "perturbed-gt: wrist translation noise");
  r.addDouble("perturb.wrist_rotation_noise_rad", &o.perturb.wrist_rotation_noise_rad, 0, 1, "perturbed-gt: wrist rotation noise");
  r.addDouble("perturb.visible_convergence", &o.perturb.visible_convergence, 0, 1, "perturbed-gt: pull of seen fingers to the truth a frame");
  r.addDouble("perturb.occluded_prior_pull", &o.perturb.occluded_prior_pull, 0, 1, "perturbed-gt: relaxation of hidden fingers to the open prior a frame");
  r.addDouble("perturb.prior_flexion_rad", &o.perturb.prior_flexion_rad, -1, 2, "perturbed-gt: the prior's mean flexion");
  r.addDouble("perturb.occluded_drift_rad", &o.perturb.occluded_drift_rad, 0, 1, "perturbed-gt: random-walk step of hidden fingers a frame");
  r.addDouble("perturb.seen_tolerance_m", &o.perturb.seen_tolerance_m, 0, 0.1, "perturbed-gt: depth margin in front of a sphere that still counts it seen");
  r.addBool("perturb.joints_seen_by_spheres", &o.perturb.joints_seen_by_spheres, "perturbed-gt: a finger joint is seen when a sphere it moves is seen (else: when the tip is)");
  r.addDouble("perturb.jump_probability", &o.perturb.jump_probability, 0, 1, "perturbed-gt: finger jump probability a frame");
  r.addDouble("perturb.jump_rad", &o.perturb.jump_rad, 0, 3, "perturbed-gt: size of a finger jump");
  r.addDouble("perturb.object_noise_m", &o.perturb.object_noise_m, 0, 0.1, "perturbed-gt: object translation noise");
  r.addDouble("perturb.object_rotation_noise_rad", &o.perturb.object_rotation_noise_rad, 0, 1, "perturbed-gt: object rotation noise");
  r.addDouble("perturb.pose_noise_correlation", &o.perturb.pose_noise_correlation, 0, 1,
              "perturbed-gt: frame-to-frame correlation of the wrist and object noise (0: white)");
  r.addDouble("perturb.joint_noise_correlation", &o.perturb.joint_noise_correlation, 0, 1,
              "perturbed-gt: frame-to-frame correlation of a seen finger joint's noise (0: white)");
  // Stage I (the depth tracker).
  TrackerOptions& t = o.tracker;
  r.addDouble("segment.roi_margin_m", &t.segment.roi_margin_m, 0.0, 0.5, "Stage I: margin of the hand and object regions of interest (m)");
  r.addDouble("segment.hand_band_m", &t.segment.hand_band_m, 0.001, 0.1, "Stage I: a point this near the predicted hand may be hand (m)");
  r.addDouble("segment.object_band_m", &t.segment.object_band_m, 0.0005, 0.1, "Stage I: a point whose fused distance is below this may be object (m)");
  r.addDouble("segment.support_band_m", &t.segment.support_band_m, 0.0, 0.05, "Stage I: table points within this of the fitted plane are background (m); 0: no plane");
  r.addDouble("segment.forearm_cut_m", &t.segment.forearm_cut_m, -1.0, 0.5,
              "Stage I: a point farther than this behind the predicted wrist, along the forearm, is arm, not hand (m); negative: no cut");
  r.addDouble("segment.forearm_band_m", &t.segment.forearm_band_m, 0.001, 0.2,
              "Stage I: behind the wrist, a point within this of the forearm capsule is arm, farther background (m)");
  r.addDouble("segment.hand_grow_step_m", &t.segment.hand_grow_step_m, 0.0, 0.1,
              "Stage I: the hand region grows over neighbouring pixels whose points are this near each other (m); 0: no growth");
  r.addBool("segment.grow_requires_skin", &t.segment.grow_requires_skin, "Stage I: with colour, the hand region grows only over skin-coloured pixels");
  r.addBool("segment.support_plane_any_tilt", &t.segment.support_plane_any_tilt,
            "Stage I: without a near-horizontal table the support plane is any plane holding a third of the points (a head-mounted camera)");
  r.addBool("segment.use_colour", &t.segment.use_colour, "Stage I: skin colour decides between hand and object");
  r.addInt("object_icp.max_iterations", &t.object_icp.max_iterations, 0, 200, "Stage I: object ICP iterations");
  r.addInt("object_icp.max_points", &t.object_icp.max_points, 10, 1000000, "Stage I: object points used by the ICP");
  r.addDouble("object_icp.huber_m", &t.object_icp.huber_m, 1e-5, 0.1, "Stage I: robust scale of the object ICP (m)");
  r.addDouble("object_icp.motion_prior_weight", &t.object_icp.motion_prior_weight, 0.0, 100.0, "Stage I: damping towards the predicted object pose");
  r.addDouble("object_icp.max_motion_m", &t.object_icp.max_motion_m, 0.001, 10.0, "Stage I: an object ICP result farther than this from the prediction is refused (m)");
  r.addDouble("object_icp.min_inlier_retention", &t.object_icp.min_inlier_retention, 0.0, 1.0, "Stage I: an object ICP result explaining fewer than this fraction of the points the prediction explained is refused");
  r.addDouble("object_icp.unobservable_ratio", &t.object_icp.unobservable_ratio, 0.0, 1.0, "Stage I: motion directions with less information than this fraction of the best keep the previous pose (0: off)");
  r.addInt("hand_icp.max_iterations", &t.hand_icp.max_iterations, 0, 200, "Stage I: hand LM iterations");
  r.addInt("hand_icp.max_points", &t.hand_icp.max_points, 10, 100000, "Stage I: hand points used by the articulated ICP");
  r.addDouble("hand_icp.data_weight", &t.hand_icp.data_weight, 0.0, 1e6, "Stage I: weight of the point-to-surface term");
  r.addDouble("hand_icp.data_huber_mm", &t.hand_icp.data_huber_mm, 0.1, 100.0, "Stage I: robust scale of the data term (mm)");
  r.addDouble("hand_icp.arm_weight", &t.hand_icp.arm_weight, 0.0, 1e6, "Stage I: weight of the arm-to-forearm term, relative to the data term");
  r.addDouble("hand_icp.arm_seen_from_m", &t.hand_icp.arm_seen_from_m, 0.0, 0.5, "Stage I: the arm term runs only when arm points lie this far up the arm from the wrist (m)");
  r.addInt("hand_icp.arm_seen_points", &t.hand_icp.arm_seen_points, 0, 100000, "Stage I: ... at least this many of them (0: always)");
  r.addInt("hand_icp.max_arm_points", &t.hand_icp.max_arm_points, 0, 100000, "Stage I: forearm points used by the arm term");
  r.addDouble("hand_icp.silhouette_weight", &t.hand_icp.silhouette_weight, 0.0, 1e6, "Stage I: weight of the model-to-silhouette term");
  r.addDouble("hand_icp.limit_weight", &t.hand_icp.limit_weight, 0.0, 1e8, "Stage I: weight of the joint limits");
  r.addDouble("hand_icp.temporal_weight", &t.hand_icp.temporal_weight, 0.0, 1e6, "Stage I: weight of the temporal smoothness");
  r.addDouble("hand_icp.pose_prior_weight", &t.hand_icp.pose_prior_weight, 0.0, 1e6, "Stage I: weight of the learned finger-pose prior (resources/hand_pose_prior.json; 0: off)");
  r.addInt("hand_icp.pose_prior_hidden_points", &t.hand_icp.pose_prior_hidden_points, 0, 100000, "Stage I: the prior moves only fingers with fewer hand points than this near them (the hidden ones)");
  r.addDouble("hand_icp.collision_weight", &t.hand_icp.collision_weight, 0.0, 1e6, "Stage I: weight of the finger-finger collision term");
  r.addDouble("hand_icp.penetration_weight", &t.hand_icp.penetration_weight, 0.0, 1e6, "Stage I: weight of the hand-object non-penetration term");
  r.addBool("hand_icp.penetration_in_hull", &t.hand_icp.penetration_in_hull,
            "Stage I: the non-penetration term asks the fused model's closed hull (unseen space behind it counts as inside), not only the voxels a view reached");
  r.addDouble("hand_icp.penetration_tolerance_mm", &t.hand_icp.penetration_tolerance_mm, 0.0, 100.0, "Stage I: overlap with the fused object that costs nothing (mm)");
  r.addInt("tsdf.resolution", &t.tsdf.resolution, 8, 512, "Stage I: TSDF voxels along a side");
  r.addDouble("tsdf.volume_size_m", &t.tsdf.volume_size_m, 0.02, 2.0, "Stage I: TSDF cube side (m)");
  r.addDouble("tsdf.truncation_m", &t.tsdf.truncation_m, 0.001, 0.1, "Stage I: TSDF truncation (m)");
  r.addDouble("tsdf.hidden_depth_m", &t.tsdf.hidden_depth_m, 0.0, 2.0, "Stage I: unseen space this far behind a seen object surface counts as object (m)");
  r.addDouble("tsdf.max_weight", &t.tsdf.max_weight, 1.0, 10000.0, "Stage I: TSDF weight cap");
  r.addBool("tracker.feedback_fingers_only", &t.feedback_fingers_only, "feed only the refined finger joints back to the tracker (false: the whole pose, as the paper)");
  r.addBool("tracker.temporal_prior_from_kinematics", &t.temporal_prior_from_kinematics, "the hand ICP's temporal term pulls towards the tracker's own last estimate (false: towards the fed-back pose)");
  r.addBool("tracker.hand_constant_velocity", &t.hand_constant_velocity, "the hand's prediction moves the wrist on by its last frame's motion (false: where the last frame left it)");
  r.addInt("tracker.hand_lost_points", &t.hand_lost_points, 0, 100000, "a frame with fewer hand points did not see the hand: it keeps its pose");
  r.addInt("tracker.reacquire_frames", &t.reacquire_frames, 0, 1000, "frames after a lost hand that re-acquire it: no temporal term, more iterations");
  r.addInt("tracker.reacquire_iterations", &t.reacquire_iterations, 0, 200, "hand ICP iterations of a re-acquiring frame");
  r.addDouble("tracker.health_band_m", &t.health_band_m, 0.001, 0.2, "tracking health: a hand point this near the model is explained; a model point with depth this far behind it is unsupported (m)");
  r.addDouble("tracker.min_explained_ratio", &t.min_explained_ratio, 0.0, 1.0, "tracking health: a frame whose model explains fewer of the hand points is lost");
  r.addDouble("tracker.max_unsupported_ratio", &t.max_unsupported_ratio, 0.0, 1.0, "tracking health: a frame with more of the model's visible points unsupported by depth is lost");
  r.addInt("tracker.max_tracking_width_px", &t.max_tracking_width_px, 0, 100000, "depth wider than this is tracked at a reduced resolution (an integer factor); 0: full resolution");
  r.addBool("tracker.recover", &t.recover, "a lost frame runs the automatic start around the last healthy palm");
  r.addInt("tracker.recovery_interval", &t.recovery_interval, 1, 100000, "recovery runs at most every this many frames");
  r.addInt("detect.rotation_hypotheses", &t.detect.rotation_hypotheses, 1, 64, "automatic start: turns of the palm about the arm tried");
  r.addInt("detect.fit_iterations", &t.detect.fit_iterations, 1, 200, "automatic start: hand ICP iterations per hypothesis");
  r.addInt("detect.coarse_iterations", &t.detect.coarse_iterations, 0, 200, "automatic start: > 0 fits each hypothesis this many iterations and only the two best to the end; 0: all fully");
  r.addDouble("detect.grow_step_m", &t.detect.grow_step_m, 0.001, 0.1, "automatic start: neighbouring points this near belong to one blob (m)");
  r.addDouble("detect.max_distance_m", &t.detect.max_distance_m, 0.1, 10.0, "automatic start: blobs farther from the camera are not the hand (m)");
  r.addDouble("detect.object_reach_m", &t.detect.object_reach_m, 0.0, 0.5, "automatic start: the object is the other blob nearest to the fitted hand, within this (m)");
  r.addDouble("detect.recovery_radius_m", &t.detect.recovery_radius_m, 0.01, 2.0, "recovery: the hand's blob must reach this near the last healthy palm (m)");
  r.addBool("calibrate.automatic", &o.calibrate.automatic,
            "hand calibration: hoi run fits the default hand's size by itself (no --hand, no hand model with the sequence)");
  r.addInt("calibrate.frames", &o.calibrate.frames, 1, 1000, "hand calibration: frames tracked per candidate size");
  r.addDouble("calibrate.max_scale_change", &o.calibrate.max_scale_change, 0.01, 0.4,
              "hand calibration: candidate length and width scales within 1 +- this");
  r.addInt("calibrate.steps", &o.calibrate.steps, 1, 20, "hand calibration: candidates on each side of 1, per scale");
  r.addDouble("calibrate.band_m", &o.calibrate.band_m, 0.001, 0.02,
              "hand calibration: a hand point this near the model is explained, a model point with depth this far behind unsupported (m)");
  r.addDouble("detect.seed_margin", &t.detect.seed_margin, 0.0, 2.0,
              "recovery: a fresh hypothesis replaces the tracked (or last healthy) pose, refitted on the same blob, only when its health score is higher by more than this");
  r.addInt("tracker.completion_window_frames", &t.completion.window_frames, 1, 100000, "object complete when the model grew little over this many frames");
  r.addDouble("tracker.completion_growth_ratio", &t.completion.growth_ratio, 0.0, 10.0, "... by less than this fraction");
  r.addInt("tracker.completion_min_frames", &t.completion.min_frames, 1, 100000, "... after at least this many fused frames");
  r.addInt("tracker.complete_at_frame", &t.completion.complete_at_frame, -1, 10000000, "force the object complete at this frame (-1: by the rule)");
  return r;
}

}  // namespace hoi
