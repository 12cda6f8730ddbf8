#pragma once
// Stage I of the paper (Sec. 4.1; Zhang et al. 2021 without GPUs or a network), one frame at a time:
//   preprocess depth -> predict hand and object -> segment hand / object / background ->
//   object ICP against the fused TSDF -> (object.nonrigid: the deformation graph's solve) -> fuse the
//   frame into the TSDF (until the model is complete) -> articulated hand ICP (with the object for
//   non-penetration).
// The physics' refined pose of frame t is handed back with feedback() and initialises frame t+1.
#include <memory>
#include <optional>
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <opencv2/core/mat.hpp>

#include "geometry/camera.h"
#include "hand/hand_model.h"
#include "io/frame.h"
#include "object/deformation_graph.h"
#include "object/object_shape.h"
#include "object/tsdf_volume.h"
#include "tracking/depth_preprocessing.h"
#include "tracking/hand_detection.h"
#include "tracking/hand_icp.h"
#include "tracking/hand_object_segmentation.h"
#include "tracking/object_icp.h"

namespace hoi {

class StateWriter;
class StateReader;

// When the fused object counts as complete and the physics may start (docs/tracker.md): the
// number of voxels observed inside the object grew by less than growth_ratio over window_frames
// (after at least min_frames fused frames), or frame complete_at_frame was reached (forced; -1 off,
// 0 = at once). After completion the model is frozen (the paper's static model S).
struct ObjectCompletionOptions {
  int window_frames = 20;
  double growth_ratio = 0.02;
  int min_frames = 20;
  int complete_at_frame = -1;
  static constexpr const char* kParameterStage = "tracker";  // its parameters are tracker.*
  template <class Self, class Fields> static void describe(Self& self, Fields& f) {
    f.integer("completion_window_frames", self.window_frames, 1, 100000, "object complete when the model grew little over this many frames");
    f.real("completion_growth_ratio", self.growth_ratio, 0.0, 10.0, "... by less than this fraction");
    f.integer("completion_min_frames", self.min_frames, 1, 100000, "... after at least this many fused frames");
    f.integer("complete_at_frame", self.complete_at_frame, -1, 10000000, "force the object complete at this frame (-1: by the rule)");
  }
  void validate() const;  // throws InputError naming "tracker.<field>"
};

struct TrackerOptions {
  SegmentationOptions segment;
  ObjectIcpOptions object_icp;
  HandIcpOptions hand_icp;
  TsdfOptions tsdf;
  ObjectCompletionOptions completion;
  NonRigidOptions nonrigid;  // object.*: the deformation graph on top of the rigid object motion
  // The paper feeds the whole refined pose back. The wrist, though, is seen by a thousand points
  // while the tip IK moves it by millimetres a frame to reach its targets; fed back, those steps
  // accumulate (movebox: the wrist 47 mm off after 150 frames of cso). true: only the finger joints
  // are fed back.
  bool feedback_fingers_only = false;
  // The hand ICP starts from the fed-back pose; its temporal term pulls towards the tracker's own
  // previous estimate (true) or towards that start (false). With false the IK's corrections of
  // hidden fingers, which no data contradicts, accumulate frame after frame.
  bool temporal_prior_from_kinematics = false;
  // The hand's prediction moves the wrist (DOFs 0-5) on by its last frame's motion, as the object's
  // does at constant velocity; false: the hand starts where the last frame left it.
  bool hand_constant_velocity = true;
  // A frame with fewer hand points than this did not see the hand (a sensor dropout, the hand out
  // of view): the hand keeps its pose. The reacquire_frames frames after it re-acquire the hand:
  // their temporal term would pull towards that stale pose, so it is off, and the hand ICP runs
  // reacquire_iterations.
  int hand_lost_points = 30;
  int reacquire_frames = 3;
  int reacquire_iterations = 60;
  // Tracking health (docs/tracker.md): after the hand ICP, the share of hand points within
  // health_band_m of the model's surface (explained), and the share of the model's camera-facing
  // sphere points under which the depth lies farther than health_band_m behind them or is missing
  // (unsupported: the model floats where the camera sees past it). A frame with explained below
  // min_explained_ratio or unsupported above max_unsupported_ratio is lost.
  double health_band_m = 0.01;
  double min_explained_ratio = 0.5;
  double max_unsupported_ratio = 0.5;
  // Recovery: a lost frame runs the automatic start (detectHand) around the last healthy palm;
  // a hypothesis healthier than the tracked fit replaces it. The tracked and the last healthy poses
  // are refitted beside the fresh hypotheses as seeds, which win ties (detect.seed_margin). At most
  // every recovery_interval frames.
  HandDetectionOptions detect;
  // Depth wider than this is tracked at a reduced resolution (an integer factor: 640x480 at
  // 320x240); results stay 3D and in the sequence's own pixels. 0: always the full resolution.
  int max_tracking_width_px = 320;
  bool recover = true;
  int recovery_interval = 3;
  // Once the model is complete, the physics queries it through a distance grid at the TSDF voxel
  // (object/distance_grid.h) that reaches this far beyond the surface: a query costs a trilinear
  // lookup instead of a k-d tree search. 0: no grid. Chosen on dev (docs/method.md).
  double distance_grid_margin_m = 0.06;
  // Its own fields; the nested options describe theirs.
  static constexpr const char* kParameterStage = "tracker";  // its parameters are tracker.*
  template <class Self, class Fields> static void describe(Self& self, Fields& f) {
    f.flag("feedback_fingers_only", self.feedback_fingers_only,
           "feed only the refined finger joints back to the tracker (false: the whole pose, as the paper)");
    f.flag("temporal_prior_from_kinematics", self.temporal_prior_from_kinematics,
           "the hand ICP's temporal term pulls towards the tracker's own last estimate (false: towards the fed-back pose)");
    f.flag("hand_constant_velocity", self.hand_constant_velocity,
           "the hand's prediction moves the wrist on by its last frame's motion (false: where the last frame left it)");
    f.integer("hand_lost_points", self.hand_lost_points, 0, 100000, "a frame with fewer hand points did not see the hand: it keeps its pose");
    f.integer("reacquire_frames", self.reacquire_frames, 0, 1000, "frames after a lost hand that re-acquire it: no temporal term, more iterations");
    f.integer("reacquire_iterations", self.reacquire_iterations, 0, 200, "hand ICP iterations of a re-acquiring frame");
    f.real("health_band_m", self.health_band_m, 0.001, 0.2,
           "tracking health: a hand point this near the model is explained; a model point with depth this far behind it is unsupported (m)");
    f.real("min_explained_ratio", self.min_explained_ratio, 0.0, 1.0, "tracking health: a frame whose model explains fewer of the hand points is lost");
    f.real("max_unsupported_ratio", self.max_unsupported_ratio, 0.0, 1.0,
           "tracking health: a frame with more of the model's visible points unsupported by depth is lost");
    f.integer("max_tracking_width_px", self.max_tracking_width_px, 0, 100000,
              "depth wider than this is tracked at a reduced resolution (an integer factor); 0: full resolution");
    f.flag("recover", self.recover, "a lost frame runs the automatic start around the last healthy palm");
    f.integer("recovery_interval", self.recovery_interval, 1, 100000, "recovery runs at most every this many frames");
    f.real("distance_grid_margin_m", self.distance_grid_margin_m, 0.0, 0.5,
           "the complete object model's distance grid reaches this far beyond its surface (m); 0: no grid, k-d tree queries");
  }
  void validate() const;
};



struct KinematicEstimate {
  HandPose theta = HandPose::Zero();
  Eigen::Isometry3d object_pose = Eigen::Isometry3d::Identity();  // W^t
  bool object_complete = false;
  bool model_changed = false;      // objectModel() is new since the last frame
  int hand_points = 0;
  int object_points = 0;
  double hand_rms_mm = 0.0;
  double object_rms_mm = 0.0;
  bool object_lost = false;  // the object ICP had fewer than 12 points the model explains: W^t is W^{t-1}
  bool hand_lost = false;    // fewer than tracker.hand_lost_points hand points: theta^t is theta^{t-1}
  HandHealth hand_health;
  bool hand_tracking_lost = false;  // seen, but the fit is unhealthy (TrackerOptions::min_explained_ratio, ...)
  bool hand_recovered = false;      // the automatic start replaced an unhealthy fit in this frame
  // object.nonrigid: the largest displacement D(g) - g among the deformation graph's nodes (0 for a
  // rigid object).
  double object_deformation_mm = 0.0;
  double preprocess_ms = 0.0, segment_ms = 0.0, object_ms = 0.0, deformation_ms = 0.0, fusion_ms = 0.0, hand_ms = 0.0,
         total_ms = 0.0;
};

class KinematicTracker {
 public:
  KinematicTracker(const HandModel& hand, RgbdCameraRig cameras, DepthPreprocessOptions preprocess, TrackerOptions options);

