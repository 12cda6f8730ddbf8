#pragma once
// Renders a generated scenario into a sequence folder (DESIGN.md section 3).
#include <filesystem>
#include <functional>
#include <string>

namespace hoi {

struct SynthesisOptions {
  std::string scenario = "demo";
  int frame_count = 0;  // 0: the scenario's own length
  bool overwrite = false;
};

// Names accepted by synthesizeScenario (DESIGN.md: demo now; movebox, rotatebottle, handletoy
// with the benchmark issue).
const std::vector<std::string>& knownScenarios();

// Writes the scenario to `out`; progress(done, total) after each frame. Returns frames written.
int synthesizeScenario(const SynthesisOptions& options, const std::filesystem::path& out,
                       const std::function<void(int, int)>& progress = {});

}  // namespace hoi
