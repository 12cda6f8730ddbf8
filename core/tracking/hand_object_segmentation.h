#pragma once
// Stage I segmentation of a depth frame into hand, object and background (paper Sec. 4.1; Zhang et
// al. 2021 use a network and a wristband, we use geometry and colour):
//  1. range gate (DepthPreprocessOptions) and region of interest: the predicted hand's bounding box
//     and the object volume's bounding sphere, grown by roi_margin_m; everything else is background;
//  2. the support plane (table), fitted once by RANSAC (near horizontal, else any plane that fills a
//     third of the view: support_plane_any_tilt): its points are neither hand nor object; within
//     support_band_m of it they are kInvalid (they may be the object's bottom, which fusion must not
//     carve), below it background;
//  3. model-based assignment: a point near the predicted hand surface is hand, a point the object
//     volume does not rule out (fused distance below object_band_m, or space no view has carved yet)
//     is object; where both could explain it, skin colour decides (the hand is skin, the object is
//     not), and without colour the nearer model wins. Before the first fusion the object is what
//     else lies within 0.75 of the volume's side of the initial object pose and is one surface with
//     the point nearest the pose (points within first_object_step_m of each other in space):
//     clutter and a second hand beside it are background, and a part the hand may cut off from it
//     says nothing (kInvalid);
//  4. the forearm cut: a point in the hand's region, behind the wrist (forearm_cut_m), not object and
//     nearer the forearm capsule than the hand is never hand: within forearm_band_m of the capsule
//     it is arm (kArm), farther background;
//  5. region growing: the hand is one surface, so from the points near the prediction its label
//     spreads over neighbouring pixels closer than hand_grow_step_m (and of skin colour), within the
//     hand's region of interest, never into object, table or arm. Fingers that moved farther than
//     hand_band_m since the last frame stay hand.
// Failure modes (docs/tracker.md): an object of skin colour without a better model; a hand that
// jumps farther than hand_band_m in a frame (its points become object or background); objects
// wider than the volume.
#include <optional>
#include <vector>
#include <Eigen/Core>
#include <opencv2/core/mat.hpp>

#include "geometry/camera.h"
#include "hand/hand_model.h"
#include "object/tsdf_volume.h"
#include "tracking/depth_preprocessing.h"

