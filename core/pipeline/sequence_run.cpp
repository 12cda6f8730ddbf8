#include "pipeline/sequence_run.h"

#include <algorithm>

#include "io/error.h"
#include "pipeline/perturbed_ground_truth.h"
#include "tracking/depth_preprocessing.h"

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

std::vector<FrameResult> runPerturbedGroundTruth(PerturbedGtInputs& inputs, const PipelineOptions& options,
                                                 RefinementMode mode, int frames,
                                                 const std::function<void(int, int)>& progress,
                                                 const std::atomic<bool>* cancel) {
  options.validate();
  SequenceFolderSource& source = *inputs.source;
  PhysicsRefiner refiner(*inputs.hand, *inputs.object, options, mode, source.info().fps, source.info().cameras);
  PerturbedGroundTruth kinematics(*inputs.hand, options.perturb);
  const int available = static_cast<int>(inputs.truth.frames.size());
  const int total = frames > 0 ? std::min(frames, available) : available;
  std::vector<FrameResult> results;
  results.reserve(total);
  for (int i = 0; i < total; ++i) {
    if (cancel && cancel->load()) break;
    const GroundTruthFrame& gt = inputs.truth.frames[i];
    HandPose theta_kin;
    Eigen::Isometry3d object_pose;
    kinematics.next(gt, &theta_kin, &object_pose);
    const Frame frame = source.read(gt.index);
    const cv::Mat depth_m = depthToMetres(frame.depth, source.info().depth_scale_m, options.preprocess);
    results.push_back(refiner.process(gt.index, theta_kin, object_pose, depth_m));
    // The refined pose initialises the next frame (the paper's feedback); bl keeps its own.
    if (mode != RefinementMode::kBaseline) kinematics.feedback(results.back().theta);
    if (progress) progress(i + 1, total);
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
  refiner.restoreHistory(run.frames.front().object_pose, recent, previous_tips);
  FrameResult result = refiner.process(index, at->theta_kinematic, at->object_pose, depth_m);
  result.kinematic_ms = at->kinematic_ms;
  return result;
}

}  // namespace hoi
