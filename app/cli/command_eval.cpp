// hoi eval --sequence SEQ --results R1.json [R2.json ...]: the paper's Tables 1 and 2.
#include <fmt/core.h>

#include <memory>
#include <nlohmann/json.hpp>

#include "cli/commands.h"
#include "eval/metrics.h"
#include "io/error.h"
#include "io/json_io.h"
#include "synth/ground_truth.h"

namespace hoi::cli {

CommandRunner registerEvalCommand(CLI::App& app) {
  struct Arguments {
    std::string sequence, json, labels;
    std::vector<std::string> results;
    double contact_eps_m = 0.004;
  };
  auto args = std::make_shared<Arguments>();
  app.add_option("--sequence", args->sequence, "sequence folder with ground_truth.json")->required();
  app.add_option("--results", args->results, "results.json of one or more modes")->required();
  app.add_option("--json", args->json, "also write the metrics as JSON");
  app.add_option("--contact-eps", args->contact_eps_m, "a tip this close to the surface is in contact (m)")
      ->check(CLI::Range(0.0, 0.1))
      ->capture_default_str();
  return [args]() {
    const std::filesystem::path gt_path = std::filesystem::path(args->sequence) / "ground_truth.json";
    const GroundTruth truth = readGroundTruth(gt_path);
    nlohmann::json out;
    fmt::print("{:<10} {:>7} {:>14} {:>14} {:>9} {:>12}\n", "mode", "frames", "px error", "tip error mm", "PCK AUC",
               "implausible");
    for (const auto& path : args->results) {
      const ResultSummary results = readResults(path);
      const ModeMetrics m = evaluateResults(results, truth, args->contact_eps_m);
      fmt::print("{:<10} {:>7} {:>14.2f} {:>14.2f} {:>9.3f} {:>11.1f}%\n", m.mode, m.frames, m.mean_px_error,
                 m.mean_tip_error_mm, m.pck_auc, 100.0 * m.implausible_ratio);
      out["modes"][m.mode] = {{"mean_px_error", m.mean_px_error},
                              {"mean_tip_error_mm", m.mean_tip_error_mm},
                              {"pck_auc", m.pck_auc},
                              {"pck", m.pck},
                              {"implausible_ratio", m.implausible_ratio},
                              {"held_frames", m.held_frames},
                              {"frames", m.frames},
                              {"median_physics_ms", results.median_physics_ms}};
    }
    fmt::print("paper (Table 1, px): bl 11.58, cso 10.22, cso+fri 11.20, full 9.67; (Table 2) implausible 54.7% -> 2.0%\n");
    if (!args->json.empty()) writeJsonFileAtomically(args->json, out);
    return kExitOk;
  };
}

}  // namespace hoi::cli
