// hoi calibrate-hand SEQ --out hand.json: the hand model's size fitted to the first frames of a
// sequence (tracking/hand_calibration.h); `hoi run SEQ --hand hand.json` then tracks with it.
#include <fmt/core.h>

#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cli/commands.h"
#include "base/error.h"
#include "base/json_io.h"
#include "io/sequence_folder.h"
#include "pipeline/pipeline_options.h"
#include "pipeline/sequence_run.h"

namespace hoi::cli {
namespace {

struct CalibrateHandArguments {
  std::string sequence, out, hand, init_pose, init = "default", frames, config;
  std::vector<std::string> assignments;
};

// "A:B" (inclusive) -> {A, B}. Throws InputError naming --frames.
std::pair<int, int> parseFrameRange(const std::string& text) {
  const size_t colon = text.find(':');
  try {
    if (colon == std::string::npos) throw std::invalid_argument(text);
    size_t used_a = 0, used_b = 0;
    const int a = std::stoi(text.substr(0, colon), &used_a), b = std::stoi(text.substr(colon + 1), &used_b);
    if (used_a != colon || used_b != text.size() - colon - 1 || a < 0 || b < a) throw std::invalid_argument(text);
    return {a, b};
  } catch (const std::exception&) {
    throw InputError("--frames " + text, "is not a frame range", "give A:B with 0 <= A <= B, e.g. 0:9");
  }
}

}  // namespace

CommandRunner registerCalibrateHandCommand(CLI::App& app) {
  auto args = std::make_shared<CalibrateHandArguments>();
  app.add_option("SEQ", args->sequence, "sequence folder")->required();
  app.add_option("--out", args->out, "the calibrated hand model (hand.json) to write")->required();
  app.add_option("--frames", args->frames,
                 "frames A:B to fit on (default: calibrate.frames frames from the start frame); A other than the "
                 "start frame needs --init auto");
  app.add_option("--hand", args->hand, "the hand model to scale; default: the sequence's, else the default hand");
  app.add_option("--init", args->init,
                 "the first pose: default (--init-pose, else the ground truth, else automatic) or auto")
      ->check(CLI::IsMember({"default", "auto"}))
      ->capture_default_str();
  app.add_option("--init-pose", args->init_pose, "hoi-pose/1 file with the first frame's theta and object pose");
  app.add_option("--set", args->assignments, "stage.field=value (repeatable); see hoi params (calibrate.*)");
  app.add_option("--config", args->config, "JSON parameter file ({\"stage\": {\"field\": value}})");
  return [args]() {
    PipelineOptions options;
    ParameterRegistry registry = makeParameterRegistry(options);
    if (!args->config.empty()) registry.applyJson(readJsonFile(args->config), args->config);
    for (const auto& a : args->assignments) registry.applyAssignment(a);
    if (args->init == "auto" && !args->init_pose.empty())
      throw InputError("--init auto", "and --init-pose both give the first pose", "pass one of them");
    TrackerInputs inputs = loadTrackerInputs(args->sequence, args->hand, args->init_pose,
                                             args->init == "auto" ? TrackerStart::kAutomatic
                                                                  : TrackerStart::kPoseTruthOrAutomatic);
    if (!args->frames.empty()) {
      const auto [first, last] = parseFrameRange(args->frames);
      if (first >= inputs.source->info().frame_count)
        throw InputError("--frames " + args->frames, "starts beyond the sequence's " +
                                                         std::to_string(inputs.source->info().frame_count) + " frames");
      if (!inputs.initialisation.empty() && first != inputs.first_frame)
        throw InputError("--frames " + args->frames,
                         "starts at frame " + std::to_string(first) + " but the start pose is of frame " +
                             std::to_string(inputs.first_frame),
                         "start the range there, or pass --init auto to find the hand in frame " + std::to_string(first));
      inputs.first_frame = first;
      options.calibrate.frames = last - first + 1;
    }
    options.validate();
    if (inputs.initialisation.empty()) startAutomatically(inputs, options);
    fmt::print("calibrate-hand: started from the {}\n", inputs.initialisation);
    const HandCalibration calibration = calibrateTrackerHand(inputs, options);
    writeJsonFileAtomically(args->out, calibration.hand.toJson());
    fmt::print("calibrate-hand: {} -> {}\n", calibration.summary(), args->out);
    fmt::print("calibrate-hand: track with it: hoi run {} --hand {} --out results.json\n", args->sequence, args->out);
    return kExitOk;
  };
}

}  // namespace hoi::cli
