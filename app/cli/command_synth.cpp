// hoi synth --scenario NAME --out DIR: generate a sequence folder.
#include <fmt/core.h>
#include <unistd.h>

#include <memory>

#include "cli/commands.h"
#include "synth/scenario_writer.h"

namespace hoi::cli {

CommandRunner registerSynthCommand(CLI::App& app) {
  auto options = std::make_shared<SynthesisOptions>();
  auto out = std::make_shared<std::string>();
  app.add_option("--scenario", options->scenario, "scenario to generate")
      ->check(CLI::IsMember(knownScenarios()))
      ->capture_default_str();
  app.add_option("--out", *out, "output sequence folder")->required();
  app.add_option("--frames", options->frame_count, "number of frames (0: the scenario's length)")
      ->check(CLI::Range(0, 100000));
  app.add_option("--seed", options->seed, "seed of the sensor noise (same seed, same bytes)")->capture_default_str();
  app.add_option("--noise", options->noise, "sensor model: sr300 or none")
      ->check(CLI::IsMember({"sr300", "none"}))
      ->capture_default_str();
  app.add_flag("--overwrite", options->overwrite, "replace a sequence already in --out");
  return [options, out]() {
    const bool tty = ::isatty(fileno(stderr));
    const int written = synthesizeScenario(*options, *out, [&](int done, int total) {
      if (tty) fmt::print(stderr, "\rrendering {}/{}", done, total);
    });
    if (tty) fmt::print(stderr, "\n");
    fmt::print("wrote {} frames of scenario '{}' to {}\n", written, options->scenario, *out);
    return kExitOk;
  };
}

}  // namespace hoi::cli
