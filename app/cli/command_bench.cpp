// hoi bench --split dev|test --out DIR: the independent benchmark (docs/benchmarks.md). Generates the
// split once (MuJoCo ground truth, cached), runs every mode on every sequence, scores the runs and
// writes DIR/report.json, DIR/report.md, the runs and the plots.
#include <fmt/core.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli/commands.h"
#include "eval/metric_plots.h"
#include "base/error.h"
#include "base/json_io.h"
#include "pipeline/parameter_registry.h"
#include "pipeline/pipeline_options.h"
#include "pipeline/results_io.h"
#include "pipeline/sequence_run.h"
#include "pipeline/tracking_pipeline.h"
#include "sim/benchmark_evaluation.h"
#include "sim/benchmark_split.h"

namespace hoi::cli {
namespace {

namespace fs = std::filesystem;

struct BenchArguments {
  std::string split, out, kinematics = "tracker", modes = "bl,full", filter, config, cache, init = "truth", pose_prior;
  std::vector<std::string> assignments;
  int frames = 0;
  bool list = false;
  bool calibrate_hand = false;
};

std::vector<RefinementMode> parseModes(const std::string& text) {
  std::vector<RefinementMode> modes;
  std::stringstream stream(text);
  std::string name;
  while (std::getline(stream, name, ','))
    if (!name.empty()) modes.push_back(parseRefinementMode(name));
  if (modes.empty()) throw InputError("--modes", "names no mode", "give e.g. bl,full");
  return modes;
}

fs::path defaultCache() {
  if (const char* env = std::getenv("HOI_BENCH_CACHE")) return env;
  if (const char* xdg = std::getenv("XDG_CACHE_HOME")) return fs::path(xdg) / "hoi" / "bench";
  if (const char* home = std::getenv("HOME")) return fs::path(home) / ".cache" / "hoi" / "bench";
  return fs::temp_directory_path() / "hoi-bench";
}

// The stamp of a complete generated sequence: what made it. A folder without it (or with another)
// is made again.
nlohmann::json generationStamp(const BenchmarkSequenceSpec& spec) {
  return {{"generator", benchmarkGeneratorVersion()}, {"sequence", benchmarkListingJson({spec}).at(0)}};
}

bool generated(const fs::path& folder, const BenchmarkSequenceSpec& spec) {
  const fs::path stamp = folder / "generated.json";
  if (!fs::exists(stamp)) return false;
  try {
    return readJsonFile(stamp) == generationStamp(spec);
  } catch (const std::exception&) {
    return false;
  }
}

// Written into a temporary folder and renamed when complete: an interrupted or failed generation
// never leaves a folder that looks complete.
void generate(const BenchmarkSequenceSpec& spec, const fs::path& folder, const std::function<void(int, int)>& progress) {
  const fs::path temporary = folder.string() + ".partial-" + std::to_string(::getpid());
  fs::remove_all(temporary);
  try {
    writeBenchmarkSequence(spec, temporary, progress);
    writeJsonFileAtomically(temporary / "generated.json", generationStamp(spec));
  } catch (...) {
    std::error_code ignored;
    fs::remove_all(temporary, ignored);
    throw;
  }
  fs::remove_all(folder);
  fs::rename(temporary, folder);
}

std::string number(double v, int digits = 2) { return std::isfinite(v) ? fmt::format("{:.{}f}", v, digits) : "-"; }
std::string percent(double v) { return std::isfinite(v) ? fmt::format("{:.1f} %", 100.0 * v) : "-"; }

// The table of the split's means, one row per mode, and full against bl where both ran.
std::string reportMarkdown(const std::string& split, const std::string& kinematics, const std::string& init,
                           const std::vector<std::string>& mode_names, const std::vector<BenchmarkMetrics>& means,
                           const std::vector<BenchmarkSequenceSpec>& specs,
                           const std::vector<std::vector<BenchmarkMetrics>>& per_sequence) {
  std::string md = fmt::format("# hoi bench: split {}, kinematics {}{}\n\n", split, kinematics,
                               kinematics == "tracker" ? ", init " + init : std::string());
  if (init == "truth-each-frame")
    md += "Every frame's hand started from the ground truth of the frame before: the error of one frame's fit, "
          "without drift (a diagnostic, not the tracker's accuracy on a recording).\n\n";
  md += fmt::format("{} sequences; means over the sequences (each weighs the same).\n\n", specs.size());
  md += "| mode | tip px (seen / hidden) | tip mm (seen / hidden) | PCK AUC | implausible (paper / true) | "
        "penetration mm | intersection cm3 | sim. displacement mm | contact F1 | force error N | replay drift mm "
        "(tracked / true) | lost |\n|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (size_t k = 0; k < mode_names.size(); ++k) {
    const BenchmarkMetrics& m = means[k];
    md += fmt::format("| {} | {} ({} / {}) | {} ({} / {}) | {} | {} / {} | {} | {} | {} | {} | {} | {} / {} | {} |\n",
                      mode_names[k], number(m.tip_px), number(m.tip_px_visible), number(m.tip_px_hidden),
                      number(m.tip_mm), number(m.tip_mm_visible), number(m.tip_mm_hidden), number(m.pck_auc, 3),
                      percent(m.implausible_paper), percent(m.implausible_true), number(m.penetration_true_mm),
                      number(m.intersection_cm3), number(m.sim_displacement_mm, 1), number(m.contact_f1, 3),
                      number(m.force_error_n), number(m.replay_drift_mm, 1), number(m.replay_drift_true_mm, 1),
                      percent(m.lost_ratio));
  }
  int bl = -1, full = -1;
  for (size_t k = 0; k < mode_names.size(); ++k) {
    if (mode_names[k] == "bl") bl = static_cast<int>(k);
    if (mode_names[k] == "full") full = static_cast<int>(k);
  }
  if (bl >= 0 && full >= 0) {
    const auto change = [](double a, double b) { return std::isfinite(a) && a > 0 ? (b > a ? "+" : "") + number(100.0 * (b - a) / a, 1) + " %" : "-"; };
    md += fmt::format("\nfull against bl: tip px {} ({} -> {}), hidden tips in 3D {} ({} -> {} mm).\n",
                      change(means[bl].tip_px, means[full].tip_px), number(means[bl].tip_px), number(means[full].tip_px),
                      change(means[bl].tip_mm_hidden, means[full].tip_mm_hidden), number(means[bl].tip_mm_hidden),
                      number(means[full].tip_mm_hidden));
  }
  md += "\n## Per sequence (tip px / tip mm / hidden tips mm / implausible against the truth / lost)\n\n| sequence |";
  for (const auto& name : mode_names) md += " " + name + " |";
  md += "\n|---|";
  for (size_t k = 0; k < mode_names.size(); ++k) md += "---|";
  md += "\n";
  for (size_t s = 0; s < specs.size(); ++s) {
    md += "| " + specs[s].name + " |";
    for (size_t k = 0; k < mode_names.size(); ++k) {
      const BenchmarkMetrics& m = per_sequence[s][k];
      md += fmt::format(" {} / {} / {} / {} / {} |", number(m.tip_px), number(m.tip_mm, 1), number(m.tip_mm_hidden, 1),
                        percent(m.implausible_true), percent(m.lost_ratio));
    }
    md += "\n";
  }
  // object_surface_mm: the tracked live surface against the true one (a deform split's deformation).
  md += "\n## The object's live surface (mm from the tracked to the true surface; split mean, then per sequence)\n\n| |";
  for (const auto& name : mode_names) md += " " + name + " |";
  md += "\n|---|";
  for (size_t k = 0; k < mode_names.size(); ++k) md += "---|";
  md += "\n| mean |";
  for (size_t k = 0; k < mode_names.size(); ++k) md += " " + number(means[k].object_surface_mm) + " |";
  md += "\n";
  for (size_t s = 0; s < specs.size(); ++s) {
    md += "| " + specs[s].name + " |";
    for (size_t k = 0; k < mode_names.size(); ++k) md += " " + number(per_sequence[s][k].object_surface_mm) + " |";
    md += "\n";
  }
  return md;
}

void writePlots(const fs::path& folder, const std::vector<std::string>& mode_names, const std::vector<BenchmarkMetrics>& means,
                const std::vector<BenchmarkSequenceSpec>& specs, const std::vector<std::vector<BenchmarkMetrics>>& per_sequence,
                const std::vector<GroundTruth>& truths) {
  fs::create_directories(folder);
  LineChart pck{"Percentage of correct fingertips (split mean)", "threshold (px)", "fraction within", 0, 50, 0, 1, {}};
  for (size_t k = 0; k < mode_names.size(); ++k) {
    LineSeries line{mode_names[k], {}, {}};
    for (int tau = 0; tau <= 50; ++tau) {
      line.x.push_back(tau);
      line.y.push_back(means[k].pck[tau]);
    }
    pck.series.push_back(line);
  }
  writeChartPng(pck, folder / "pck.png");
  for (size_t s = 0; s < specs.size(); ++s) {
    const fs::path dir = folder / specs[s].name;
    fs::create_directories(dir);
    LineChart error{specs[s].name + ": fingertip error per frame", "frame", "mean tip error (px)", 0, 1, 0, 1, {}};
    for (size_t k = 0; k < mode_names.size(); ++k) {
      const BenchmarkMetrics& m = per_sequence[s][k];
      LineSeries line{mode_names[k], {}, {}};
      for (size_t i = 0; i < m.frame_indices.size(); ++i) {
        line.x.push_back(m.frame_indices[i]);
        line.y.push_back(m.per_frame_px[i]);
        error.x_max = std::max(error.x_max, double(m.frame_indices[i]));
        error.y_max = std::max(error.y_max, m.per_frame_px[i] * 1.1);
      }
      error.series.push_back(line);
    }
    writeChartPng(error, dir / "error_per_frame.png");
    // Contact timeline: per tip a band, the truth at its base and each mode above it.
    LineChart contacts{specs[s].name + ": contacts per tip (thumb at the bottom; truth, then each mode)", "frame",
                       "tip", 0, error.x_max, -0.2, kFingerCount, {}};
    const double step = 0.8 / (mode_names.size() + 1);
    LineSeries truth_line{"truth", {}, {}};
    for (int f = 0; f < kFingerCount; ++f) {
      for (const GroundTruthFrame& gt : truths[s].frames) {
        truth_line.x.push_back(gt.index);
        truth_line.y.push_back(f + (gt.contacts[f].in_contact ? step * 0.9 : 0.0));
      }
      truth_line.x.push_back(std::nan(""));
      truth_line.y.push_back(std::nan(""));
    }
    contacts.series.push_back(truth_line);
    for (size_t k = 0; k < mode_names.size(); ++k) {
      const BenchmarkMetrics& m = per_sequence[s][k];
      LineSeries line{mode_names[k], {}, {}};
      for (int f = 0; f < kFingerCount; ++f) {
        const double base = f + step * (k + 1);
        for (size_t i = 0; i < m.frame_indices.size(); ++i) {
          line.x.push_back(m.frame_indices[i]);
          line.y.push_back(base + (m.per_frame_contacts[i][f] ? step * 0.9 : 0.0));
        }
        line.x.push_back(std::nan(""));
        line.y.push_back(std::nan(""));
      }
      contacts.series.push_back(line);
    }
    writeChartPng(contacts, dir / "contacts.png");
  }
}

}  // namespace

