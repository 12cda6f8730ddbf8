#pragma once
// Articulated sphere-mesh hand tracking of Stage I (Tagliasacchi et al. 2015, Tkach et al. 2016;
// paper Sec. 4.1): Levenberg-Marquardt over theta (28 DOF) on analytic Jacobians of
//   E = w_data E_data + w_sil E_sil + w_limit E_limit + w_temporal E_temporal + w_collision E_collision
//       + w_penetration E_penetration
//  E_data        point-to-surface: signed distance of each hand point to the sphere-mesh (mm, Huber);
//  E_sil         model-to-silhouette: the camera-facing point of each sphere that projects outside the
//                hand's mask (and is not hidden by something in front) is pulled to the nearest hand
//                pixel (pixels, distance transform);
//  E_limit       joint limits (radians beyond a bound; the step is also clamped into the limits);
//  E_temporal    stay near the previous frame's pose (radians, mm for the wrist translation);
//  E_collision   spheres of different fingers may not overlap (mm);
//  E_prior       the finger joints' Mahalanobis distance under the pose prior learned from recorded
//                hands (tracking/hand_pose_prior.h), minimised over the fingers no data holds only:
//                they follow the seen ones along the correlations of real hands;
//  E_arm         arm-to-forearm: the distance of each arm point (behind the wrist, see the
//                segmentation's forearm cut) to the forearm capsule (HandModel::forearmRadiusM along
//                the forearm joint's -y), mm, Huber. The arm fixes the wrist's position and the
//                forearm's direction where the palm alone leaves them loose;
//  E_penetration hand spheres may not enter the fused object deeper than a tolerance (mm, the TSDF at
//                the sphere centre; the fused model is a few mm off, and a hard term pushed fingers
//                resting on the box 10-15 mm off it on movebox, when the generated hand itself
//                sank up to 11 mm into the box; the tolerance was not chosen again since). With
//                penetration_in_hull the TSDF is the closed hull (unseen space behind the object
//                counts as inside): its unseen faces are a one-voxel step, a barrier to spheres
//                coming from outside, while deep inside it is flat and pushes nothing. Asking only
//                the voxels a view reached, the term never acted on the hidden fingers.
// Each term is normalised by its count, so that the weights are comparable.
#include <array>
#include <vector>
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <opencv2/core/mat.hpp>

#include "geometry/camera.h"
#include "hand/hand_model.h"
#include "object/tsdf_volume.h"
#include "tracking/hand_pose_prior.h"

