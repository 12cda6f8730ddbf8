#pragma once
// Stage I and Stages II-III for one frame after another: the one loop behind `hoi run` (runTracker)
// and the workbench's live capture. The physics starts when the fused object is complete, waits
// while the tracker has lost the object or the hand (and for two frames after a lost object), and
// follows the tracker's model; its refined pose initialises the tracker's next frame (the paper's
// feedback; bl runs without).
#include <memory>

#include "io/frame.h"
#include "pipeline/physics_refiner.h"
#include "tracking/kinematic_tracker.h"

namespace hoi {

class TrackingPipeline {
 public:
  // Validates the options; throws InputError for a bad start pose.
  TrackingPipeline(const HandModel& hand, const RgbdCameraRig& cameras, double fps, const PipelineOptions& options,
                   RefinementMode mode, const HandPose& initial_theta, const Eigen::Isometry3d& initial_object_pose);

  // Throws InputError for a frame of the wrong size or one that shows no object to fuse.
  FrameResult process(const Frame& frame, double depth_scale_m);

  void forceObjectComplete() { tracker_.forceObjectComplete(); }
  // The hand restarted before the next frame (KinematicTracker::restartHand); the physics keeps its history.
  void restartHand(const HandPose& theta, const HandPose& theta_before) { tracker_.restartHand(theta, theta_before); }
  // A known object model instead of the fused one (KinematicTracker::useKnownObject); before the first frame.
  void useKnownObject(std::shared_ptr<const ObjectShape> object) { tracker_.useKnownObject(std::move(object)); }
  // The hand ICP's finger-pose prior (KinematicTracker::usePosePrior).
  void usePosePrior(std::shared_ptr<const HandPosePrior> prior) { tracker_.usePosePrior(std::move(prior)); }
  const KinematicTracker& tracker() const { return tracker_; }
  // The tracker's current object model (null before the first frame).
  std::shared_ptr<const ObjectShape> objectModel() const { return tracker_.sharedObjectModel(); }
  const KinematicEstimate& lastEstimate() const { return estimate_; }

  // The tracker's and the physics' state after the last frame, for a checkpoint (`hoi run
  // --resume`): a pipeline built with the same hand, cameras, options, mode, known object and
  // prior continues from restoreState as this one would have (the same frames, bit for bit).
  // restoreState throws InputError for a corrupt checkpoint or one of another kind of run.
  std::string saveState() const;
  void restoreState(const std::string& bytes, const std::string& where);

 private:
  std::unique_ptr<PhysicsRefiner> makeRefiner(const ObjectShape& model) const;
  // Hands the tracker's model to the refiner (a deformed one with its undeformed inertia).
  void useObjectModel(const ObjectShape& model);
  const HandModel& hand_;
  RgbdCameraRig cameras_;
  double fps_;
  PipelineOptions options_;
  RefinementMode mode_;
  KinematicTracker tracker_;
  std::shared_ptr<const ObjectShape> refiner_object_;  // declared before the refiner that refers to it
  std::unique_ptr<PhysicsRefiner> refiner_;
  KinematicEstimate estimate_;
  int frames_since_object_lost_ = 1000;
};

}  // namespace hoi