  // The first frame's hand pose and object pose W^0 (canonical -> camera). The volume is centred on
  // the first frame's object points (or on W^0's origin when there are none).
  void initialise(const HandPose& theta, const Eigen::Isometry3d& camera_from_object);
  bool initialised() const { return initialised_; }

  // The automatic start on one frame (detectHand on its preprocessed depth, support plane and colour).
  HandDetection detect(const Frame& frame, double depth_scale_m);

  // Tracks one frame (depth in raw units, scale in metres per unit). Throws InputError for a frame
  // of the wrong size or before initialise().
  KinematicEstimate track(const Frame& frame, double depth_scale_m);
  // The refined pose of the last frame (the paper's feedback); the next frame starts from it.
  void feedback(const HandPose& refined_theta);
  // The hand's state as if the frame before had been tracked to `theta` and the one before that to
  // `theta_before` (the wrist's prediction moves on by their difference); the object's state and
  // the fused model stay. `hoi run --init truth-each-frame` restarts every frame from the truth so
  // that one frame's fit is measured without the drift of the frames before.
  void restartHand(const HandPose& theta, const HandPose& theta_before);
  // Declares the object model complete now (the GUI's and CLI's "force").
  void forceObjectComplete();
  // A known object model (a scan or CAD mesh in the object's canonical frame, the frame the initial
  // object pose places) instead of fusion: the TSDF is filled from its distance, the model is
  // complete from the first frame, and objectModel() is this shape. Call before the first frame;
  // initialise() keeps it.
  void useKnownObject(std::shared_ptr<const ObjectShape> object);
  bool usesKnownObject() const { return known_object_ != nullptr; }
  // The finger-pose prior of the hand ICP (E_prior, with hand_icp.pose_prior_weight > 0); null: the
  // shipped one (tracking/hand_pose_prior.h).
  void usePosePrior(std::shared_ptr<const HandPosePrior> prior) { pose_prior_ = std::move(prior); }