namespace hoi {

struct HandIcpOptions {
  int max_iterations = 8;
  int max_points = 400;              // hand points used, spread evenly over those given
  double data_weight = 1.0;
  double data_huber_mm = 4.0;
  double arm_weight = 0.5;            // relative to data_weight, per arm point
  int max_arm_points = 200;
  // E_arm runs only when the arm is seen: at least arm_seen_points of the (subsampled) arm points
  // lie arm_seen_from_m or more up the arm from the wrist. Nearer, the wrist's own back passes the
  // forearm cut: a hand seen without its arm (the generated rotatebottle, a sphere-mesh render)
  // had the capsule dragged onto it (bl 26.7-33.3 px against 6.6 without the cut).
  double arm_seen_from_m = 0.03;
  int arm_seen_points = 20;
  double silhouette_weight = 0.01;   // per pixel; stronger pulls fingers into their neighbours' silhouettes (tests/core/tracking/hand_icp_test.cpp)
  double limit_weight = 100.0;
  double temporal_weight = 2.0;      // per mm of the wrist's translation, per radian of its turn
  // The temporal term counts a turn of the wrist's flexion or of a finger joint as the motion of a
  // point this far from the joint (mm per radian), so that a finger's pose weighs like the wrist's
  // position (docs/tracker.md, "One frame", 7). At 1 a radian weighs like a millimetre: a finger
  // the depth does not see is then held by nothing. The tracker uses 1 in a frame after one whose
  // fit was not healthy (the start, a lost frame).
  double temporal_joint_lever_mm = 20.0;
  double collision_weight = 1.0;
  double pose_prior_weight = 0.0;    // E_prior, per squared standard deviation (0: off)
  // E_prior moves only the fingers with fewer of the (subsampled) hand points nearest to them than
  // this (the hidden ones), given the others.
  int pose_prior_hidden_points = 20;
  double penetration_weight = 0.05;
  double penetration_tolerance_mm = 3.0;  // the fused model's own error: shallower overlaps are free
  bool penetration_in_hull = true;  // ask the fused hull (TsdfVolume::hullDistance), not only the voxels a view reached
  double initial_damping = 1e-3;     // LM lambda, relative to the diagonal
  static constexpr const char* kParameterStage = "hand_icp";  // its parameters are hand_icp.*
  template <class Self, class Fields> static void describe(Self& self, Fields& f) {
    f.integer("max_iterations", self.max_iterations, 0, 200, "Stage I: hand LM iterations");
    f.integer("max_points", self.max_points, 10, 100000, "Stage I: hand points used by the articulated ICP");
    f.real("data_weight", self.data_weight, 0.0, 1e6, "Stage I: weight of the point-to-surface term");
    f.real("data_huber_mm", self.data_huber_mm, 0.1, 100.0, "Stage I: robust scale of the data term (mm)");
    f.real("arm_weight", self.arm_weight, 0.0, 1e6, "Stage I: weight of the arm-to-forearm term, relative to the data term");
    f.real("arm_seen_from_m", self.arm_seen_from_m, 0.0, 0.5,
           "Stage I: the arm term runs only when arm points lie this far up the arm from the wrist (m)");
    f.integer("arm_seen_points", self.arm_seen_points, 0, 100000, "Stage I: ... at least this many of them (0: always)");
    f.integer("max_arm_points", self.max_arm_points, 0, 100000, "Stage I: forearm points used by the arm term");
    f.real("silhouette_weight", self.silhouette_weight, 0.0, 1e6, "Stage I: weight of the model-to-silhouette term");
    f.real("limit_weight", self.limit_weight, 0.0, 1e8, "Stage I: weight of the joint limits");
    f.real("temporal_weight", self.temporal_weight, 0.0, 1e6, "Stage I: weight of the temporal smoothness");
    f.real("temporal_joint_lever_mm", self.temporal_joint_lever_mm, 0.0, 1e4,
           "Stage I: the temporal term counts a turn of the wrist flexion or a finger joint as the motion of a point this far away (mm per radian)");
    f.real("pose_prior_weight", self.pose_prior_weight, 0.0, 1e6,
           "Stage I: weight of the learned finger-pose prior (resources/hand_pose_prior.json; 0: off)");
    f.integer("pose_prior_hidden_points", self.pose_prior_hidden_points, 0, 100000,
              "Stage I: the prior moves only fingers with fewer hand points than this near them (the hidden ones)");
    f.real("collision_weight", self.collision_weight, 0.0, 1e6, "Stage I: weight of the finger-finger collision term");
    f.real("penetration_weight", self.penetration_weight, 0.0, 1e6, "Stage I: weight of the hand-object non-penetration term");
    f.flag("penetration_in_hull", self.penetration_in_hull,
           "Stage I: the non-penetration term asks the fused model's closed hull (unseen space behind it counts as inside), not only the voxels a view reached");
    f.real("penetration_tolerance_mm", self.penetration_tolerance_mm, 0.0, 100.0,
           "Stage I: overlap with the fused object that costs nothing (mm)");
    f.real("initial_damping", self.initial_damping, 1e-9, 1e6, "Stage I: the hand LM's first lambda, relative to the diagonal");
  }
  void validate() const;  // throws InputError naming "hand_icp.<field>"
};

struct HandIcpInput {
  std::vector<Eigen::Vector3f> points;  // camera-frame hand points
  std::vector<Eigen::Vector3f> arm_points;  // camera-frame forearm points (may be empty)
  cv::Mat hand_mask;                    // CV_8UC1, non-zero where a pixel is hand (depth image size)
  cv::Mat depth_m;                      // CV_32FC1 (for the silhouette's occlusion test)
  PinholeIntrinsics intrinsics;
  const TsdfVolume* object = nullptr;   // may be null: no penetration term
  const HandPosePrior* pose_prior = nullptr;  // null: the shipped prior (E_prior runs only with a weight)
  Eigen::Isometry3d camera_from_object = Eigen::Isometry3d::Identity();
};

struct HandIcpResult {
  HandPose theta = HandPose::Zero();
  int iterations = 0;
  double energy_before = 0.0;
  double energy_after = 0.0;
  double data_rms_mm = 0.0;
  int points_used = 0;
  std::array<bool, kFingerCount> prior_fingers{};  // the fingers E_prior moved (the hidden ones)
};

// Nearest-hand-pixel lookup of E_sil: for every pixel the coordinates of the nearest mask pixel.
class NearestMaskPixel {
 public:
  explicit NearestMaskPixel(const cv::Mat& mask);  // CV_8UC1
  bool empty() const { return pixels_.empty(); }
  Eigen::Vector2f nearest(int u, int v) const;
 private:
  cv::Mat labels_;
  std::vector<Eigen::Vector2f> pixels_;
};

// The hand's tracking health of one frame (TrackerOptions, "Tracking health"): the share of hand
// points within band_m of the model's surface, and the share of the model's camera-facing sphere
// points under which the depth lies farther than band_m behind them or is missing.
struct HandHealth {
  double explained_ratio = 0.0;    // of the hand points
  double unsupported_ratio = 0.0;  // of the model's visible camera-facing sphere points
  int model_points = 0;            // sphere points that were not hidden behind something in front
  double score() const { return explained_ratio - unsupported_ratio; }  // what the automatic start ranks by
};
HandHealth measureHandHealth(const HandModel& hand, const PosedHand& posed, const std::vector<Eigen::Vector3f>& hand_points,
                             const cv::Mat& depth_m, const PinholeIntrinsics& intrinsics, double band_m);

HandIcpResult trackHand(const HandModel& hand, const HandPose& initial, const HandPose& previous,
                        const HandIcpInput& input, const HandIcpOptions& options);

}  // namespace hoi