namespace hoi {

// A support plane spans at least this in both directions of the plane (the 5th to 95th percentile of
// its points): more than a hand (an open hand spans about 0.2 m), so that the palm or a flat object
// held before a camera that sees no table is never taken for one.
inline constexpr double kMinSupportPlaneExtentM = 0.25;

struct SegmentationOptions {
  double roi_margin_m = 0.05;
  double hand_band_m = 0.02;          // a point this near the predicted hand surface may be hand
  double object_band_m = 0.008;       // a point whose fused distance is below this may be object
  double support_band_m = 0.004;      // the table's points within this of its plane (wider eats the object's bottom)
  // Without a near-horizontal table, the support plane may be any plane holding a third of the
  // points (the table seen from above by a head-mounted camera).
  bool support_plane_any_tilt = true;  // dev: 52.2 -> 44.7 mm (docs/tracker.md)
  double support_min_extent_m = kMinSupportPlaneExtentM;  // a table is larger than a hand
  // The forearm is cut at the wrist: a point farther than this behind the wrist, along the
  // predicted forearm (HandModel::forearmJoint's -y), is arm, not hand. The sphere-mesh ends at the
  // wrist; arm points labelled hand pull the palm up the arm frame after frame. Negative: no cut.
  double forearm_cut_m = 0.0;  // dev: 94.7 -> 52.2 mm with the recovery seeds (docs/tracker.md)
  // Behind the cut, a point is arm when it lies within this of the forearm capsule (the hand
  // model's forearmRadiusM) and nearer to it than to the hand; farther, it is background (clutter).
  double forearm_band_m = 0.025;
  // The hand region grows from the points near the prediction to neighbouring pixels whose points
  // are within this (m) of each other; 0: no growth (only the band around the prediction is hand).
  double hand_grow_step_m = 0.008;
  // Before the first fusion, the object is the surface connected to its point nearest the initial
  // object pose through points within this (m) of each other; 0: every candidate.
  double first_object_step_m = 0.0;  // dev: off; 0.02 ties from the truth, costs 18 mm from the automatic start (docs/tracker.md)
  bool grow_requires_skin = true;  // with colour, the region grows only over skin
  bool use_colour = true;
  // Skin in YCrCb (the classic Chai-Ngan ranges, widened for rendered and indoor light).
  double skin_cr_min = 133, skin_cr_max = 180, skin_cb_min = 77, skin_cb_max = 135;
  static constexpr const char* kParameterStage = "segment";  // its parameters are segment.*
  template <class Self, class Fields> static void describe(Self& self, Fields& f) {
    f.real("roi_margin_m", self.roi_margin_m, 0.0, 0.5, "Stage I: margin of the hand and object regions of interest (m)");
    f.real("hand_band_m", self.hand_band_m, 0.001, 0.1, "Stage I: a point this near the predicted hand may be hand (m)");
    f.real("object_band_m", self.object_band_m, 0.0005, 0.1, "Stage I: a point whose fused distance is below this may be object (m)");
    f.real("support_band_m", self.support_band_m, 0.0, 0.05,
           "Stage I: table points within this of the fitted plane are background (m); 0: no plane");
    f.real("forearm_cut_m", self.forearm_cut_m, -1.0, 0.5,
           "Stage I: a point farther than this behind the predicted wrist, along the forearm, is arm, not hand (m); negative: no cut");
    f.real("forearm_band_m", self.forearm_band_m, 0.001, 0.2,
           "Stage I: behind the wrist, a point within this of the forearm capsule is arm, farther background (m)");
    f.real("hand_grow_step_m", self.hand_grow_step_m, 0.0, 0.1,
           "Stage I: the hand region grows over neighbouring pixels whose points are this near each other (m); 0: no growth");
    f.real("first_object_step_m", self.first_object_step_m, 0.0, 0.1,
           "Stage I: before the first fusion the object is the surface connected to its point nearest the initial pose "
           "through points this near each other (m); 0: everything near the pose");
    f.flag("grow_requires_skin", self.grow_requires_skin, "Stage I: with colour, the hand region grows only over skin-coloured pixels");
    f.flag("support_plane_any_tilt", self.support_plane_any_tilt,
           "Stage I: without a near-horizontal table the support plane is any plane holding a third of the points (a head-mounted camera)");
    f.real("support_min_extent_m", self.support_min_extent_m, 0.0, 5.0,
           "Stage I: the support plane spans at least this both ways (m), more than a hand: no table is fitted to a palm");
    f.flag("use_colour", self.use_colour, "Stage I: skin colour decides between hand and object");
    f.real("skin_cr_min", self.skin_cr_min, 0.0, 255.0, "Stage I: skin colour, least Cr (YCrCb)");
    f.real("skin_cr_max", self.skin_cr_max, 0.0, 255.0, "Stage I: skin colour, largest Cr (at least skin_cr_min)");
    f.real("skin_cb_min", self.skin_cb_min, 0.0, 255.0, "Stage I: skin colour, least Cb");
    f.real("skin_cb_max", self.skin_cb_max, 0.0, 255.0, "Stage I: skin colour, largest Cb (at least skin_cb_min)");
  }
  void validate() const;  // throws InputError naming "segment.<field>"
};

// Skin in YCrCb by the options' ranges (BGR pixel).
bool isSkinColour(const cv::Vec3b& bgr, const SegmentationOptions& options);
// The colour under a camera-frame point (the rig's depth-to-colour mapping): 1 skin, 0 not skin,
// -1 outside the colour image.
int skinAtPoint(const Eigen::Vector3f& p, const cv::Mat& colour, const RgbdCameraRig& cameras,
                const SegmentationOptions& options);

// A plane n.x + offset = 0 with n pointing towards the camera side.
struct SupportPlane {
  Eigen::Vector3f normal = Eigen::Vector3f::UnitY();
  float offset = 0.0f;
  float signedDistance(const Eigen::Vector3f& p) const { return normal.dot(p) + offset; }
};

// RANSAC (PCL) for the largest plane within 40 degrees of perpendicular to the camera's y axis,
// holding at least 10 % of the points and spanning min_extent_m both ways; none otherwise.
std::optional<SupportPlane> fitSupportPlane(const DepthPointCloud& cloud, double band_m,
                                            double min_extent_m = kMinSupportPlaneExtentM);
// The same for a plane of any orientation holding at least min_share of the points (a table seen
// from above by a head-mounted camera fills the view).
std::optional<SupportPlane> fitDominantPlane(const DepthPointCloud& cloud, double band_m, double min_share,
                                             double min_extent_m = kMinSupportPlaneExtentM);

// The table the tracker segments away and the physics takes gravity's direction from:
// fitSupportPlane, else (support_plane_any_tilt) fitDominantPlane with a third of the points.
std::optional<SupportPlane> fitTablePlane(const DepthPointCloud& cloud, const SegmentationOptions& options);

struct Segmentation {
  cv::Mat classes;                  // CV_8UC1 PixelClass per depth pixel
  std::vector<int> hand_points;     // indices into the cloud
  std::vector<int> object_points;
  std::vector<int> arm_points;
};

// colour (CV_8UC3 BGR, may be empty) with the rig's depth-to-colour mapping.
Segmentation segmentHandObject(const DepthPointCloud& cloud, const PinholeIntrinsics& depth_intrinsics,
                               const cv::Mat& colour, const RgbdCameraRig& cameras, const HandModel& hand,
                               const PosedHand& predicted_hand, const TsdfVolume& object_volume,
                               const Eigen::Isometry3d& predicted_object_pose, const std::optional<SupportPlane>& plane,
                               const SegmentationOptions& options);

}  // namespace hoi