  bool objectComplete() const { return complete_; }
  // The fused surface as an ObjectShape for the physics (rebuilt while fusing, see track()); null
  // before the first frame. With object.nonrigid, the surface deformed by this frame's D (still in
  // the canonical frame, so that W^t places it live); it is new in every frame.
  const ObjectShape* objectModel() const { return model_.get(); }
  // The same model, shared: whoever keeps it (the physics, the workbench) keeps it alive.
  std::shared_ptr<const ObjectShape> sharedObjectModel() const { return model_; }
  const TsdfVolume* volume() const { return volume_.get(); }
  // object.nonrigid: the deformation graph (null before the first model, and for a rigid object) and
  // the undeformed fused surface it deforms.
  const DeformationGraph* deformation() const { return deformation_.get(); }
  const TriangleMesh& canonicalSurface() const { return canonical_surface_; }
  // Where the last frame's deformation moved a point y of the model before it (canonical, deformed
  // as it was): y + D^t(y) - D^{t-1}(y) (y itself for a rigid object). Eq. 13's T^(f) follows it.
  Eigen::Vector3d carryAlongSurface(const Eigen::Vector3d& y) const;
  // Per vertex of objectModel()'s mesh: whether a view has reached it, as against the hull's guessed
  // faces (TsdfVolume::unseenSurfaceFraction). Every vertex of a known model counts as seen.
  std::vector<bool> objectSurfaceSeen() const;
  // TsdfVolume::unseenSurfaceFraction of the current fused model (0 for a known one).
  double objectUnseenSurfaceFraction() const { return unseen_surface_fraction_; }
  // The last frame in metres, unfiltered, at the sequence's own resolution (the physics' Eq. 12).
  // The table (or other dominant plane) fitted to the first tracked frame, if one was found.
  const std::optional<SupportPlane>& supportPlane() const { return plane_; }
  const cv::Mat& depthMetres() const { return factor_ > 1 ? full_metres_ : preprocessor_.depthMetres(); }
  // depthMetres() where the last frame's segmentation saw the hand, 0 elsewhere (Eq. 12 with
  // ConfidenceOptions::hand_points_only).
  cv::Mat handDepthMetres() const;
  // The depth camera the tracker works in: the sequence's, or reduced (max_tracking_width_px).
  // filteredDepthMetres and pixelClasses are in its pixels.
  const PinholeIntrinsics& trackingIntrinsics() const { return cameras_.depth; }
  const cv::Mat& filteredDepthMetres() const { return preprocessor_.filteredDepthMetres(); }
  const cv::Mat& pixelClasses() const { return classes_; }

