// hoi eval --sequence SEQ --results R1.json [R2.json ...] [--labels LABELS] [--json OUT] [--plots DIR]
// [--breakdown]: the paper's Table 1 (pixel error), Fig. 5 (PCK) and Table 2 (implausible ratio) per
// mode, and where the pixel error lies.
#include <fmt/core.h>

#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>

#include "cli/commands.h"
#include "eval/fingertip_labels.h"
#include "eval/metric_plots.h"
#include "eval/metrics.h"
#include "eval/physical_metrics.h"
#include "base/error.h"
#include "base/json_io.h"
#include "io/sequence_folder.h"
#include "pipeline/sequence_run.h"
#include "io/ground_truth.h"

namespace hoi::cli {

namespace {

nlohmann::json optionalNumber(const std::optional<double>& value) {
  return value ? nlohmann::json(*value) : nlohmann::json(nullptr);
}

std::string formatted(const std::optional<double>& value, const char* format, double scale = 1.0) {
  return value ? fmt::format(fmt::runtime(format), scale * *value) : std::string("n/a");
}

nlohmann::json breakdownJson(const ModeMetrics& m) {
  nlohmann::json rows = nlohmann::json::array();
  for (const ErrorShare& b : m.px_error_breakdown)
    rows.push_back({{"phase", holdPhaseName(b.phase)},
                    {"tips", tipStateName(b.tip)},
                    {"tip_frames", b.tips},
                    {"share_px", b.share_px},
                    {"mean_px", b.mean_px}});
  return rows;
}

// One row per bucket any mode has, one column per mode: the bucket's share of the mean pixel error
// and, in brackets, its own mean.
void printBreakdown(const std::vector<ModeMetrics>& modes) {
  fmt::print("\nwhere the pixel error lies: share of the mean px error (the bucket's own mean px)\n");
  fmt::print("{:<35}", "phase / tips");
  for (const ModeMetrics& m : modes) fmt::print(" {:>16}", m.mode);
  fmt::print("\n");
  for (const ErrorBucket& bucket : errorBuckets(modes)) {
    fmt::print("{:<35}", holdPhaseName(bucket.first) + " / " + tipStateName(bucket.second));
    for (const ModeMetrics& m : modes) {
      const ErrorShare* share = findErrorShare(m, bucket);
      fmt::print(" {:>16}", share ? fmt::format("{:.2f} ({:.1f})", share->share_px, share->mean_px) : std::string("-"));
    }
    fmt::print("\n");
  }
}

// The physical metrics' fields, for a mode's JSON object.
void addPhysicalJson(const PhysicalMetrics& p, nlohmann::json* out) {
  (*out)["object_translation_error_mm"] = optionalNumber(p.object_translation_error_mm);
  (*out)["object_rotation_error_deg"] = optionalNumber(p.object_rotation_error_deg);
  (*out)["physics_frames"] = p.physics_frames;
  (*out)["median_residual_force_n"] = optionalNumber(p.median_residual_force_n);
  (*out)["median_residual_torque_nm"] = optionalNumber(p.median_residual_torque_nm);
  (*out)["mean_penetration_mm"] = optionalNumber(p.mean_penetration_mm);
  (*out)["max_penetration_mm"] = optionalNumber(p.max_penetration_mm);
  (*out)["loaded_tip_frames"] = p.loaded_tip_frames;
  (*out)["mean_loaded_slide_mm"] = optionalNumber(p.mean_loaded_slide_mm);
}

void printPhysical(const std::vector<PhysicalMetrics>& rows, const std::string& note) {
  fmt::print("\nphysical accuracy against the ground truth{}\n", note);
  fmt::print("{:<13} {:>9} {:>10} {:>10} {:>12} {:>20} {:>15}\n", "mode", "object mm", "object deg", "residual N",
             "residual N m", "penetration mm (max)", "loaded slide mm");
  for (const PhysicalMetrics& p : rows) {
    const std::string penetration =
        p.mean_penetration_mm ? fmt::format("{:.2f} ({:.1f})", *p.mean_penetration_mm, *p.max_penetration_mm) : "n/a";
    fmt::print("{:<13} {:>9} {:>10} {:>10} {:>12} {:>20} {:>15}\n", p.mode, formatted(p.object_translation_error_mm, "{:.2f}"),
               formatted(p.object_rotation_error_deg, "{:.2f}"), formatted(p.median_residual_force_n, "{:.3f}"),
               formatted(p.median_residual_torque_nm, "{:.4f}"), penetration, formatted(p.mean_loaded_slide_mm, "{:.2f}"));
  }
  fmt::print("(object: mean error of W; residual: median |unexplained force| and torque over the physics frames; "
             "penetration: the deepest hand sphere in the true object, mean over frames; loaded slide: mm a frame a tip "
             "moves over the object while the truth loads it)\n");
}

}  // namespace

CommandRunner registerEvalCommand(CLI::App& app) {
  struct Arguments {
    std::string sequence, json, labels, plots;
    std::vector<std::string> results;
    double contact_eps_m = 0.004;
    bool breakdown = false;
  };
  auto args = std::make_shared<Arguments>();
  app.add_option("--sequence", args->sequence, "sequence folder (its ground_truth.json is the reference without --labels)")
      ->required();
  app.add_option("--results", args->results, "results.json of one or more modes")->required();
  app.add_option("--labels", args->labels, "fingertip label file to evaluate against instead of the ground truth");
  app.add_option("--json", args->json, "also write the metrics as JSON");
  app.add_option("--plots", args->plots, "write pck.{png,svg,csv} and per_frame_error.{png,svg,csv} into this folder");
  app.add_option("--contact-eps", args->contact_eps_m, "a tip this close to the surface is in contact (m)")
      ->check(CLI::Range(0.0, 0.1))
      ->capture_default_str();
  app.add_flag("--breakdown", args->breakdown,
               "also print where the pixel error lies: before the hold, held, after it; touching or free, seen or hidden");
  return [args]() {
    const std::filesystem::path folder(args->sequence);
    const std::filesystem::path gt_path = folder / "ground_truth.json";
    std::optional<GroundTruth> truth;
    if (std::filesystem::exists(gt_path) || args->labels.empty()) truth = readGroundTruth(gt_path);
    TipReference reference;
    if (!args->labels.empty()) {
      const SequenceFolderSource sequence(folder);
      const FingertipLabels labels = readLabels(args->labels);
      requireLabelsMatchSequence(labels, sequence.info(), args->labels);
      if (labels.frames.empty()) throw InputError(args->labels, "holds no labelled frame", "label some frames first");
      reference = referenceFromLabels(labels, "labels " + std::filesystem::path(args->labels).filename().string(),
                                      truth ? &*truth : nullptr);
    } else {
      reference = referenceFromGroundTruth(*truth);
    }
    // The metrics beyond the tips need the true object and the hand its theta poses; without them
    // the penetration is left out.
    std::unique_ptr<ObjectShape> true_object;
    std::optional<HandModel> hand;
    std::string physical_note;
    if (truth) {
      try {
        true_object = loadObjectModel(folder, *truth);
        if (!truth->hand_model_file.empty()) hand = HandModel::load(folder / truth->hand_model_file);
      } catch (const InputError& e) {
        physical_note = fmt::format(" (no penetration: {})", e.what());
      }
    }
    std::vector<ModeMetrics> modes;
    std::vector<PhysicalMetrics> physical;
    std::vector<double> physics_ms;
    bool every_run_has_a_hand = true;
    for (const auto& path : args->results) {
      const ResultSummary results = readResults(path);
      modes.push_back(evaluateResults(results, reference, args->contact_eps_m));
      if (truth) physical.push_back(evaluatePhysicalAccuracy(results, *truth, true_object.get(), hand ? &*hand : nullptr));
      physics_ms.push_back(results.median_physics_ms);
      every_run_has_a_hand = every_run_has_a_hand && results.hand_model.has_value();
    }
    // Results that carry their own hand (hoi run writes it) are measured on it.
    if (truth && !hand && physical_note.empty() && !every_run_has_a_hand)
      physical_note = " (no penetration for runs without their hand: ground_truth.json names no hand model)";

    fmt::print("against {}\n", reference.name);
    fmt::print("{:<10} {:>7} {:>6} {:>10} {:>13} {:>8} {:>12}\n", "mode", "frames", "tips", "px error",
               "tip error mm", "PCK AUC", "implausible");
    nlohmann::json out;
    out["reference"] = reference.name;
    for (size_t k = 0; k < modes.size(); ++k) {
      const ModeMetrics& m = modes[k];
      fmt::print("{:<10} {:>7} {:>6} {:>10.2f} {:>13} {:>8.3f} {:>12}\n", m.mode, m.frames, m.tips, m.mean_px_error,
                 formatted(m.mean_tip_error_mm, "{:.2f}"), m.pck_auc, formatted(m.implausible_ratio, "{:.1f}%", 100.0));
      out["modes"][m.mode] = {{"mean_px_error", m.mean_px_error},
                              {"mean_tip_error_mm", optionalNumber(m.mean_tip_error_mm)},
                              {"pck_auc", m.pck_auc},
                              {"pck", m.pck},
                              {"implausible_ratio", optionalNumber(m.implausible_ratio)},
                              {"held_frames", m.held_frames},
                              {"frames", m.frames},
                              {"tips", m.tips},
                              {"median_physics_ms", physics_ms[k]},
                              {"px_error_breakdown", breakdownJson(m)}};
      if (truth) addPhysicalJson(physical[k], &out["modes"][m.mode]);
    }
    fmt::print("paper (Table 1, px): bl 11.58, cso 10.22, cso+fri 11.20, full 9.67; (Table 2) implausible 54.7% -> 2.0%\n");
    if (truth) {
      const PhysicalMetrics own = groundTruthPhysicalAccuracy(*truth, true_object.get(), hand ? &*hand : nullptr);
      physical.push_back(own);
      printPhysical(physical, physical_note);
      out["ground_truth"] = {{"mean_penetration_mm", optionalNumber(own.mean_penetration_mm)},
                             {"max_penetration_mm", optionalNumber(own.max_penetration_mm)},
                             {"loaded_tip_frames", own.loaded_tip_frames},
                             {"mean_loaded_slide_mm", optionalNumber(own.mean_loaded_slide_mm)}};
    }
    if (args->breakdown) printBreakdown(modes);
    if (!args->json.empty()) writeJsonFileAtomically(args->json, out);
    if (!args->plots.empty()) {
      writeEvaluationPlots(modes, reference.name, args->plots);
      fmt::print("plots: {}/pck.png, pck.svg, pck.csv, per_frame_error.png, .svg, .csv\n", args->plots);
    }
    return kExitOk;
  };
}

}  // namespace hoi::cli
