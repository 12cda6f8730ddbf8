// hoi run SEQ --mode MODE --out results.json: Stages II-III on a sequence.
#include <fmt/core.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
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
#include "pipeline/sequence_run.h"
#include "synth/ground_truth.h"

namespace hoi::cli {
namespace {

std::atomic<bool> g_interrupted{false};  // set by SIGINT: stop after the current frame
void onInterrupt(int) { g_interrupted = true; }

struct RunArguments {
  std::string sequence, mode = "full", kinematics = "perturbed-gt", out, config;
  std::vector<std::string> assignments;
  int frames = 0;
};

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

    PerturbedGtInputs inputs = loadPerturbedGtInputs(args->sequence);
    const bool tty = ::isatty(fileno(stderr));
    g_interrupted = false;
    auto previous = std::signal(SIGINT, onInterrupt);
    const std::vector<FrameResult> results = runPerturbedGroundTruth(
        inputs, options, mode, args->frames,
        [&](int done, int total) {
          if (tty && (done % 10 == 1 || done == total)) fmt::print(stderr, "\r{} {}/{}", refinementModeName(mode), done, total);
        },
        &g_interrupted);
    std::signal(SIGINT, previous);
    if (tty) fmt::print(stderr, "\n");
    writeResults(args->out, inputs.source->info().name, refinementModeName(mode), args->kinematics, registry.toJson(), results);
    std::vector<double> physics;
    for (const auto& r : results) physics.push_back(r.physics_ms);
    std::sort(physics.begin(), physics.end());
    fmt::print("{}: {} frames of {} in mode {} -> {} (median physics {:.3f} ms a frame){}\n", args->kinematics,
               results.size(), inputs.source->info().name, refinementModeName(mode), args->out,
               physics.empty() ? 0.0 : physics[physics.size() / 2], g_interrupted ? " [interrupted]" : "");
    return g_interrupted ? 130 : kExitOk;
  };
}

}  // namespace hoi::cli