  // Everything the next frame depends on, for a checkpoint (base/state_stream.h, `hoi run
  // --resume`): the poses and their history, the fused volume and model, the support plane, the
  // completion and health counters. The hand, cameras, options, known object and pose prior are
  // the caller's to give again; restoreState throws InputError when the checkpoint was tracked
  // with or without a known object where this tracker is not, or is corrupt.
  void saveState(StateWriter& out) const;
  void restoreState(StateReader& in);

 private:
  // The physics' model of an extracted surface (the distance grid around it once complete); with
  // object.nonrigid the deformation graph grows onto it.
  void useSurface(TriangleMesh surface);
  // model_ from the canonical surface through the current deformation.
  void publishModel();
  // The deformation's solve; the rigid part it found moves W^t (object_pose).
  void trackDeformation(const std::vector<Eigen::Vector3f>& object_points, Eigen::Isometry3d* object_pose,
                        const PosedHand& hand);
  void rebuildModel();
  void updateCompletion(int frame_index);

  // The frame at the tracking resolution (the raw depth reduced, its full-resolution metres kept).
  const cv::Mat& trackingDepth(const Frame& frame, double depth_scale_m);

  const HandModel& hand_;
  PinholeIntrinsics sequence_depth_;  // the sequence's depth camera
  int factor_ = 1;                    // sequence pixels per tracking pixel
  RgbdCameraRig cameras_;             // the depth camera at the tracking resolution
  cv::Mat reduced_depth_, full_metres_;
  DepthPreprocessor preprocessor_;
  TrackerOptions options_;
  bool initialised_ = false;
  bool complete_ = false;
  HandPose theta_ = HandPose::Zero();            // the pose the next frame starts from
  HandPose theta_previous_ = HandPose::Zero();   // the tracker's own estimate of the frame before
  Eigen::Isometry3d object_pose_ = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d object_pose_previous_ = Eigen::Isometry3d::Identity();
  std::unique_ptr<TsdfVolume> volume_;
  std::shared_ptr<const ObjectShape> model_;
  TriangleMesh canonical_surface_;                   // the fused surface model_ shows (deformed)
  std::unique_ptr<DeformationGraph> deformation_;    // object.nonrigid
  std::vector<DeformationNode> deformation_before_;  // its nodes before the last frame's solve
  std::vector<Eigen::Vector3d> deformation_samples_, deformation_normals_;  // of canonical_surface_
  std::vector<NodeBlend> sample_blends_, surface_blends_;  // theirs and the surface's vertices' in the graph
  void updateBlends();
  std::shared_ptr<const ObjectShape> known_object_;  // set: no fusion
  std::shared_ptr<const HandPosePrior> pose_prior_;  // null: the shipped prior
  bool model_changed_ = false;
  double unseen_surface_fraction_ = 0.0;
  std::optional<SupportPlane> plane_;
  bool plane_fitted_ = false;
  std::vector<int> inside_history_;  // observedInsideVoxelCount per fused frame
  int frames_tracked_ = 0;
  int reacquire_left_ = 0;  // frames still to re-acquire the hand after it was lost
  Eigen::Matrix<double, 6, 1> wrist_step_ = Eigen::Matrix<double, 6, 1>::Zero();  // last frame's wrist motion
  bool hand_lost_previous_ = false;
  std::optional<HandPose> last_healthy_theta_;  // recovery searches around its palm and refits it as a seed
  int frames_since_recovery_ = 1000;
  cv::Mat classes_;
};

}  // namespace hoi
