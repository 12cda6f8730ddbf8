#pragma once
// Rigid object tracking of Stage I: point-to-plane ICP of the frame's object points against the
// fused model (paper Sec. 4.1, after KinectFusion). The model is an implicit surface, so the
// correspondence of a point is its projection along the TSDF gradient and the point-to-plane
// residual is the fused distance itself, d(W^-1 p) (Bylow et al. 2013). Hand points never enter.
#include <vector>
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "object/tsdf_volume.h"

namespace hoi {

struct ObjectIcpOptions {
  int max_iterations = 12;
  int max_points = 1500;             // object points used, spread evenly over those given
  double huber_m = 0.003;            // robust loss scale
  double max_residual_fraction = 0.9;  // points whose |d| exceeds this fraction of the truncation are outliers
  double min_update_m = 1e-5;        // stop when the step moves the object less than this
  // Levenberg damping of each step (per 100 inliers, in truncation units): keeps steps finite in
  // directions the points hardly constrain. It does not hold the pose at the prediction.
  double motion_prior_weight = 0.02;
  double max_motion_m = 0.05;        // a result farther than this from the prediction is refused (lost)
  // A result that explains fewer points than this fraction of those the prediction explained has
  // diverged and is refused; the prediction is kept. On the generated benchmark (fused models, bl,
  // three seeds of each sequence) a frame whose object stays on track keeps at least 0.89 of them;
  // the first steps of the divergences kept 0.78-0.81 (movebox seeds 2 and 3, frames 219 and 221,
  // with grasps that rest the fingers on the box) and 0.61 (seed 3, frame 210, before them).
  double min_inlier_retention = 0.85;
  // Directions of motion the points do not constrain (a bottle's turn about its axis) keep the
  // previous frame's pose instead of the constant-velocity prediction, which would carry a spurious
  // turn on frame after frame: those whose information is below this fraction of the best
  // constrained direction's (rotations measured as surface motion at the points' mean radius). 0: off.
  double unobservable_ratio = 1e-4;
  static constexpr const char* kParameterStage = "object_icp";  // its parameters are object_icp.*
  template <class Self, class Fields> static void describe(Self& self, Fields& f) {
    f.integer("max_iterations", self.max_iterations, 0, 200, "Stage I: object ICP iterations");
    f.integer("max_points", self.max_points, 10, 1000000, "Stage I: object points used by the ICP");
    f.real("huber_m", self.huber_m, 1e-5, 0.1, "Stage I: robust scale of the object ICP (m)");
    f.real("motion_prior_weight", self.motion_prior_weight, 0.0, 100.0, "Stage I: damping towards the predicted object pose");
    f.real("max_motion_m", self.max_motion_m, 0.001, 10.0,
           "Stage I: an object ICP result farther than this from the prediction is refused (m)");
    f.real("min_inlier_retention", self.min_inlier_retention, 0.0, 1.0,
           "Stage I: an object ICP result explaining fewer than this fraction of the points the prediction explained is refused");
    f.real("unobservable_ratio", self.unobservable_ratio, 0.0, 1.0,
           "Stage I: motion directions with less information than this fraction of the best keep the previous pose (0: off)");
    f.real("max_residual_fraction", self.max_residual_fraction, 0.1, 1.0,
           "Stage I: object points whose distance exceeds this fraction of the truncation are outliers");
    f.real("min_update_m", self.min_update_m, 0.0, 0.01, "Stage I: the object ICP stops when a step moves the object less (m)");
  }
  void validate() const;  // throws InputError naming "object_icp.<field>"
};

struct ObjectIcpResult {
  Eigen::Isometry3d camera_from_object = Eigen::Isometry3d::Identity();
  int iterations = 0;
  int inliers = 0;
  int initial_inliers = 0;  // at the prediction (the first iteration)
  double rms_m = 0.0;
  bool converged = false;
  // Refused: moved more than max_motion_m or diverged (min_inlier_retention); the prediction was kept.
  bool refused = false;
  // Lost: no points, or fewer than 12 the model explains. With `previous` given, its pose is kept
  // rather than the prediction: a constant-velocity prediction without data would carry the object
  // away frame after frame.
  bool lost = false;
  int held_directions = 0;  // unobservable directions set back to the previous pose
};

// points: camera-frame object points; initial: the predicted W^t; previous: W^{t-1}, whose pose the
// unobservable directions keep, and the whole pose when the object is lost (null: the prediction).
ObjectIcpResult trackObject(const std::vector<Eigen::Vector3f>& points, const TsdfVolume& model,
                            const Eigen::Isometry3d& initial, const ObjectIcpOptions& options,
                            const Eigen::Isometry3d* previous = nullptr);

}  // namespace hoi
