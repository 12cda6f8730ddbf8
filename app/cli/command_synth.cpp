// hoi synth --scenario NAME --out DIR: generate a sequence folder.
#include <fmt/core.h>
#include <unistd.h>

#include <memory>

#include "cli/commands.h"
#include "base/error.h"
#include "synth/ijcv16_import.h"
#include "synth/scenario_writer.h"

namespace hoi::cli {

CommandRunner registerSynthCommand(CLI::App& app) {
  auto options = std::make_shared<SynthesisOptions>();
  auto out = std::make_shared<std::string>();
  auto ijcv16 = std::make_shared<std::string>();
  auto sequence = std::make_shared<int>(20);
  app.add_option("--scenario", options->scenario, "scenario to generate")
      ->check(CLI::IsMember(knownScenarios()))
      ->capture_default_str();
  app.add_option("--out", *out, "output sequence folder")->required();
  app.add_option("--frames", options->frame_count,
                 "length in frames: a scenario plays whole over them, faster when fewer (0: its own "
                 "length); recorded motion (--ijcv16) keeps its first N frames")
      ->check(CLI::Range(0, 100000));
  app.add_option("--first", options->first_frames,
                 "write only the first N frames, at the scenario's own pace (0: all)")
      ->check(CLI::Range(0, 100000));
  app.add_option("--seed", options->seed, "seed of the sensor noise (same seed, same bytes)")->capture_default_str();
  app.add_option("--noise", options->noise, "sensor model: sr300 or none")
      ->check(CLI::IsMember({"sr300", "none"}))
      ->capture_default_str();
  app.add_flag("--overwrite", options->overwrite, "replace a sequence already in --out");
  app.add_option("--ijcv16", *ijcv16, "render recorded motion from this ijcv16 folder instead of a scenario");
  app.add_option("--sequence", *sequence, "ijcv16 sequence (15 ball, 20 cube)")->capture_default_str();
  return [options, out, ijcv16, sequence]() {
    const bool tty = ::isatty(fileno(stderr));
    auto progress = [&](int done, int total) {
      if (tty) fmt::print(stderr, "\rrendering {}/{}", done, total);
    };
    if (!ijcv16->empty()) {
      Ijcv16ImportOptions import;
      import.sequence = *sequence;
      import.frame_count = options->first_frames > 0 ? options->first_frames : options->frame_count;
      import.seed = options->seed;
      import.noise = options->noise;
      import.overwrite = options->overwrite;
      const int written = importIjcv16Sequence(*ijcv16, import, *out, progress);
      if (tty) fmt::print(stderr, "\n");
      fmt::print("wrote {} frames of ijcv16 sequence {} to {}\n", written, *sequence, *out);
      return kExitOk;
    }
    const int written = synthesizeScenario(*options, *out, progress);
    if (tty) fmt::print(stderr, "\n");
    fmt::print("wrote {} frames of scenario '{}' to {}\n", written, options->scenario, *out);
    return kExitOk;
  };
}

}  // namespace hoi::cli
