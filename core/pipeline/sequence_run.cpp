#include "pipeline/sequence_run.h"

#include <algorithm>
#include <nlohmann/json.hpp>

#include "geometry/rigid_transform.h"
#include "base/error.h"
#include "base/json_io.h"
#include "base/state_stream.h"
#include "object/distance_grid.h"
#include "object/fused_object_shape.h"
#include "pipeline/perturbed_ground_truth.h"
#include "pipeline/tracking_pipeline.h"
#include "physics/tip_ik.h"
#include "tracking/depth_preprocessing.h"
#include "tracking/hand_object_segmentation.h"
#include "tracking/kinematic_tracker.h"

namespace hoi {

std::unique_ptr<ObjectShape> loadObjectModel(const std::filesystem::path& folder, const GroundTruth& truth) {
  if (truth.object_name == "box" || truth.object_name == "bottle" || truth.object_name == "toy")
    return makeObjectByName(truth.object_name);
  if (truth.object_mesh_file.empty())
    throw InputError((folder / "ground_truth.json").string(), "names no object mesh", "the physics needs the object model");
  return makeMeshShape(loadTriangleMesh(folder / truth.object_mesh_file), truth.object_name);
}

PerturbedGtInputs loadPerturbedGtInputs(const std::filesystem::path& folder) {
  PerturbedGtInputs inputs;
  inputs.source = std::make_unique<SequenceFolderSource>(folder);
  const std::filesystem::path gt_path = folder / "ground_truth.json";
  if (!std::filesystem::exists(gt_path))
    throw InputError(gt_path.string(), "missing", "perturbed-gt kinematics need a generated sequence (hoi synth --scenario ...)");
  inputs.truth = readGroundTruth(gt_path);
  if (inputs.truth.hand_model_file.empty())
    throw InputError(gt_path.string(), "names no hand model", "perturbed-gt needs the sphere-mesh hand (hand.json)");
  inputs.hand = std::make_unique<HandModel>(HandModel::load(folder / inputs.truth.hand_model_file));
  inputs.object = loadObjectModel(folder, inputs.truth);
  return inputs;
}

namespace {

// Frames begin..total of a run, each by process(i): the checkpoints and the cancel of `control`.
template <class Process, class SaveState>
std::vector<FrameResult> runFrames(std::vector<FrameResult> results, int total, const RunControl& control,
                                   Process process, SaveState save_state) {
  results.reserve(total);
  const int every = control.checkpoint_every_frames;
  for (int i = static_cast<int>(results.size()); i < total; ++i) {
    if (control.cancel && control.cancel->load()) {
      if (control.checkpoint) control.checkpoint(results, save_state());
      break;
    }
    results.push_back(process(i));
    if (control.progress) control.progress(i + 1, total);
    if (control.checkpoint && every > 0 && (i + 1) % every == 0 && i + 1 < total) control.checkpoint(results, save_state());
  }
  return results;
}

// The checkpoint's frames, after checking that it continues a run of `total` frames.
std::vector<FrameResult> resumedFrames(const RunControl& control, int total) {
  if (!control.resume) return {};
  if (static_cast<int>(control.resume->frames.size()) > total)
    throw InputError("the checkpoint", "holds " + std::to_string(control.resume->frames.size()) +
                                           " frames, more than this run's " + std::to_string(total),
                     "resume with the same --frames, or run again without --resume");
  return control.resume->frames;
}

}  // namespace

std::vector<FrameResult> runPerturbedGroundTruth(PerturbedGtInputs& inputs, const PipelineOptions& options,
                                                 RefinementMode mode, int frames, const RunControl& control) {
  options.validate();
  SequenceFolderSource& source = *inputs.source;
  PhysicsRefiner refiner(*inputs.hand, *inputs.object, options, mode, source.info().fps, source.info().cameras);
  PerturbedGroundTruth kinematics(*inputs.hand, options.perturb);
  const int available = static_cast<int>(inputs.truth.frames.size());
  const int total = frames > 0 ? std::min(frames, available) : available;
  constexpr const char* kFormat = "hoi-perturbed-gt-run/1";
  auto save_state = [&] {
    StateWriter out;
    out.write(std::string(kFormat));
    out.write(static_cast<std::int32_t>(mode));
    kinematics.saveState(out);
    refiner.saveState(out);
    return out.bytes();
  };
  std::vector<FrameResult> done = resumedFrames(control, total);
  if (control.resume) {
    StateReader in(control.resume->state, "the checkpoint's state");
    in.expect(std::string(kFormat), "the kind of run");
    in.expect(static_cast<std::int32_t>(mode), "the mode");
    kinematics.restoreState(in);
    refiner.restoreState(in);
    if (!in.atEnd()) in.corrupt("bytes after the state");
  }
  auto process = [&](int i) {
    const GroundTruthFrame& gt = inputs.truth.frames[i];
    HandPose theta_kin;
    Eigen::Isometry3d object_pose;
    const Frame frame = source.read(gt.index);
    const cv::Mat depth_m = depthToMetres(frame.depth, source.info().depth_scale_m, options.preprocess);
    kinematics.next(gt, depth_m, source.info().cameras.depth, &theta_kin, &object_pose);
    if (i == 0 && options.dynamics.gravity_from_support_plane) {  // the table the tracker would fit, as TrackingPipeline
      DepthPreprocessor preprocessor(options.preprocess);
      const DepthPointCloud& cloud = preprocessor.process(frame.depth, source.info().depth_scale_m, source.info().cameras.depth);
      if (const auto plane = fitTablePlane(cloud, options.tracker.segment)) refiner.useSupportPlane(plane->normal.cast<double>());
    }
    FrameResult result = refiner.process(gt.index, theta_kin, object_pose, depth_m);
    // The refined pose initialises the next frame (the paper's feedback); bl keeps its own.
    if (mode != RefinementMode::kBaseline) kinematics.feedback(result.theta);
    return result;
  };
  return runFrames(std::move(done), total, control, process, save_state);
}

TrackerPoseFile readTrackerPose(const std::filesystem::path& path) {
  const std::string where = path.string();
  return parseJsonReporting(where, [&] {
    const nlohmann::json json = readJsonFile(path);
    if (!json.is_object() || optionalString(json, "format", "", where) != "hoi-pose/1")
      throw InputError(where, "is not a hoi-pose/1 file", "write {\"format\": \"hoi-pose/1\", \"theta\": [...28], \"object_pose\": [[4x4]]}");
    TrackerPoseFile pose;
    if (!json.contains("theta") || !json["theta"].is_array() || json["theta"].size() != kHandDofCount)
      throw InputError(where + ": theta", "must hold 28 numbers");
    for (int i = 0; i < kHandDofCount; ++i) {
      if (!json["theta"][i].is_number()) throw InputError(where + ": theta[" + std::to_string(i) + "]", "is not a number");
      pose.theta[i] = json["theta"][i].get<double>();
    }
    if (!pose.theta.allFinite()) throw InputError(where + ": theta", "holds NaN or infinity");
    const Eigen::Matrix4d m = matrixFromJson(requireField(json, "object_pose", where), where + ": object_pose");
    validateRigid(m, where + ": object_pose");
    pose.object_pose = Eigen::Isometry3d(m);
    pose.frame = optionalInt(json, "frame", 0, where);
    return pose;
  });
}

TrackerInputs loadTrackerInputs(const std::filesystem::path& folder, const std::filesystem::path& hand_file,
                                const std::filesystem::path& pose_file, TrackerStart start) {
  TrackerInputs inputs;
  inputs.source = std::make_unique<SequenceFolderSource>(folder);
  const std::filesystem::path gt_path = folder / "ground_truth.json";
  std::optional<GroundTruth> truth;
  if (std::filesystem::exists(gt_path)) truth = readGroundTruth(gt_path);
  if (!hand_file.empty())
    inputs.hand = std::make_unique<HandModel>(HandModel::load(hand_file));
  else if (truth && !truth->hand_model_file.empty())
    inputs.hand = std::make_unique<HandModel>(HandModel::load(folder / truth->hand_model_file));
  else if (std::filesystem::exists(folder / "hand.json"))
    inputs.hand = std::make_unique<HandModel>(HandModel::load(folder / "hand.json"));
  else {
    inputs.hand = std::make_unique<HandModel>(HandModel::makeDefaultRightHand());
    inputs.default_hand = true;
  }
  if (!pose_file.empty()) {
    const TrackerPoseFile pose = readTrackerPose(pose_file);
    inputs.initial_theta = pose.theta;
    inputs.initial_object_pose = pose.object_pose;
    inputs.first_frame = pose.frame;
    inputs.initialisation = "pose file " + pose_file.string();
  } else if (start == TrackerStart::kAutomatic || (start == TrackerStart::kPoseTruthOrAutomatic && (!truth || truth->frames.empty()))) {
    inputs.initialisation.clear();  // startAutomatically's
  } else {
    if (!truth || truth->frames.empty())
      throw InputError(folder.string(), "has no ground truth to start the tracker from",
                       "pass --init auto, or --init-pose POSE.json (hoi-pose/1)");
    const GroundTruthFrame& first = truth->frames.front();
    inputs.initial_object_pose = orthonormalized(Eigen::Isometry3d(first.object_pose));  // recorded poses drift from SO(3) by 1e-6
    inputs.first_frame = first.index;
    if (first.has_theta) {
      inputs.initial_theta = first.theta;
      inputs.initialisation = "ground truth of frame " + std::to_string(inputs.first_frame);
    } else {
      // Recorded fingertips only (the ijcv16 renderings): the rest hand moved onto them, then the
      // tip IK with the wrist free.
      inputs.initial_theta = initialPoseFromFingertips(*inputs.hand, first.tips_m);
      inputs.initialisation = "fingertips of the ground truth's frame " + std::to_string(inputs.first_frame) + " (tip IK)";
    }
  }
  if (inputs.first_frame < 0 || inputs.first_frame >= inputs.source->info().frame_count)
    throw InputError(pose_file.empty() ? gt_path.string() : pose_file.string(), "starts at a frame the sequence does not have");
  return inputs;
}

void restartFromTruthEachFrame(TrackerInputs& inputs, const std::filesystem::path& folder) {
  const std::filesystem::path gt_path = folder / "ground_truth.json";
  if (!std::filesystem::exists(gt_path))
    throw InputError(gt_path.string(), "does not exist", "--init truth-each-frame needs a ground truth with theta per frame");
  const GroundTruth truth = readGroundTruth(gt_path);
  const int frame_count = inputs.source->info().frame_count;
  inputs.truth_theta.assign(static_cast<size_t>(frame_count), std::nullopt);
  for (const GroundTruthFrame& frame : truth.frames) {
    if (!frame.has_theta)
      throw InputError(gt_path.string(), "has no theta in frame " + std::to_string(frame.index),
                       "--init truth-each-frame needs the true hand pose of every frame (a recording's tips are not enough)");
    if (frame.index >= 0 && frame.index < frame_count) inputs.truth_theta[static_cast<size_t>(frame.index)] = frame.theta;
  }
}

void startAutomatically(TrackerInputs& inputs, const PipelineOptions& options) {
  const SequenceInfo& info = inputs.source->info();
  KinematicTracker tracker(*inputs.hand, info.cameras, options.preprocess, options.tracker);
  const Frame frame = inputs.source->read(inputs.first_frame);
  const HandDetection found = tracker.detect(frame, info.depth_scale_m);
  if (!found.found || found.health.explained_ratio < options.tracker.min_explained_ratio)
    throw InputError("depth frame " + std::to_string(inputs.first_frame) + " of " + info.name,
                     found.found ? "shows no hand the model fits (" + found.summary() + ")" : "shows no hand",
                     "start where the hand is in view, or pass --init-pose POSE.json (hoi-pose/1)");
  inputs.initial_theta = found.theta;
  inputs.initial_object_pose = found.object_pose;
  if (!found.object_found) {  // the object is what the hand will touch: start the volume beyond the fingers
    const PosedHand posed = inputs.hand->pose(found.theta);
    inputs.initial_object_pose.translation() = posed.centres[static_cast<size_t>(inputs.hand->fingertipSphere(2))];
  }
  inputs.initialisation = "automatic start on frame " + std::to_string(inputs.first_frame) + ": " + found.summary();
}

HandCalibration calibrateTrackerHand(TrackerInputs& inputs, const PipelineOptions& options) {
  const SequenceInfo& info = inputs.source->info();
  const int count = std::min(options.calibrate.frames, info.frame_count - inputs.first_frame);
  if (count < 1)
    throw InputError(info.name, "has no frame from the start frame on to calibrate the hand with",
                     "give a sequence with frames, or a lower calibrate.frames");
  std::vector<Frame> frames;
  for (int k = 0; k < count; ++k) frames.push_back(inputs.source->read(inputs.first_frame + k));
  try {
    HandCalibration calibration =
        calibrateHandSize(*inputs.hand, frames, info.depth_scale_m, info.cameras, inputs.initial_theta,
                          inputs.initial_object_pose, options.preprocess, options.tracker, options.calibrate);
    *inputs.hand = calibration.hand;
    inputs.default_hand = false;
    return calibration;
  } catch (const InputError& e) {
    throw InputError(info.name + ": " + e.where(), e.problem(), e.remedy());
  }
}

std::optional<HandCalibration> calibrateDefaultHand(TrackerInputs& inputs, const PipelineOptions& options) {
  if (!options.calibrate.automatic || !inputs.default_hand) return std::nullopt;
  return calibrateTrackerHand(inputs, options);
}

namespace {

// An object model's mesh as the physics queries it: exactly when asked and its surface is closed,
// else by nearest vertex at spacing_m (for an open scan a winding number over every face would cost
// milliseconds a query), from a distance grid sampled from that where asked.
std::shared_ptr<const ObjectShape> objectModelShape(TriangleMesh mesh, double spacing_m, const std::string& name,
                                                    const DistanceQuery& query) {
  if (query.kind == DistanceQuery::kExact)
    if (std::shared_ptr<const ObjectShape> exact = makeClosedMeshShape(mesh, name)) return exact;
  std::shared_ptr<const ObjectShape> nearest_vertex = makeFusedObjectShape(std::move(mesh), spacing_m, name);
  if (query.kind == DistanceQuery::kGrid)
    return makeDistanceGridShape(std::move(nearest_vertex), query.grid_spacing_m, query.grid_margin_m);
  return nearest_vertex;
}

}  // namespace

std::shared_ptr<const HandPosePrior> loadPosePrior(const std::filesystem::path& path, const PipelineOptions& options) {
  if (!(options.tracker.hand_icp.pose_prior_weight > 0.0))
    throw InputError("--pose-prior " + path.string(), "would not act: hand_icp.pose_prior_weight is 0",
                     "give its weight too, e.g. --set hand_icp.pose_prior_weight=1");
  return std::make_shared<const HandPosePrior>(HandPosePrior::load(path));
}

std::shared_ptr<const ObjectShape> loadKnownObjectModel(const std::filesystem::path& path, double spacing_m) {
  TriangleMesh mesh = subdivideToEdgeLength(loadTriangleMesh(path), spacing_m);
  mesh.validate(path.string());
  return objectModelShape(std::move(mesh), spacing_m, path.stem().string(), {DistanceQuery::kExact});
}

std::shared_ptr<const ObjectShape> loadRunObjectModel(const LoadedResults& run) {
  if (run.object_model_path.empty()) return nullptr;
  return objectModelShape(loadTriangleMesh(run.object_model_path), run.object_model_spacing_m,
                          run.object_model_path.filename().string(), run.object_model_distance);
}

std::shared_ptr<const TriangleMesh> loadRunCanonicalSurface(const LoadedResults& run) {
  if (run.object_canonical_model_path.empty()) return nullptr;
  TriangleMesh mesh = loadTriangleMesh(run.object_canonical_model_path);
  mesh.validate(run.object_canonical_model_path.string());
  return std::make_shared<const TriangleMesh>(std::move(mesh));
}

std::vector<FrameResult> runTracker(TrackerInputs& inputs, const PipelineOptions& options, RefinementMode mode,
                                    int frames, const RunControl& control, TrackerObjectModel* object_model,
                                    const TrackerFrameObserver& after_frame) {
  SequenceFolderSource& source = *inputs.source;
  const SequenceInfo& info = source.info();
  TrackingPipeline pipeline(*inputs.hand, info.cameras, info.fps, options, mode, inputs.initial_theta,
                            inputs.initial_object_pose);
  if (inputs.known_object) pipeline.useKnownObject(inputs.known_object);
  if (inputs.pose_prior) pipeline.usePosePrior(inputs.pose_prior);
  const int available = info.frame_count - inputs.first_frame;
  const int total = frames > 0 ? std::min(frames, available) : available;
  std::vector<FrameResult> done = resumedFrames(control, total);
  if (control.resume) pipeline.restoreState(control.resume->state, "the checkpoint's state");
  // --init truth-each-frame: the hand starts from the truth of the frame before (and moves on by the
  // truth's last step); a frame whose truth before is missing follows the tracker's own estimate.
  const auto truthAt = [&](int index) -> const HandPose* {
    if (index < 0 || index >= static_cast<int>(inputs.truth_theta.size())) return nullptr;
    const std::optional<HandPose>& theta = inputs.truth_theta[static_cast<size_t>(index)];
    return theta ? &*theta : nullptr;
  };
  auto process = [&](int k) {
    const int index = inputs.first_frame + k;
    const HandPose* before = k > 0 ? truthAt(index - 1) : nullptr;
    if (before) {
      const HandPose* two_before = truthAt(index - 2);
      pipeline.restartHand(*before, two_before ? *two_before : *before);
    }
    FrameResult result = pipeline.process(source.read(index), info.depth_scale_m);
    if (after_frame) after_frame(result, pipeline);
    return result;
  };
  std::vector<FrameResult> results =
      runFrames(std::move(done), total, control, process, [&] { return pipeline.saveState(); });
  if (object_model) {
    object_model->fused = pipeline.objectModel();
    if (pipeline.tracker().deformation() && !pipeline.tracker().canonicalSurface().empty())
      object_model->canonical_surface = std::make_shared<const TriangleMesh>(pipeline.tracker().canonicalSurface());
    object_model->unseen_surface_fraction = pipeline.tracker().objectUnseenSurfaceFraction();
  }
  return results;
}

FrameResult resolveFrame(const LoadedResults& run, int index, const HandModel& hand, const ObjectShape& object,
                         const PipelineOptions& options, double fps, const RgbdCameraRig& cameras,
                         const cv::Mat& depth_m) {
  const auto at = std::find_if(run.frames.begin(), run.frames.end(), [index](const FrameResult& r) { return r.index == index; });
  if (at == run.frames.end())
    throw InputError("results of mode " + run.mode, "have no frame " + std::to_string(index), "re-solve a frame of the run");
  PhysicsRefiner refiner(hand, object, options, parseRefinementMode(run.mode), fps, cameras);
  std::vector<Eigen::Isometry3d> recent;
  const auto window = std::max(2, options.dynamics.activation_window_frames);
  for (auto it = at - std::min<std::ptrdiff_t>(window, at - run.frames.begin()); it != at; ++it)
    recent.push_back(it->object_pose);
  std::optional<std::array<Eigen::Vector3d, kFingerCount>> previous_tips;
  if (at != run.frames.begin()) {
    std::array<Eigen::Vector3d, kFingerCount> tips;
    for (int f = 0; f < kFingerCount; ++f) tips[f] = (at - 1)->tips[f].final_tip;
    previous_tips = tips;
  }
  refiner.setGravityDirection(at->gravity_direction);
  refiner.restoreHistory(run.frames.front().object_pose, recent, previous_tips);
  FrameResult result = refiner.process(index, at->theta_kinematic, at->object_pose, depth_m);
  result.kinematic_ms = at->kinematic_ms;
  return result;
}

}  // namespace hoi
