#pragma once
// Renders a generated scenario into a sequence folder (docs/formats.md): depth 320x240 and
// colour 640x480 with the SR300 cameras, and for the benchmark scenarios ground_truth.json, the
// hand model (hand.json) and the object mesh (object.ply).
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace hoi {

struct SynthesisOptions {
  std::string scenario = "demo";
  int frame_count = 0;     // 0: the scenario's own length
  int first_frames = 0;    // write only the first N frames of that timeline (0: all), for short tests
  unsigned seed = 1;       // sensor noise
  std::string noise = "sr300";  // "sr300" or "none"
  bool overwrite = false;
};

// Names accepted by synthesizeScenario: demo, movebox, rotatebottle, handletoy.
const std::vector<std::string>& knownScenarios();

// Writes the scenario to `out`; progress(done, total) after each frame. Returns frames written.
int synthesizeScenario(const SynthesisOptions& options, const std::filesystem::path& out,
                       const std::function<void(int, int)>& progress = {});

}  // namespace hoi
