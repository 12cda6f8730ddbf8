#include "pipeline/tracking_pipeline.h"

#include <algorithm>

#include "base/error.h"
#include "base/state_stream.h"

namespace hoi {

TrackingPipeline::TrackingPipeline(const HandModel& hand, const RgbdCameraRig& cameras, double fps,
                                   const PipelineOptions& options, RefinementMode mode, const HandPose& initial_theta,
                                   const Eigen::Isometry3d& initial_object_pose)
    : hand_(hand), cameras_(cameras), fps_(fps), options_(options), mode_(mode),
      tracker_(hand, cameras, options.preprocess, options.tracker) {
  options_.validate();
  tracker_.initialise(initial_theta, initial_object_pose);
}

std::unique_ptr<PhysicsRefiner> TrackingPipeline::makeRefiner(const ObjectShape& model) const {
  auto refiner = std::make_unique<PhysicsRefiner>(hand_, model, options_, mode_, fps_, cameras_);
  // A head-mounted camera looks down: +y of the camera is not down, the table's normal is up.
  if (const std::optional<SupportPlane>& plane = tracker_.supportPlane()) refiner->useSupportPlane(plane->normal.cast<double>());
  return refiner;
}

void TrackingPipeline::useObjectModel(const ObjectShape& model) {
  // A deformed model (object.nonrigid) keeps the undeformed surface's mass properties.
  if (tracker_.deformation()) {
    refiner_->setObjectModel(model, tracker_.canonicalSurface());
    refiner_->setSurfaceMotion([this](const Eigen::Vector3d& y) { return tracker_.carryAlongSurface(y); });
  } else {
    refiner_->setObjectModel(model);
  }
}

FrameResult TrackingPipeline::process(const Frame& frame, double depth_scale_m) {
  estimate_ = tracker_.track(frame, depth_scale_m);
  const std::shared_ptr<const ObjectShape> model = tracker_.sharedObjectModel();
  if (!model)
    throw InputError("frame " + std::to_string(frame.index), "shows no object to fuse", "check the initial object pose");
  if (model != refiner_object_) {
    refiner_object_ = model;
    if (!refiner_) refiner_ = makeRefiner(*model);
    useObjectModel(*model);
  }
  // Eq. 4's finite differences over W^{t-2}, W^{t-1}, W^t must not span a lost object's jump back:
  // the physics waits while the object or the hand is lost and for two frames after the object was.
  frames_since_object_lost_ = estimate_.object_lost ? 0 : std::min(frames_since_object_lost_ + 1, 1000);
  const bool tracked = !estimate_.hand_lost && frames_since_object_lost_ > 2;
  // The confidence (Eq. 12) counts the raw depth points the segmentation labels as hand
  // (ConfidenceOptions::hand_points_only), or every raw point.
  const cv::Mat confidence_depth = options_.confidence.hand_points_only ? tracker_.handDepthMetres() : tracker_.depthMetres();
  FrameResult result = refiner_->process(frame.index, estimate_.theta, estimate_.object_pose, confidence_depth,
                                         estimate_.object_complete && tracked);
  result.kinematic_ms = estimate_.total_ms;
  result.object_lost = estimate_.object_lost;
  result.hand_lost = estimate_.hand_lost;
  result.hand_explained_ratio = estimate_.hand_health.explained_ratio;
  result.hand_unsupported_ratio = estimate_.hand_health.unsupported_ratio;
  result.lost = estimate_.hand_lost || estimate_.hand_tracking_lost || estimate_.object_lost;
  result.recovered = estimate_.hand_recovered;
  result.object_deformation_mm = estimate_.object_deformation_mm;
  if (const DeformationGraph* graph = tracker_.deformation(); graph && !graph->empty())
    result.object_deformation = std::make_shared<const DeformationSnapshot>(graph->snapshot());
  // The refined pose initialises the next frame (the paper's feedback); bl keeps its own.
  if (mode_ != RefinementMode::kBaseline && result.physics_active) tracker_.feedback(result.theta);
  return result;
}

std::string TrackingPipeline::saveState() const {
  StateWriter out;
  out.write(std::string("hoi-tracking-pipeline/2"));
  out.write(static_cast<std::int32_t>(mode_));
  tracker_.saveState(out);
  out.write(frames_since_object_lost_);
  out.write(refiner_ != nullptr);
  if (refiner_) refiner_->saveState(out);
  return out.bytes();
}

void TrackingPipeline::restoreState(const std::string& bytes, const std::string& where) {
  StateReader in(bytes, where);
  in.expect(std::string("hoi-tracking-pipeline/2"), "the format");
  in.expect(static_cast<std::int32_t>(mode_), "the mode");
  tracker_.restoreState(in);
  in.read(frames_since_object_lost_);
  bool has_refiner = false;
  in.read(has_refiner);
  refiner_object_.reset();
  refiner_.reset();
  if (has_refiner) {
    refiner_object_ = tracker_.sharedObjectModel();
    if (!refiner_object_) in.corrupt("physics without an object model");
    refiner_ = makeRefiner(*refiner_object_);
    useObjectModel(*refiner_object_);
    refiner_->restoreState(in);
  }
  if (!in.atEnd()) in.corrupt("bytes after the state");
}

}  // namespace hoi
