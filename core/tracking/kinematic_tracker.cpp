#include "tracking/kinematic_tracker.h"

#include <chrono>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "geometry/rigid_transform.h"
#include "base/error.h"
#include "object/distance_grid.h"
#include "object/fused_object_shape.h"
#include "base/option_fields.h"
#include "base/state_stream.h"

namespace hoi {
namespace {

double millisecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

void ObjectCompletionOptions::validate() const {
  checkOptionRanges(*this);
}

void TrackerOptions::validate() const {
  segment.validate();
  object_icp.validate();
  hand_icp.validate();
  tsdf.validate();
  completion.validate();
  detect.validate();
  nonrigid.validate();
  checkOptionRanges(*this);
}


KinematicTracker::KinematicTracker(const HandModel& hand, RgbdCameraRig cameras, DepthPreprocessOptions preprocess,
                                   TrackerOptions options)
    : hand_(hand), cameras_(std::move(cameras)), preprocessor_(preprocess), options_(std::move(options)) {
  options_.validate();
  cameras_.validate();
  sequence_depth_ = cameras_.depth;
  if (options_.max_tracking_width_px > 0 && sequence_depth_.width > options_.max_tracking_width_px)
    factor_ = (sequence_depth_.width + options_.max_tracking_width_px - 1) / options_.max_tracking_width_px;
  if (factor_ > 1) cameras_.depth = sequence_depth_.scaled(1.0 / factor_);
}

const cv::Mat& KinematicTracker::trackingDepth(const Frame& frame, double depth_scale_m) {
  if (frame.depth.cols != sequence_depth_.width || frame.depth.rows != sequence_depth_.height)
    throw InputError("depth frame " + std::to_string(frame.index), "has the wrong size", "check sequence.json");
  if (factor_ <= 1) return frame.depth;
  depthToMetresInto(frame.depth, depth_scale_m, preprocessor_.options(), full_metres_);
  reduced_depth_ = downsampleDepth(frame.depth, factor_);
  return reduced_depth_;
}

void KinematicTracker::initialise(const HandPose& theta, const Eigen::Isometry3d& camera_from_object) {
  if (!theta.allFinite()) throw InputError("initial theta", "holds NaN or infinity", "give a finite initial hand pose");
  validateRigid(camera_from_object, "initial object pose");
  theta_ = theta_previous_ = hand_.limits().clamp(theta);
  object_pose_ = object_pose_previous_ = camera_from_object;
  volume_.reset();
  model_.reset();
  complete_ = false;
  plane_fitted_ = false;
  plane_.reset();
  inside_history_.clear();
  frames_tracked_ = 0;
  reacquire_left_ = 0;
  wrist_step_.setZero();
  hand_lost_previous_ = false;
  last_healthy_theta_.reset();
  frames_since_recovery_ = 1000;
  initialised_ = true;
}

void KinematicTracker::feedback(const HandPose& refined_theta) {
  if (!refined_theta.allFinite()) return;
  const HandPose refined = hand_.limits().clamp(refined_theta);
  if (options_.feedback_fingers_only)
    theta_.tail<kHandDofCount - fingerDofBase(0)>() = refined.tail<kHandDofCount - fingerDofBase(0)>();
  else
    theta_ = refined;
}

void KinematicTracker::restartHand(const HandPose& theta, const HandPose& theta_before) {
  if (!theta.allFinite() || !theta_before.allFinite())
    throw InputError("restart theta", "holds NaN or infinity", "give finite hand poses");
  theta_ = theta_previous_ = hand_.limits().clamp(theta);
  wrist_step_ = theta_.head<6>() - hand_.limits().clamp(theta_before).head<6>();
  hand_lost_previous_ = false;
  reacquire_left_ = 0;
  last_healthy_theta_ = theta_;
}

cv::Mat KinematicTracker::handDepthMetres() const {
  const cv::Mat& depth = depthMetres();
  cv::Mat hand(depth.size(), CV_32FC1, cv::Scalar(0.0f));
  if (classes_.empty() || depth.empty()) return hand;
  cv::Mat mask = classes_ == static_cast<int>(PixelClass::kHand);
  if (mask.size() != depth.size()) cv::resize(mask, mask, depth.size(), 0.0, 0.0, cv::INTER_NEAREST);
  depth.copyTo(hand, mask);
  return hand;
}

void KinematicTracker::forceObjectComplete() {
  if (complete_ || !volume_) return;
  complete_ = true;
  rebuildModel();
}

void KinematicTracker::useKnownObject(std::shared_ptr<const ObjectShape> object) {
  if (frames_tracked_ > 0) throw InputError("known object model", "set after the first frame", "give it before tracking starts");
  if (object && object->mesh().empty()) throw InputError("known object model", "has no surface");
  if (object && options_.nonrigid.nonrigid)
    throw InputError("object.nonrigid", "deforms a fused model, not a known one (--object-model)",
                     "drop --object-model, or set object.nonrigid=false");
  known_object_ = std::move(object);
}

void KinematicTracker::rebuildModel() {
  TriangleMesh surface = volume_->extractSurface();
  if (surface.empty()) return;
  unseen_surface_fraction_ = volume_->unseenSurfaceFraction(surface);
  useSurface(std::move(surface));
}

void KinematicTracker::useSurface(TriangleMesh surface) {
  canonical_surface_ = std::move(surface);
  if (options_.nonrigid.nonrigid) {
    if (!deformation_)
      deformation_ = std::make_unique<DeformationGraph>(canonical_surface_.vertices, options_.nonrigid);
    else
      deformation_->extend(canonical_surface_.vertices);
    sampleMeshVertices(canonical_surface_, options_.nonrigid.max_points, &deformation_samples_, &deformation_normals_);
    updateBlends();
  }
  publishModel();
}

void KinematicTracker::updateBlends() {
  sample_blends_ = deformation_->blends(deformation_samples_);
  surface_blends_ = deformation_->blends(canonical_surface_.vertices);
}

void KinematicTracker::publishModel() {
  TriangleMesh surface = deformation_ ? deformation_->warpMesh(canonical_surface_, surface_blends_) : canonical_surface_;
  std::shared_ptr<const ObjectShape> nearest_vertex = makeFusedObjectShape(std::move(surface), volume_->voxelSizeM(), "fused");
  // The complete model is queried by the physics in every frame from now on: through a grid filled
  // as the queries reach it.
  model_ = complete_ && options_.distance_grid_margin_m > 0.0
               ? makeDistanceGridShape(std::move(nearest_vertex), volume_->voxelSizeM(), options_.distance_grid_margin_m)
               : std::move(nearest_vertex);
  model_changed_ = true;
}

std::vector<bool> KinematicTracker::objectSurfaceSeen() const {
  if (!model_) return {};
  const size_t n = model_->mesh().vertices.size();
  // The published mesh is the canonical surface's vertices (deformed, in the same order).
  if (!volume_ || model_ == known_object_ || canonical_surface_.vertices.size() != n) return std::vector<bool>(n, true);
  std::vector<bool> seen(n);
  float d;
  for (size_t i = 0; i < n; ++i) seen[i] = volume_->distance(canonical_surface_.vertices[i].cast<float>(), &d);
  return seen;
}

Eigen::Vector3d KinematicTracker::carryAlongSurface(const Eigen::Vector3d& y) const {
  return deformation_ ? Eigen::Vector3d(y + deformation_->motionSince(deformation_before_, y)) : y;
}

void KinematicTracker::trackDeformation(const std::vector<Eigen::Vector3f>& object_points, Eigen::Isometry3d* object_pose,
                                        const PosedHand& hand) {
  NonRigidInput input;
  input.model_points = deformation_samples_;
  input.model_normals = deformation_normals_;
  input.model_blends = sample_blends_;
  input.live_points = object_points;
  input.camera_from_object = *object_pose;
  for (size_t s = 0; s < hand.centres.size(); ++s) input.hand_spheres.push_back({hand.centres[s], hand_.spheres()[s].radius});
  solveDeformation(*deformation_, input, options_.nonrigid);
  // What of D is a rigid motion goes to W^t: D keeps only what bends.
  *object_pose = orthonormalized(*object_pose * deformation_->removeRigidPart());
}

namespace {

enum class SavedModel : std::uint8_t { kNone = 0, kKnown = 1, kFused = 2 };

void writePlane(StateWriter& out, const std::optional<SupportPlane>& plane) {
  out.write(plane.has_value());
  if (!plane) return;
  out.write(plane->normal);
  out.write(plane->offset);
}

std::optional<SupportPlane> readPlane(StateReader& in) {
  bool present = false;
  in.read(present);
  if (!present) return std::nullopt;
  SupportPlane plane;
  in.read(plane.normal);
  in.read(plane.offset);
  if (!plane.normal.allFinite() || std::abs(plane.normal.norm() - 1.0f) > 1e-3f || !std::isfinite(plane.offset))
    in.corrupt("the support plane");
  return plane;
}

}  // namespace

void KinematicTracker::saveState(StateWriter& out) const {
  out.write(std::string("tracker"));
  out.write(initialised_);
  out.write(complete_);
  out.write(theta_);
  out.write(theta_previous_);
  out.write(object_pose_);
  out.write(object_pose_previous_);
  out.write(volume_ != nullptr);
  if (volume_) volume_->saveState(out);
  const SavedModel saved = !model_ ? SavedModel::kNone : model_ == known_object_ ? SavedModel::kKnown : SavedModel::kFused;
  out.write(static_cast<std::uint8_t>(saved));
  if (saved == SavedModel::kFused) {
    out.writeEach(canonical_surface_.vertices);
    out.writeEach(canonical_surface_.faces);
  }
  out.write(unseen_surface_fraction_);
  writePlane(out, plane_);
  out.write(plane_fitted_);
  out.write(inside_history_);
  out.write(frames_tracked_);
  out.write(reacquire_left_);
  out.write(wrist_step_);
  out.write(hand_lost_previous_);
  out.write(last_healthy_theta_);
  out.write(frames_since_recovery_);
  out.write(deformation_ != nullptr);
  if (deformation_) {
    deformation_->saveState(out);
    out.write(static_cast<std::uint64_t>(deformation_before_.size()));
    for (const DeformationNode& g : deformation_before_) {
      out.write(g.rotation);
      out.write(g.translation);
    }
  }
}

void KinematicTracker::restoreState(StateReader& in) {
  in.expect(std::string("tracker"), "the tracker's section");
  in.read(initialised_);
  in.read(complete_);
  in.read(theta_);
  in.read(theta_previous_);
  in.read(object_pose_);
  in.read(object_pose_previous_);
  bool has_volume = false;
  in.read(has_volume);
  volume_.reset();
  if (has_volume) {
    volume_ = std::make_unique<TsdfVolume>(options_.tsdf, Eigen::Vector3d::Zero());
    volume_->restoreState(in);
  }
  std::uint8_t saved = 0;
  in.read(saved);
  model_.reset();
  deformation_.reset();
  canonical_surface_ = TriangleMesh();
  if (saved == static_cast<std::uint8_t>(SavedModel::kKnown)) {
    if (!known_object_) in.mismatch("a known object model (--object-model)");
    model_ = known_object_;
  } else if (saved == static_cast<std::uint8_t>(SavedModel::kFused)) {
    if (known_object_) in.mismatch("a known object model (--object-model)");
    if (!volume_) in.corrupt("a fused model without its volume");
    TriangleMesh surface;
    in.readEach(surface.vertices);
    in.readEach(surface.faces);
    surface.validate("the checkpoint's fused model");
    useSurface(std::move(surface));
  } else if (saved != static_cast<std::uint8_t>(SavedModel::kNone)) {
    in.corrupt("the object model's kind");
  }
  in.read(unseen_surface_fraction_);
  plane_ = readPlane(in);
  in.read(plane_fitted_);
  in.read(inside_history_);
  in.read(frames_tracked_);
  in.read(reacquire_left_);
  in.read(wrist_step_);
  in.read(hand_lost_previous_);
  in.read(last_healthy_theta_);
  in.read(frames_since_recovery_);
  bool has_deformation = false;
  in.read(has_deformation);
  if (has_deformation != (deformation_ != nullptr)) in.mismatch("object.nonrigid");
  if (has_deformation) {
    deformation_->restoreState(in);
    std::uint64_t before = 0;
    in.read(before);
    if (before > static_cast<std::uint64_t>(deformation_->nodeCount())) in.corrupt("the deformation before the last frame");
    deformation_before_.assign(deformation_->nodes().begin(), deformation_->nodes().begin() + static_cast<long>(before));
    for (DeformationNode& g : deformation_before_) {
      in.read(g.rotation);
      in.read(g.translation);
      if (!g.rotation.allFinite() || !g.translation.allFinite()) in.corrupt("the deformation before the last frame");
    }
    updateBlends();
    publishModel();
  }
  if (!theta_.allFinite() || !theta_previous_.allFinite() || !wrist_step_.allFinite() ||
      (last_healthy_theta_ && !last_healthy_theta_->allFinite()))
    in.corrupt("the hand poses");
  model_changed_ = false;
}

void KinematicTracker::updateCompletion(int frame_index) {
  inside_history_.push_back(volume_->observedInsideVoxelCount());
  const auto& o = options_.completion;
  if (o.complete_at_frame >= 0 && frame_index >= o.complete_at_frame) {
    complete_ = true;
    return;
  }
  const int n = static_cast<int>(inside_history_.size());
  if (n < o.min_frames || n <= o.window_frames) return;
  const double before = std::max(1, inside_history_[n - 1 - o.window_frames]);
  if ((inside_history_.back() - before) / before < o.growth_ratio) complete_ = true;
}

HandDetection KinematicTracker::detect(const Frame& frame, double depth_scale_m) {
  const DepthPointCloud& cloud = preprocessor_.process(trackingDepth(frame, depth_scale_m), depth_scale_m, cameras_.depth);
  const std::optional<SupportPlane> plane =
      fitSupportPlane(cloud, options_.segment.support_band_m, options_.segment.support_min_extent_m);
  return detectHand(cloud, preprocessor_.filteredDepthMetres(), frame.color, cameras_, hand_, plane, options_.segment,
                    options_.hand_icp, options_.detect);
}

KinematicEstimate KinematicTracker::track(const Frame& frame, double depth_scale_m) {
  if (!initialised_) throw InputError("tracker", "has no initial pose", "initialise it from a pose file or the ground truth");
  const auto start = std::chrono::steady_clock::now();
  KinematicEstimate estimate;
  model_changed_ = false;

  auto step = std::chrono::steady_clock::now();
  const DepthPointCloud& cloud = preprocessor_.process(trackingDepth(frame, depth_scale_m), depth_scale_m, cameras_.depth);
  const cv::Mat& depth_m = preprocessor_.filteredDepthMetres();
  estimate.preprocess_ms = millisecondsSince(step);

  // Prediction: the object at constant velocity; the hand where the last frame (or the physics) left
  // it, its wrist moved on by the last frame's motion.
  const Eigen::Isometry3d predicted_object =
      frames_tracked_ == 0 ? object_pose_ : orthonormalized(object_pose_ * object_pose_previous_.inverse() * object_pose_);
  HandPose predicted_theta = theta_, predicted_previous = theta_previous_;
  if (options_.hand_constant_velocity) {
    predicted_theta.head<6>() += wrist_step_;
    predicted_previous.head<6>() += wrist_step_;
    predicted_theta = hand_.limits().clamp(predicted_theta);
    predicted_previous = hand_.limits().clamp(predicted_previous);
  }
  const PosedHand predicted_hand = hand_.pose(predicted_theta);

  step = std::chrono::steady_clock::now();
  if (!plane_fitted_) {
    plane_ = fitTablePlane(cloud, options_.segment);
    plane_fitted_ = true;
  }
  if (!volume_ && known_object_) {
    // Centre the volume on the model's bounding box and fill it from the model's distance.
    Eigen::AlignedBox3d box;
    for (const Eigen::Vector3d& v : known_object_->mesh().vertices) box.extend(v);
    volume_ = std::make_unique<TsdfVolume>(options_.tsdf, box.center());
    const ObjectShape& shape = *known_object_;
    volume_->fillFromSignedDistance([&shape](const Eigen::Vector3d& p) { return shape.signedDistance(p); });
    complete_ = true;
    model_ = known_object_;
    model_changed_ = true;
  }
  if (!volume_) {
    // Centre the volume on the first frame's object points (the object's origin need not be its middle).
    volume_ = std::make_unique<TsdfVolume>(options_.tsdf, Eigen::Vector3d::Zero());
    const Segmentation first = segmentHandObject(cloud, cameras_.depth, frame.color, cameras_, hand_, predicted_hand,
                                                 *volume_, predicted_object, plane_, options_.segment);
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    for (int i : first.object_points) centre += predicted_object.inverse() * cloud.points[i].cast<double>();
    if (!first.object_points.empty()) {
      centre /= static_cast<double>(first.object_points.size());
      volume_ = std::make_unique<TsdfVolume>(options_.tsdf, centre);
    }
  }
  const Segmentation segmentation = segmentHandObject(cloud, cameras_.depth, frame.color, cameras_, hand_, predicted_hand,
                                                      *volume_, predicted_object, plane_, options_.segment);
  classes_ = segmentation.classes;
  estimate.segment_ms = millisecondsSince(step);
  estimate.hand_points = static_cast<int>(segmentation.hand_points.size());
  estimate.object_points = static_cast<int>(segmentation.object_points.size());

  step = std::chrono::steady_clock::now();
  Eigen::Isometry3d object_pose = predicted_object;
  bool object_refused = false;
  std::vector<Eigen::Vector3f> object_points;
  object_points.reserve(segmentation.object_points.size());
  for (int i : segmentation.object_points) object_points.push_back(cloud.points[i]);
  if (volume_->integratedFrames() > 0) {
    const ObjectIcpResult icp = trackObject(object_points, *volume_, predicted_object, options_.object_icp, &object_pose_);
    object_pose = icp.camera_from_object;
    estimate.object_rms_mm = 1000.0 * icp.rms_m;
    object_refused = icp.refused || icp.lost;
    estimate.object_lost = icp.lost;
  }
  estimate.object_ms = millisecondsSince(step);

  // object.nonrigid: the deformation D on top of W^t (object/deformation_graph.h), from the last
  // frame's D, against the same object points, with the predicted hand's spheres kept out.
  step = std::chrono::steady_clock::now();
  const bool deforms = deformation_ && !object_refused && !object_points.empty();
  if (deformation_) deformation_before_ = deformation_->nodes();
  if (deforms) trackDeformation(object_points, &object_pose, predicted_hand);
  if (deformation_) estimate.object_deformation_mm = 1000.0 * deformation_->maxNodeDisplacementM();
  estimate.deformation_ms = millisecondsSince(step);

  step = std::chrono::steady_clock::now();
  if (!complete_ && !object_refused) {  // a pose the ICP did not confirm would smear the model
    if (deformation_) {  // fused where the camera sees W^t D(x)
      const DeformationGraph& graph = *deformation_;
      volume_->integrate(depth_m, classes_, cameras_.depth, object_pose, [&graph](const Eigen::Vector3d& x) { return graph.warp(x); });
    } else {
      volume_->integrate(depth_m, classes_, cameras_.depth, object_pose);
    }
    updateCompletion(frame.index);
    // The physics' model: the first frame's surface (for the contact distances while the physics
    // waits), then the complete one (extraction and its search tree take tens of milliseconds);
    // with a deformation graph also every graph_grow_frames frames, for the graph to grow onto.
    const bool grow = deformation_ && (frames_tracked_ + 1) % options_.nonrigid.graph_grow_frames == 0;
    if (complete_ || model_ == nullptr || grow) rebuildModel();
  }
  // The deformed model for the physics, unless the rebuild above made it already.
  if (deforms && !model_changed_) publishModel();
  estimate.fusion_ms = millisecondsSince(step);

  step = std::chrono::steady_clock::now();
  HandIcpInput input;
  input.points.reserve(segmentation.hand_points.size());
  for (int i : segmentation.hand_points) input.points.push_back(cloud.points[i]);
  for (int i : segmentation.arm_points) input.arm_points.push_back(cloud.points[i]);
  input.hand_mask = classes_ == static_cast<int>(PixelClass::kHand);
  input.depth_m = depth_m;
  input.intrinsics = cameras_.depth;
  input.object = volume_.get();
  input.pose_prior = pose_prior_.get();
  input.camera_from_object = object_pose;
  // Start from where the physics left the hand; the temporal prior is the tracker's own last
  // estimate (or the start, see TrackerOptions::temporal_prior_from_kinematics).
  const HandPose& prior = options_.temporal_prior_from_kinematics ? predicted_previous : predicted_theta;
  HandIcpResult hand;
  estimate.hand_lost = static_cast<int>(input.points.size()) < options_.hand_lost_points;
  if (estimate.hand_lost) {
    hand.theta = theta_;  // nothing to fit: the priors alone would only pull it about
    reacquire_left_ = options_.reacquire_frames;
  } else {
    HandIcpOptions icp_options = options_.hand_icp;
    // The temporal term holds the fingers (hand_icp.temporal_joint_lever_mm) only where the last
    // frame's fit was healthy: after the start or a lost frame the fingers are a guess, and held
    // there they do not find the data (docs/tracker.md, "One frame", 7).
    const bool last_fit_healthy = last_healthy_theta_ && *last_healthy_theta_ == theta_previous_;
    if (!last_fit_healthy) icp_options.temporal_joint_lever_mm = 1.0;
    if (reacquire_left_ > 0) {
      // The hand moved on while it was not seen: the last estimate is no prior for where it is now.
      icp_options.temporal_weight = 0.0;
      icp_options.max_iterations = std::max(icp_options.max_iterations, options_.reacquire_iterations);
      --reacquire_left_;
    }
    hand = trackHand(hand_, predicted_theta, prior, input, icp_options);
  }
  // Across a lost frame the step is not one frame's motion: the next prediction starts from rest.
  if (estimate.hand_lost || hand_lost_previous_)
    wrist_step_.setZero();
  else
    wrist_step_ = hand.theta.head<6>() - theta_previous_.head<6>();
  hand_lost_previous_ = estimate.hand_lost;
  if (!estimate.hand_lost) {
    estimate.hand_health =
        measureHandHealth(hand_, hand_.pose(hand.theta), input.points, depth_m, cameras_.depth, options_.health_band_m);
    auto unhealthy = [&](const HandHealth& h) {
      return h.explained_ratio < options_.min_explained_ratio || h.unsupported_ratio > options_.max_unsupported_ratio;
    };
    estimate.hand_tracking_lost = unhealthy(estimate.hand_health);
    ++frames_since_recovery_;
    if (estimate.hand_tracking_lost && options_.recover && frames_since_recovery_ >= options_.recovery_interval) {
      // Recovery: the automatic start around the last healthy palm (or anywhere, before there was one).
      frames_since_recovery_ = 0;
      // The tracked fit and the last healthy pose compete with the fresh hypotheses on the same blob.
      std::vector<HandPose> seeds = {hand.theta};
      std::optional<Eigen::Vector3d> last_healthy_palm;
      if (last_healthy_theta_) {
        seeds.push_back(*last_healthy_theta_);
        last_healthy_palm = palmCentre(hand_, hand_.pose(*last_healthy_theta_));
      }
      const HandDetection found = detectHand(cloud, depth_m, frame.color, cameras_, hand_, plane_, options_.segment,
                                             options_.hand_icp, options_.detect, last_healthy_palm, seeds);
      if (found.found && !unhealthy(found.health) && found.score() > estimate.hand_health.score()) {
        hand.theta = found.theta;
        estimate.hand_health = found.health;
        estimate.hand_tracking_lost = false;
        estimate.hand_recovered = !found.from_seed;  // a seed refitted on the blob is the track kept
        hand_lost_previous_ = true;  // no wrist velocity across the jump
        wrist_step_.setZero();
      }
    }
    if (!estimate.hand_tracking_lost) last_healthy_theta_ = hand.theta;
  }
  estimate.hand_ms = millisecondsSince(step);
  estimate.hand_rms_mm = hand.data_rms_mm;

  theta_previous_ = hand.theta;
  theta_ = hand.theta;
  // A refused or lost object restarts from rest: the next prediction does not carry on a velocity
  // the data did not confirm.
  object_pose_previous_ = object_refused ? object_pose : object_pose_;
  object_pose_ = object_pose;
  ++frames_tracked_;

  estimate.theta = hand.theta;
  estimate.object_pose = object_pose;
  estimate.object_complete = complete_;
  estimate.model_changed = model_changed_;
  estimate.total_ms = millisecondsSince(start);
  return estimate;
}

}  // namespace hoi
