// hoi run SEQ --mode MODE --out results.json: Stages II-III on a sequence.
#include <fmt/core.h>
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <memory>
#include <nlohmann/json.hpp>

#include "cli/commands.h"
#include "io/error.h"
#include "io/json_io.h"
#include "io/sequence_folder.h"
#include "object/object_shape.h"
#include "pipeline/perturbed_ground_truth.h"
#include "pipeline/physics_refiner.h"
#include "pipeline/results_io.h"
#include "synth/ground_truth.h"

namespace hoi::cli {
namespace {

volatile std::sig_atomic_t g_interrupted = 0;  // set by SIGINT: stop after the current frame
void onInterrupt(int) { g_interrupted = 1; }

struct RunArguments {
  std::string sequence, mode = "full", kinematics = "perturbed-gt", out, config;
  std::vector<std::string> assignments;
  int frames = 0;
};

// The object model the physics uses: the analytic shape for the generated objects, else the mesh.
std::unique_ptr<ObjectShape> loadObjectModel(const std::filesystem::path& folder, const GroundTruth& truth) {
  if (truth.object_name == "box" || truth.object_name == "bottle" || truth.object_name == "toy")
    return makeObjectByName(truth.object_name);
  if (truth.object_mesh_file.empty())
    throw InputError((folder / "ground_truth.json").string(), "names no object mesh", "the physics needs the object model");
  return makeMeshShape(loadTriangleMesh(folder / truth.object_mesh_file), truth.object_name);
}

}  // namespace

CommandRunner registerRunCommand(CLI::App& app) {
  auto args = std::make_shared<RunArguments>();
  app.add_option("SEQ", args->sequence, "sequence folder")->required();
  app.add_option("--mode", args->mode, "bl, cso, cso+fri or full")
      ->check(CLI::IsMember({"bl", "cso", "cso+fri", "full", "cso+fri+conf"}))
      ->capture_default_str();
  app.add_option("--kinematics", args->kinematics, "Stage I source: perturbed-gt (the depth tracker comes later)")
      ->check(CLI::IsMember({"perturbed-gt"}))
      ->capture_default_str();
  app.add_option("--out", args->out, "results.json to write")->required();
  app.add_option("--set", args->assignments, "stage.field=value (repeatable); see hoi params");
  app.add_option("--config", args->config, "JSON parameter file ({\"stage\": {\"field\": value}})");
  app.add_option("--frames", args->frames, "process only the first N frames")->check(CLI::Range(0, 1000000));
  return [args]() {
    PipelineOptions options;
    ParameterRegistry registry = makeParameterRegistry(options);
    if (!args->config.empty()) registry.applyJson(readJsonFile(args->config), args->config);
    for (const auto& a : args->assignments) registry.applyAssignment(a);
    options.validate();
    const RefinementMode mode = parseRefinementMode(args->mode);

    SequenceFolderSource source(args->sequence);
    const std::filesystem::path gt_path = source.folder() / "ground_truth.json";
    if (!std::filesystem::exists(gt_path))
      throw InputError(gt_path.string(), "missing", "perturbed-gt kinematics need a generated sequence (hoi synth --scenario ...)");
    const GroundTruth truth = readGroundTruth(gt_path);
    if (truth.hand_model_file.empty())
      throw InputError(gt_path.string(), "names no hand model", "perturbed-gt needs the sphere-mesh hand (hand.json)");
    const HandModel hand = HandModel::load(source.folder() / truth.hand_model_file);
    const auto object = loadObjectModel(source.folder(), truth);
    PhysicsRefiner refiner(hand, *object, options, mode, source.info().fps, source.info().cameras);
    PerturbedGroundTruth kinematics(hand, options.perturb);

    const int total = args->frames > 0 ? std::min<int>(args->frames, truth.frames.size()) : static_cast<int>(truth.frames.size());
    std::vector<FrameResult> results;
    results.reserve(total);
    const bool tty = ::isatty(fileno(stderr));
    g_interrupted = 0;
    auto previous = std::signal(SIGINT, onInterrupt);
    for (int i = 0; i < total && !g_interrupted; ++i) {
      const GroundTruthFrame& gt = truth.frames[i];
      HandPose theta_kin;
      Eigen::Isometry3d object_pose;
      kinematics.next(gt, &theta_kin, &object_pose);
      const Frame frame = source.read(gt.index);
      const cv::Mat depth_m = depthToMetres(frame.depth, source.info().depth_scale_m, options.preprocess);
      results.push_back(refiner.process(gt.index, theta_kin, object_pose, depth_m));
      // The refined pose initialises the next frame (the paper's feedback); bl keeps its own.
      if (mode != RefinementMode::kBaseline) kinematics.feedback(results.back().theta);
      if (tty && (i % 10 == 0 || i + 1 == total)) fmt::print(stderr, "\r{} {}/{}", refinementModeName(mode), i + 1, total);
    }
    std::signal(SIGINT, previous);
    if (tty) fmt::print(stderr, "\n");
    writeResults(args->out, source.info().name, refinementModeName(mode), args->kinematics, registry.toJson(), results);
    std::vector<double> physics;
    for (const auto& r : results) physics.push_back(r.physics_ms);
    std::sort(physics.begin(), physics.end());
    fmt::print("{}: {} frames of {} in mode {} -> {} (median physics {:.3f} ms a frame){}\n", args->kinematics,
               results.size(), source.info().name, refinementModeName(mode), args->out,
               physics.empty() ? 0.0 : physics[physics.size() / 2], g_interrupted ? " [interrupted]" : "");
    return g_interrupted ? 130 : kExitOk;
  };
}

}  // namespace hoi::cli