CommandRunner registerBenchCommand(CLI::App& app) {
  auto args = std::make_shared<BenchArguments>();
  app.add_option("--split", args->split,
                 "dev (for choosing parameters) or test (for reporting); dev-deform and test-deform: soft objects that "
                 "bend or dent")
      ->required();
  app.add_option("--out", args->out, "folder for report.json, report.md, the runs and the plots");
  app.add_option("--kinematics", args->kinematics, "Stage I: tracker (the depth tracker) or perturbed-gt")
      ->check(CLI::IsMember({"tracker", "perturbed-gt"}))
      ->capture_default_str();
  app.add_option("--init", args->init,
                 "the tracker's first pose: truth (the ground truth's frame 0) or auto (the automatic start, as on a "
                 "recording without one), truth-each-frame (every frame's hand from the truth of the frame before: "
                 "one frame's fit without drift, a diagnostic)")
      ->check(CLI::IsMember({"truth", "auto", "truth-each-frame"}))
      ->capture_default_str();
  app.add_option("--modes", args->modes, "comma-separated modes of bl, cso, cso+fri, full")->capture_default_str();
  app.add_option("--filter", args->filter, "only the sequences whose name contains TEXT (e.g. egocentric, mug)");
  app.add_option("--set", args->assignments, "stage.field=value (repeatable); see hoi params");
  app.add_option("--config", args->config, "JSON parameter file ({\"stage\": {\"field\": value}})");
  app.add_option("--cache", args->cache, "where the generated split is kept (default: $HOI_BENCH_CACHE, else ~/.cache/hoi/bench)");
  app.add_option("--frames", args->frames, "run only the first N frames of each sequence (quick checks)")
      ->check(CLI::Range(0, 100000));
  app.add_flag("--calibrate-hand", args->calibrate_hand,
               "the tracker's hand calibrated on each sequence's first calibrate.frames frames (hoi calibrate-hand) even "
               "with calibrate.automatic off (on, the default hand is calibrated anyway)");
  app.add_option("--pose-prior", args->pose_prior,
                 "the hand ICP's finger-pose prior (hoi learn-pose-prior) instead of the shipped one; acts with "
                 "--set hand_icp.pose_prior_weight=W");
  app.add_flag("--list", args->list, "print the split's sequences as JSON and exit");
  return [args]() {
    const std::vector<BenchmarkSequenceSpec> specs = filterBenchmarkSplit(benchmarkSplit(args->split), args->filter);
    if (args->list) {
      fmt::print("{}\n", benchmarkListingJson(specs).dump(2));
      return kExitOk;
    }
    if (args->out.empty()) throw InputError("--out", "is required", "give the folder for the report");
    PipelineOptions options;
    ParameterRegistry registry = makeParameterRegistry(options);
    if (!args->config.empty()) registry.applyJson(readJsonFile(args->config), args->config);
    for (const auto& a : args->assignments) registry.applyAssignment(a);
    options.validate();
    const std::shared_ptr<const HandPosePrior> pose_prior =
        args->pose_prior.empty() ? nullptr : loadPosePrior(args->pose_prior, options);
    bool calibrated_any = false;  // some sequence's hand was calibrated
    const std::vector<RefinementMode> modes = parseModes(args->modes);
    std::vector<std::string> mode_names;
    for (RefinementMode m : modes) mode_names.push_back(refinementModeName(m));
    const fs::path out(args->out), cache = (args->cache.empty() ? defaultCache() : fs::path(args->cache)) / args->split;
    fs::create_directories(out);

    // Progress over the work: a frame generated or a frame run, with an ETA.
    double total_work = 0.0, done_work = 0.0;
    for (const auto& s : specs) total_work += s.interaction.frames * (1.0 + modes.size());
    const auto started = std::chrono::steady_clock::now();
    const bool tty = ::isatty(fileno(stderr));
    std::string stage;
    int last_percent = -100;
    const auto report = [&](double done) {
      const double fraction = std::min(1.0, done / total_work);
      const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
      const int pct = static_cast<int>(100.0 * fraction);
      if (!tty && pct / 10 == last_percent / 10) return;
      last_percent = pct;
      const double eta = fraction > 0.01 ? seconds * (1.0 - fraction) / fraction : 0.0;
      const int width = 30, filled = static_cast<int>(width * fraction);
      fmt::print(stderr, "{}[{}{}] {:3d} %  ETA {:4.0f} s  {:<60}{}", tty ? "\r" : "", std::string(filled, '#'),
                 std::string(width - filled, ' '), pct, eta, stage.substr(0, 60), tty ? "" : "\n");
    };

    std::vector<std::vector<BenchmarkMetrics>> per_sequence;
    std::vector<GroundTruth> truths;
    nlohmann::json sequences = nlohmann::json::array();
    std::string simulator;
    for (const BenchmarkSequenceSpec& spec_in : specs) {
      const fs::path folder = cache / spec_in.name;
      BenchmarkSequenceSpec spec = spec_in;
      const double frames = spec.interaction.frames;
      if (!generated(folder, spec)) {
        stage = "generating " + spec.name;
        const double before = done_work;
        generate(spec, folder, [&](int d, int t) { report(before + frames * d / std::max(1, t)); });
      }
      done_work += frames;
      report(done_work);
      const GroundTruth truth = readGroundTruth(folder / "ground_truth.json");
      simulator = truth.simulator;
      prepareBenchmarkObject(spec, folder);
      const SimulatedInteraction sim = simulateInteraction(spec.interaction);
      const Eigen::Isometry3d world_from_camera = benchmarkCameraPoseInWorld(spec, sim);
      const TrueObjectSurface true_surface(spec, sim, world_from_camera);
      std::vector<BenchmarkMetrics> metrics;
      nlohmann::json mode_blocks, calibration_json;
      std::unique_ptr<HandModel> calibrated;  // once per sequence, for every mode
      const fs::path run_dir = out / "runs" / spec.name;
      fs::create_directories(run_dir);
      for (size_t k = 0; k < modes.size(); ++k) {
        stage = mode_names[k] + " on " + spec.name;
        const double before = done_work;
        const auto progress = [&](int d, int t) { report(before + frames * d / std::max(1, t)); };
        std::vector<FrameResult> results;
        std::unique_ptr<HandModel> hand;
        SequenceInfo info;
        double surface_sum_m = 0.0;
        int surface_frames = 0;
        std::string object_model, object_canonical_model;
        DistanceQuery object_model_distance{DistanceQuery::kNearestVertex};
        if (args->kinematics == "tracker") {
          TrackerInputs inputs =
              loadTrackerInputs(folder, {}, {}, args->init == "auto" ? TrackerStart::kAutomatic : TrackerStart::kPoseOrTruth);
          if (inputs.initialisation.empty()) startAutomatically(inputs, options);
          if (args->init == "truth-each-frame") restartFromTruthEachFrame(inputs, folder);
          // The default hand is calibrated as `hoi run` calibrates it (calibrate.automatic), or on request.
          if (args->calibrate_hand || (options.calibrate.automatic && inputs.default_hand)) {
            calibrated_any = true;
            if (!calibrated) {
              stage = "calibrating the hand on " + spec.name;
              report(before);
              const HandModel true_hand = HandModel::load(folder / truth.true_hand_file);
              // The simulated hand's size against the tracker's own, before calibration.
              const double true_length_scale = true_hand.handLengthM() / inputs.hand->handLengthM();
              const double true_width_scale = true_hand.palmWidthM() / inputs.hand->palmWidthM();
              const HandCalibration calibration = calibrateTrackerHand(inputs, options);
              calibrated = std::make_unique<HandModel>(calibration.hand);
              calibration_json = {{"length_scale", calibration.length_scale},
                                  {"width_scale", calibration.width_scale},
                                  {"score", calibration.score},
                                  {"unscaled_score", calibration.unscaled_score},
                                  {"true_length_scale", true_length_scale},
                                  {"true_width_scale", true_width_scale}};
            }
            *inputs.hand = *calibrated;
          }
          inputs.pose_prior = pose_prior;
          info = inputs.source->info();
          // object_surface_mm: the live model at the run's pose against the true live surface.
          const TrackerFrameObserver measure_surface = [&](const FrameResult& result, const TrackingPipeline& pipeline) {
            const std::shared_ptr<const ObjectShape> model = pipeline.objectModel();
            if (!model || model->mesh().vertices.empty()) return;
            const double d = true_surface.meanDistanceM(
                result.index,
                TrueObjectSurface::livePoints(model->mesh(), pipeline.tracker().objectSurfaceSeen(), result.object_pose));
            if (std::isfinite(d)) surface_sum_m += d, ++surface_frames;
          };
          TrackerObjectModel tracked_object;
          results = runTracker(inputs, options, modes[k], args->frames, {progress}, &tracked_object, measure_surface);
          hand = std::move(inputs.hand);
          // object.nonrigid: the fused model and its canonical surface beside the run, as hoi run
          // writes them, so that the workbench draws each frame's deformed object.
          if (tracked_object.fused && tracked_object.canonical_surface) {
            object_model = mode_names[k] + ".object.ply";
            object_canonical_model = mode_names[k] + ".object.canonical.ply";
            object_model_distance = tracked_object.fused->distanceQuery();
            saveTriangleMeshPly(tracked_object.fused->mesh(), run_dir / object_model);
            saveTriangleMeshPly(*tracked_object.canonical_surface, run_dir / object_canonical_model);
          }
        } else {
          PerturbedGtInputs inputs = loadPerturbedGtInputs(folder);
          info = inputs.source->info();
          results = runPerturbedGroundTruth(inputs, options, modes[k], args->frames, {progress});
          hand = std::move(inputs.hand);
        }
        done_work += frames;
        report(done_work);
        writeResults(run_dir / (mode_names[k] + ".json"), spec.name, mode_names[k], args->kinematics, registry.toJson(),
                     results, object_model, object_model_distance, args->kinematics == "tracker" ? hand.get() : nullptr,
                     object_canonical_model);
        metrics.push_back(evaluateBenchmarkRun(results, truth, sim, world_from_camera, *hand, info.cameras));
        if (surface_frames > 0) {
          metrics.back().object_surface_mm = 1000.0 * surface_sum_m / surface_frames;
          metrics.back().surface_frames = surface_frames;
        }
        mode_blocks[mode_names[k]] = benchmarkMetricsJson(metrics.back());
      }
      sequences.push_back({{"name", spec.name},
                           {"path", fs::absolute(folder).string()},
                           {"object", spec.object},
                           {"family", spec.interaction.object.family},
                           {"camera", spec.camera},
                           {"depth_size", {spec.depth_width, spec.depth_height}},
                           {"task", spec.interaction.task},
                           {"frames", spec.interaction.frames},
                           {"seed", spec.seed},
                           {"modes", mode_blocks}});
      if (!calibration_json.is_null()) sequences.back()["hand_calibration"] = calibration_json;
      if (spec.deformation.active()) sequences.back()["deformation"] = objectDeformationKindName(spec.deformation.kind);
      per_sequence.push_back(std::move(metrics));
      truths.push_back(truth);
    }
    if (tty) fmt::print(stderr, "\n");

    std::vector<BenchmarkMetrics> means;
    nlohmann::json mode_means;
    for (size_t k = 0; k < modes.size(); ++k) {
      std::vector<BenchmarkMetrics> column;
      for (const auto& row : per_sequence) column.push_back(row[k]);
      means.push_back(averageBenchmarkMetrics(column));
      mode_means[mode_names[k]] = benchmarkMetricsJson(means.back());
    }
    const nlohmann::json report_json = {{"split", args->split},       {"kinematics", args->kinematics}, {"init", args->init},
                                        {"calibrate_hand", calibrated_any},
                                        {"pose_prior", pose_prior ? args->pose_prior + " (" + pose_prior->source() + ")" : "shipped"},
                                        {"generator", benchmarkGeneratorVersion()}, {"simulator", simulator},
                                        {"parameters", registry.toJson()}, {"sequences", sequences},
                                        {"modes", mode_means}};
    writeJsonFileAtomically(out / "report.json", report_json);
    const std::string md = reportMarkdown(args->split, args->kinematics, args->init, mode_names, means, specs, per_sequence);
    {
      const fs::path temporary = out / "report.md.tmp";
      std::ofstream file(temporary);
      file << md;
      if (!file) throw InputError(temporary.string(), "cannot be written");
      file.close();
      fs::rename(temporary, out / "report.md");
    }
    writePlots(out / "plots", mode_names, means, specs, per_sequence, truths);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    fmt::print("{}", md);
    fmt::print("\nhoi bench: {} sequences of {} in {:.0f} s -> {}\n", specs.size(), args->split, seconds,
               (out / "report.md").string());
    return kExitOk;
  };
}

}  // namespace hoi::cli
