#pragma once
// The automatic start (docs/tracker.md, "Automatic start and recovery"): finds the hand and the
// object in one depth frame without a pose to start from and without a network.
//  1. candidates: points above the support plane (else above a plane holding a third of the points)
//     and nearer than max_distance_m; with colour, the
//     skin-coloured ones (where at least min_skin_points are skin);
//  2. depth-connected components of the candidates (8-neighbours closer than grow_step_m); the hand
//     is the largest (with colour) or the nearest to the camera of at least min_blob_points
//     (without), or, near a last good pose, the one with most points near its palm;
//  3. the arm's direction is the blob's principal axis; the arm is the end whose pixels lie nearer
//     the image border, the hand the other end;
//  4. hypotheses: the wrist a fraction of the hand length back from the hand's end, the palm turned
//     about the axis in rotation_hypotheses steps; each is fitted by the hand ICP (fit_iterations,
//     no temporal term; the blob behind the wrist as arm points) and scored by its tracking health
//     (explained minus unsupported, measureHandHealth); the best wins. With coarse_iterations each
//     gets that many and only the two best the rest (faster, and on dev worse: docs/tracker.md);
//     Recovery also fits its seeds (the tracked pose and the last healthy one) on the same blob;
//     a fresh hypothesis replaces the best seed only when it scores more than seed_margin higher
//     (a hand seen from its back scores alike turned over, and the track knows which side is up);
//  5. the object is the other component nearest to the fitted hand, within object_reach_m.
#include <optional>
#include <string>
#include <vector>
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <opencv2/core/mat.hpp>

#include "geometry/camera.h"
#include "hand/hand_model.h"
#include "tracking/depth_preprocessing.h"
#include "tracking/hand_icp.h"
#include "tracking/hand_object_segmentation.h"

namespace hoi {

struct HandDetectionOptions {
  double max_distance_m = 1.5;
  double above_plane_m = 0.01;   // candidates lie at least this above the support plane
  double grow_step_m = 0.012;
  int min_skin_points = 80;
  int min_blob_points = 60;
  int rotation_hypotheses = 8;
  int fit_iterations = 25;
  int coarse_iterations = 0;  // > 0: coarse to fine (see above); 0: every hypothesis fitted fully
  double object_reach_m = 0.25;
  int min_object_points = 30;
  double recovery_radius_m = 0.15;  // recovery: the blob must have points this near the last good palm
  double seed_margin = 0.25;        // recovery: a fresh hypothesis must beat the best seed by this score (dev)
  static constexpr const char* kParameterStage = "detect";  // its parameters are detect.*
  template <class Self, class Fields> static void describe(Self& self, Fields& f) {
    f.integer("rotation_hypotheses", self.rotation_hypotheses, 1, 64, "automatic start: turns of the palm about the arm tried");
    f.integer("fit_iterations", self.fit_iterations, 1, 200, "automatic start: hand ICP iterations per hypothesis");
    f.integer("coarse_iterations", self.coarse_iterations, 0, 200,
              "automatic start: > 0 fits each hypothesis this many iterations and only the two best to the end; 0: all fully");
    f.real("grow_step_m", self.grow_step_m, 0.001, 0.1, "automatic start: neighbouring points this near belong to one blob (m)");
    f.real("max_distance_m", self.max_distance_m, 0.1, 10.0, "automatic start: blobs farther from the camera are not the hand (m)");
    f.real("object_reach_m", self.object_reach_m, 0.0, 0.5,
           "automatic start: the object is the other blob nearest to the fitted hand, within this (m)");
    f.real("recovery_radius_m", self.recovery_radius_m, 0.01, 2.0, "recovery: the hand's blob must reach this near the last healthy palm (m)");
    f.real("seed_margin", self.seed_margin, 0.0, 2.0,
           "recovery: a fresh hypothesis replaces the tracked (or last healthy) pose, refitted on the same blob, only when its health score is higher by more than this");
    f.real("above_plane_m", self.above_plane_m, 0.0, 0.2, "automatic start: candidates lie at least this above the support plane (m)");
    f.integer("min_skin_points", self.min_skin_points, 1, 1000000, "automatic start: skin points a blob needs to count as skin-coloured");
    f.integer("min_blob_points", self.min_blob_points, 1, 1000000, "automatic start: points a blob needs to be the hand");
    f.integer("min_object_points", self.min_object_points, 1, 1000000, "automatic start: points a blob needs to be the object");
  }
  void validate() const;  // throws InputError naming "detect.<field>"
};

struct HandDetection {
  bool found = false;
  HandPose theta = HandPose::Zero();
  HandHealth health;
  double score() const { return health.score(); }  // of the best hypothesis, in [-1, 1]
  int blob_points = 0;
  bool used_colour = false;
  bool object_found = false;
  Eigen::Isometry3d object_pose = Eigen::Isometry3d::Identity();  // at the object points' centroid, camera axes
  int object_points = 0;
  bool from_seed = false;       // the winner is one of the seeds, refitted
  std::string summary() const;  // one line for the CLI: what was found and how sure
};

// near_palm (may be empty): recovery around a last good pose; seeds: poses fitted and scored
// beside the fresh hypotheses (recovery's tracked and last healthy poses). hand_icp: the tracker's
// ICP options (iterations and the temporal term are overridden).
HandDetection detectHand(const DepthPointCloud& cloud, const cv::Mat& depth_m, const cv::Mat& colour,
                         const RgbdCameraRig& cameras, const HandModel& hand, const std::optional<SupportPlane>& plane,
                         const SegmentationOptions& segment, const HandIcpOptions& hand_icp,
                         const HandDetectionOptions& options, const std::optional<Eigen::Vector3d>& near_palm = {},
                         const std::vector<HandPose>& seeds = {});

// The palm's centre of a posed hand (the mean of the palm's spheres: those the wrist flexion moves).
Eigen::Vector3d palmCentre(const HandModel& hand, const PosedHand& posed);

}  // namespace hoi
