// hoi: the command line of the hand-object interaction workbench.
#include <fmt/core.h>

#include <map>

#include "cli/commands.h"
#include "base/error.h"

int main(int argc, char** argv) {
  CLI::App app{"hoi: reconstruct hand-object interaction from RGB-D with physics (Hu et al. 2022)"};
  app.set_version_flag("--version", std::string("hoi 0.1.0"));
  app.require_subcommand(1);
  std::map<CLI::App*, hoi::cli::CommandRunner> runners;
  auto add = [&](const char* name, const char* description, auto registrar) {
    CLI::App* sub = app.add_subcommand(name, description);
    runners[sub] = registrar(*sub);
  };
  add("info", "Check every frame of a sequence and print its cameras, size and streams",
      hoi::cli::registerInfoCommand);
  add("synth", "Generate a sequence folder from a scripted scenario or recorded motion", hoi::cli::registerSynthCommand);
  add("run", "Track hand and object from depth (Stage I), refine with physics, write results.json", hoi::cli::registerRunCommand);
  add("eval", "The paper's Tables 1-2 and PCK curve for results against ground truth or labels", hoi::cli::registerEvalCommand);
  add("labels", "Validate fingertip labels, convert them to and from COCO keypoints", hoi::cli::registerLabelsCommand);
  add("bench", "The independent benchmark: MuJoCo-simulated dev/test splits, every mode run and scored",
      hoi::cli::registerBenchCommand);
  add("calibrate-hand", "Fit the hand model's size to the first frames of a sequence, write hand.json",
      hoi::cli::registerCalibrateHandCommand);
  add("learn-pose-prior", "Learn the hand ICP's finger-pose prior (PCA) from recorded hand motion or ground truth",
      hoi::cli::registerLearnPosePriorCommand);
  add("convert", "A sequence folder to an OpenNI2 .oni recording, or an .oni recording to a sequence folder",
      hoi::cli::registerConvertCommand);
  add("params", "List every parameter of the registry with its default and range", hoi::cli::registerParamsCommand);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? hoi::cli::kExitOk : hoi::cli::kExitInputError;
  }
  try {
    for (auto& [sub, run] : runners)
      if (sub->parsed()) return run();
  } catch (const hoi::InputError& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return hoi::cli::kExitInputError;
  } catch (const std::exception& e) {
    fmt::print(stderr, "internal error: {}\n", e.what());
    return hoi::cli::kExitInternalError;
  }
  return hoi::cli::kExitOk;
}
