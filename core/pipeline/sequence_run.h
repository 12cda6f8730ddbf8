#pragma once
// Running Stages II-III over a generated sequence with perturbed-gt kinematics (what `hoi run` and
// the workbench's "apply to the sequence" do), and re-solving one frame of an earlier run with other
// parameters (the workbench's live tuning).
#include <atomic>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "io/sequence_folder.h"
#include "object/object_shape.h"
#include "pipeline/physics_refiner.h"
#include "pipeline/results_io.h"
#include "io/ground_truth.h"
#include "tracking/hand_pose_prior.h"

namespace hoi {

// The object model the physics uses: the analytic shape for the generated objects, else the mesh
// named by the ground truth. Throws InputError naming ground_truth.json.
std::unique_ptr<ObjectShape> loadObjectModel(const std::filesystem::path& folder, const GroundTruth& truth);

// Everything a perturbed-gt run needs from a sequence folder: frames, ground truth, hand, object.
struct PerturbedGtInputs {
  std::unique_ptr<SequenceFolderSource> source;
  GroundTruth truth;
  std::unique_ptr<HandModel> hand;
  std::unique_ptr<ObjectShape> object;
};
// Throws InputError naming the missing or bad file.
PerturbedGtInputs loadPerturbedGtInputs(const std::filesystem::path& folder);

// What a run has done so far, to continue it (`hoi run --resume`): the frames finished and the
// pipeline's state after the last of them (TrackingPipeline::saveState, or the perturbed-gt run's).
struct RunCheckpoint {
  std::vector<FrameResult> frames;
  std::string state;
};

// How a run is driven. progress(done, total) after each frame; `cancel` set stops after the
// current frame and returns what was done. checkpoint (may be empty) receives the frames so far
// and the state after the last of them every checkpoint_every_frames frames (0: never) and when
// the run is cancelled. resume (may be null) continues the run of that checkpoint: its frames come
// first in the result and the next frame is computed as the uninterrupted run would have.
struct RunControl {
  RunControl() = default;
  RunControl(std::function<void(int, int)> on_progress, const std::atomic<bool>* cancelled = nullptr)
      : progress(std::move(on_progress)), cancel(cancelled) {}
  std::function<void(int done, int total)> progress;
  const std::atomic<bool>* cancel = nullptr;
  int checkpoint_every_frames = 0;
  std::function<void(const std::vector<FrameResult>& frames, const std::string& state)> checkpoint;
  const RunCheckpoint* resume = nullptr;
};

// The first `frames` frames (0: all) in order, the refined pose feeding the next frame (the paper's
// feedback; bl keeps its own). Throws InputError for a checkpoint of another run.
std::vector<FrameResult> runPerturbedGroundTruth(PerturbedGtInputs& inputs, const PipelineOptions& options,
                                                 RefinementMode mode, int frames, const RunControl& control = {});

// A tracker start written by hand or by the workbench (`hoi run --init-pose FILE`, hoi-pose/1:
// "theta" (28 numbers), "object_pose" (a 4x4 rigid transform), optional "frame"). Throws InputError
// naming the file and the field.
struct TrackerPoseFile {
  HandPose theta = HandPose::Zero();
  Eigen::Isometry3d object_pose = Eigen::Isometry3d::Identity();
  int frame = 0;
};
TrackerPoseFile readTrackerPose(const std::filesystem::path& path);

// Everything a tracker run needs: frames, the hand model, the initial poses and where they came from.
struct TrackerInputs {
  std::unique_ptr<SequenceFolderSource> source;
  std::unique_ptr<HandModel> hand;
  HandPose initial_theta = HandPose::Zero();
  Eigen::Isometry3d initial_object_pose = Eigen::Isometry3d::Identity();
  int first_frame = 0;
  std::string initialisation;  // "ground truth of frame 0" or "pose file P" (the CLI prints it)
  std::shared_ptr<const ObjectShape> known_object;  // set: the tracker uses it instead of fusing (loadKnownObjectModel)
  std::shared_ptr<const HandPosePrior> pose_prior;  // set: the hand ICP's prior instead of the shipped one (loadPosePrior)
  bool default_hand = false;  // the hand is the default right hand: none was given or came with the sequence
  // Set (restartFromTruthEachFrame): the ground truth's theta per frame index, and every frame's
  // hand starts from the truth of the frame before. Empty: the tracker follows its own estimates.
  std::vector<std::optional<HandPose>> truth_theta;
};

// `--init truth-each-frame`: the tracker starts from the ground truth's first frame and every later
// frame's hand from the truth of the frame before (KinematicTracker::restartHand): the error of one
// frame's fit, free of the drift of the frames before it (a diagnostic: a recording has no truth).
// Throws InputError naming ground_truth.json when it is missing or a frame has no theta.
void restartFromTruthEachFrame(TrackerInputs& inputs, const std::filesystem::path& folder);

// A finger-pose prior for the tracker (`--pose-prior FILE`, written by `hoi learn-pose-prior`).
// It acts only with hand_icp.pose_prior_weight > 0: with the weight at 0 this is an InputError
// naming --pose-prior, so that a prior given is never silently unused. Throws InputError naming the file.
std::shared_ptr<const HandPosePrior> loadPosePrior(const std::filesystem::path& path, const PipelineOptions& options);

// A known object model for the tracker (`hoi run --object-model FILE`): a closed mesh (PLY or OBJ,
// metres) in the object's canonical frame, whose origin is what the initial object pose places.
// Its faces are split until no edge is longer than spacing_m (the CLI passes the TSDF voxel). A
// closed, consistently wound mesh is queried exactly (object/triangle_mesh_distance.h); another as
// a fused model of that spacing is (nearest vertex through a k-d tree, tangent plane near the surface).
// Throws InputError naming the file.
std::shared_ptr<const ObjectShape> loadKnownObjectModel(const std::filesystem::path& path, double spacing_m);
// The object surface a run's physics used (LoadedResults::object_model_path), queried as the run
// queried it (exactly, or by nearest vertex at the run's spacing); nullptr when the run names none
// (the sequence's own model). Throws InputError naming the PLY.
std::shared_ptr<const ObjectShape> loadRunObjectModel(const LoadedResults& run);
// object.nonrigid: the surface a run's frames deform (LoadedResults::object_canonical_model_path);
// nullptr when the run names none. Throws InputError naming the PLY.
std::shared_ptr<const TriangleMesh> loadRunCanonicalSurface(const LoadedResults& run);

// The hand: hand_file, else the one the ground truth names, else SEQ/hand.json, else the default
// right hand. The initial pose: pose_file (`hoi-pose/1`: "frame", "theta" (28 numbers),
// "object_pose" (4x4)), else the ground truth's first frame (its theta, or its fingertips through
// initialPoseFromFingertips). Throws InputError naming the file.
// start: where the first pose comes from. kPoseOrTruth throws without either; the two automatic
// ones leave initialisation empty for startAutomatically (kAutomatic even when there is a truth).
enum class TrackerStart { kPoseOrTruth, kPoseTruthOrAutomatic, kAutomatic };
TrackerInputs loadTrackerInputs(const std::filesystem::path& folder, const std::filesystem::path& hand_file = {},
                                const std::filesystem::path& pose_file = {},
                                TrackerStart start = TrackerStart::kPoseOrTruth);
// The automatic start (tracking/hand_detection.h) on the first frame: sets the initial theta and
// object pose and an initialisation that says what was found and how sure. Throws InputError
// naming the frame when no hand can be found.
void startAutomatically(TrackerInputs& inputs, const PipelineOptions& options);

// Hand calibration (tracking/hand_calibration.h) on the first options.calibrate.frames frames from
// the start pose: inputs.hand becomes the calibrated hand. Throws InputError naming the sequence
// when it has too few frames or the hand is never seen.
HandCalibration calibrateTrackerHand(TrackerInputs& inputs, const PipelineOptions& options);
// The same where options.calibrate.automatic holds and inputs.hand is the default hand (what
// `hoi run` and `hoi bench` do before tracking); nothing otherwise.
std::optional<HandCalibration> calibrateDefaultHand(TrackerInputs& inputs, const PipelineOptions& options);

// What the depth tracker leaves of the object after its last frame.
struct TrackerObjectModel {
  std::shared_ptr<const ObjectShape> fused;  // the model the physics used last (object.nonrigid: deformed)
  // object.nonrigid: the fused surface before the deformation (canonical), which each frame's
  // FrameResult::object_deformation warps; empty for a rigid object.
  std::shared_ptr<const TriangleMesh> canonical_surface;
  double unseen_surface_fraction = 0.0;  // KinematicTracker::objectUnseenSurfaceFraction
};

// The depth tracker (Stage I) and the physics frame after frame: the physics starts when the
// fused object is complete and its refined pose initialises the tracker's next frame (the paper's
// feedback; bl runs without). control as for runPerturbedGroundTruth. object_model (may be null)
// receives the last model. after_frame (may be empty) sees the pipeline after each frame
// (`hoi run --save-segmentation`).
class TrackingPipeline;
using TrackerFrameObserver = std::function<void(const FrameResult&, const TrackingPipeline&)>;
std::vector<FrameResult> runTracker(TrackerInputs& inputs, const PipelineOptions& options, RefinementMode mode,
                                    int frames, const RunControl& control = {}, TrackerObjectModel* object_model = nullptr,
                                    const TrackerFrameObserver& after_frame = {});

// Frame `index` of `run` solved again with `options`: the refiner is primed with the run's object
// poses before the frame and its final tips of the frame before, and fed the run's kinematic pose.
// depth_m (may be empty) for the confidence. Throws InputError when the run lacks the frame.
FrameResult resolveFrame(const LoadedResults& run, int index, const HandModel& hand, const ObjectShape& object,
                         const PipelineOptions& options, double fps, const RgbdCameraRig& cameras,
                         const cv::Mat& depth_m);

}  // namespace hoi
