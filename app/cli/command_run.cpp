// hoi run SEQ --mode MODE --out results.json: Stage I (the depth tracker, or perturbed-gt) and Stages II-III.
#include <fmt/core.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <memory>
#include <optional>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "cli/commands.h"
#include "base/error.h"
#include "base/json_io.h"
#include "io/sequence_folder.h"
#include "object/object_shape.h"
#include "pipeline/perturbed_ground_truth.h"
#include "pipeline/physics_refiner.h"
#include "pipeline/results_io.h"
#include "pipeline/run_checkpoint.h"
#include "pipeline/sequence_run.h"
#include "pipeline/tracking_pipeline.h"
#include "tracking/segmentation_image.h"
#include "io/ground_truth.h"

namespace hoi::cli {
namespace {

std::atomic<bool> g_interrupted{false};  // set by SIGINT or SIGTERM: checkpoint and stop after the current frame
void onInterrupt(int) { g_interrupted = true; }

// SIGINT and SIGTERM set g_interrupted while it lives; the previous handlers come back after.
class InterruptHandlers {
 public:
  InterruptHandlers() : int_(std::signal(SIGINT, onInterrupt)), term_(std::signal(SIGTERM, onInterrupt)) { g_interrupted = false; }
  ~InterruptHandlers() {
    std::signal(SIGINT, int_);
    std::signal(SIGTERM, term_);
  }
  InterruptHandlers(const InterruptHandlers&) = delete;
  InterruptHandlers& operator=(const InterruptHandlers&) = delete;

 private:
  void (*int_)(int);
  void (*term_)(int);
};

// How much of the fused model no view saw, and what to do when that is much: the physics puts the
// contacts of the fingers there (docs/tracker.md, failure modes).
std::string unseenSurfaceReport(double fraction, double hidden_depth_m) {
  std::string report = fmt::format("tracker: {:.0f} % of the fused object's surface was never seen", 100.0 * fraction);
  if (fraction < 0.3) return report;  // a box turned all round in front of the camera: 19 %
  return report + fmt::format(
                      " (its back is a guess, {:.0f} mm deep by tsdf.hidden_depth_m): the hidden fingers' contacts lie "
                      "on it; give the object's mesh with --object-model, or turn the object in front of the camera "
                      "before the grasp",
                      1000.0 * hidden_depth_m);
}

struct RunArguments {
  std::string sequence, mode = "full", kinematics = "tracker", out, config, hand, init_pose, save_model, object_model,
      save_segmentation, init = "default", pose_prior;
  std::vector<std::string> assignments;
  int frames = 0;
  bool resume = false;
  int checkpoint_every = 100;
};

// A file argument as the checkpoint compares it: absolute, or empty.
std::string absoluteOrEmpty(const std::string& path) {
  return path.empty() ? std::string() : std::filesystem::absolute(path).lexically_normal().string();
}

// What a resumed run must share with the interrupted one (RunCheckpointFiles' header).
nlohmann::json checkpointHeader(const RunArguments& args, const nlohmann::json& parameters) {
  return {{"sequence", absoluteOrEmpty(args.sequence)}, {"mode", args.mode},           {"kinematics", args.kinematics},
          {"frames", args.frames},                      {"parameters", parameters},    {"hand", absoluteOrEmpty(args.hand)},
          {"object_model", absoluteOrEmpty(args.object_model)},
          {"pose_prior", absoluteOrEmpty(args.pose_prior)},
          // Only the restarts change the frames after the start (a resumed run's start is its checkpoint).
          {"hand_restarts", args.init == "truth-each-frame" ? "from the truth each frame" : "never"}};
}

// Throws InputError naming the first field in which the interrupted run's command differs.
void requireSameRun(const nlohmann::json& interrupted, const nlohmann::json& now, const std::string& checkpoint) {
  for (const auto& [key, value] : now.items())
    if (!interrupted.contains(key) || interrupted[key] != value)
      throw InputError(checkpoint, "was written by a run with another " + key + " (" +
                                       (interrupted.contains(key) ? interrupted[key].dump() : "none") + ", now " +
                                       value.dump() + ")",
                       "resume with the command that was interrupted, or run again without --resume");
}

}  // namespace

CommandRunner registerRunCommand(CLI::App& app) {
  auto args = std::make_shared<RunArguments>();
  app.add_option("SEQ", args->sequence, "sequence folder")->required();
  app.add_option("--mode", args->mode, "bl, cso, cso+fri or full")
      ->check(CLI::IsMember({"bl", "cso", "cso+fri", "full", "cso+fri+conf"}))
      ->capture_default_str();
  app.add_option("--kinematics", args->kinematics,
                 "Stage I: tracker (the depth tracker) or perturbed-gt (the ground truth with a tracker's typical errors)")
      ->check(CLI::IsMember({"tracker", "perturbed-gt"}))
      ->capture_default_str();
  app.add_option("--hand", args->hand, "sphere-mesh hand (JSON) for the tracker; default: the sequence's");
  app.add_option("--init", args->init,
                 "the tracker's first pose: default (--init-pose, else the ground truth, else automatic), auto (find the "
                 "hand and the object in the first frame even where a ground truth exists), truth-each-frame (the "
                 "ground truth's frame 0, and every later frame's hand from the truth of the frame before: one frame's "
                 "fit without drift, a diagnostic)")
      ->check(CLI::IsMember({"default", "auto", "truth-each-frame"}))
      ->capture_default_str();
  app.add_option("--init-pose", args->init_pose, "hoi-pose/1 file with the first frame's theta and object pose (tracker); "
                                                 "default: the ground truth's first frame");
  app.add_option("--object-model", args->object_model,
                 "a known object mesh (PLY or OBJ, metres, the object's canonical frame) for the tracker instead of "
                 "fusing one; complete from the first frame");
  app.add_option("--pose-prior", args->pose_prior,
                 "the hand ICP's finger-pose prior (hoi learn-pose-prior) instead of the shipped one; acts with "
                 "--set hand_icp.pose_prior_weight=W");
  app.add_option("--save-model", args->save_model,
                 "where the tracker's fused object surface goes (PLY, canonical frame, m); default: OUT.object.ply");
  app.add_option("--save-segmentation", args->save_segmentation,
                 "a folder for one PNG per frame of the tracker's pixel classes (hand red, object blue, arm orange, "
                 "background grey, no depth black; the tracked tips as white rings)");
  app.add_option("--out", args->out, "results.json to write")->required();
  app.add_option("--set", args->assignments, "stage.field=value (repeatable); see hoi params");
  app.add_option("--config", args->config, "JSON parameter file ({\"stage\": {\"field\": value}})");
  app.add_option("--frames", args->frames, "process only the first N frames")->check(CLI::Range(0, 1000000));
  app.add_flag("--resume", args->resume,
               "continue an interrupted run of the same command from OUT.checkpoint (written on Ctrl-C, on SIGTERM "
               "and every --checkpoint-every frames); the results equal an uninterrupted run's");
  app.add_option("--checkpoint-every", args->checkpoint_every,
                 "frames between checkpoints (OUT.checkpoint and OUT.journal, removed once the run finishes); 0: only "
                 "when interrupted")
      ->check(CLI::Range(0, 1000000))
      ->capture_default_str();
  return [args]() {
    PipelineOptions options;
    ParameterRegistry registry = makeParameterRegistry(options);
    if (!args->config.empty()) registry.applyJson(readJsonFile(args->config), args->config);
    for (const auto& a : args->assignments) registry.applyAssignment(a);
    options.validate();
    const RefinementMode mode = parseRefinementMode(args->mode);

    const bool tty = ::isatty(fileno(stderr));
    const auto started = std::chrono::steady_clock::now();
    int first_done = -1;  // a resumed run counts its speed from the frames it computes
    auto progress = [&](int done, int total) {
      if (first_done < 0) first_done = done - 1;
      if (!tty || (done % 5 != 1 && done != total)) return;
      const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
      const int width = 30, filled = total > 0 ? width * done / total : width;
      fmt::print(stderr, "\r{} [{}{}] {}/{} {:.1f} fps", refinementModeName(mode), std::string(filled, '#'),
                 std::string(width - filled, ' '), done, total, seconds > 0 ? (done - first_done) / seconds : 0.0);
    };

    // Checkpoints (pipeline/run_checkpoint.h): a resumed run continues the interrupted one's.
    RunCheckpointFiles checkpoints(args->out);
    nlohmann::json header = checkpointHeader(*args, registry.toJson());
    std::optional<RunCheckpointFiles::Loaded> resumed;
    if (args->resume) {
      resumed = checkpoints.load(options.optimizer.friction_mu);
      requireSameRun(resumed->header, header, checkpoints.checkpointPath().string());
      fmt::print("resume: {} frames from {}\n", resumed->checkpoint.frames.size(), checkpoints.checkpointPath().string());
    } else {
      checkpoints.discard();
    }
    RunControl control(progress, &g_interrupted);
    control.checkpoint_every_frames = args->checkpoint_every;
    control.resume = resumed ? &resumed->checkpoint : nullptr;
    size_t checkpointed_frames = 0;
    control.checkpoint = [&](const std::vector<FrameResult>& frames, const std::string& state) {
      checkpoints.save(header, frames, state);
      checkpointed_frames = frames.size();
    };
    const InterruptHandlers interrupt_handlers;
    std::vector<FrameResult> results;
    std::string name, object_model, object_canonical_model, object_report;
    DistanceQuery object_model_distance{DistanceQuery::kNearestVertex};
    std::optional<HandModel> tracked_hand;  // the tracker's hand, written into the results
    try {
      if (args->kinematics == "tracker") {
        if (args->init != "default" && !args->init_pose.empty())
          throw InputError("--init " + args->init, "and --init-pose both give the first pose", "pass one of them");
        const bool each_frame = args->init == "truth-each-frame";
        if (each_frame && !std::filesystem::exists(std::filesystem::path(args->sequence) / "ground_truth.json"))
          throw InputError((std::filesystem::path(args->sequence) / "ground_truth.json").string(), "does not exist",
                           "--init truth-each-frame needs the true hand pose of every frame");
        TrackerInputs inputs = loadTrackerInputs(args->sequence, args->hand, resumed ? "" : args->init_pose,
                                                 args->init == "auto" || resumed ? TrackerStart::kAutomatic
                                                 : each_frame                    ? TrackerStart::kPoseOrTruth
                                                                                 : TrackerStart::kPoseTruthOrAutomatic);
        if (each_frame) restartFromTruthEachFrame(inputs, args->sequence);
        if (resumed) {  // the interrupted run's hand (calibrated, say), its poses from the checkpoint's state
          if (!resumed->header.contains("hand_model"))
            throw InputError(checkpoints.checkpointPath().string(), "holds no hand model", "run again without --resume");
          *inputs.hand = HandModel::fromJson(resumed->header["hand_model"], checkpoints.checkpointPath().string() + ": hand_model");
          inputs.default_hand = false;
          inputs.initialisation = "checkpoint after frame " + std::to_string(resumed->checkpoint.frames.size());
        } else if (inputs.initialisation.empty()) {
          startAutomatically(inputs, options);
        }
        name = inputs.source->info().name;
        fmt::print("tracker: initialised from the {}\n", inputs.initialisation);
        if (each_frame)
          fmt::print("tracker: every frame's hand starts from the ground truth of the frame before (--init truth-each-frame)\n");
        if (!args->object_model.empty()) {
          inputs.known_object = loadKnownObjectModel(args->object_model, options.tracker.tsdf.voxelSizeM());
          fmt::print("tracker: known object model {} ({} vertices), no fusion\n", args->object_model,
                     inputs.known_object->mesh().vertices.size());
        }
        if (!args->pose_prior.empty()) {
          inputs.pose_prior = loadPosePrior(args->pose_prior, options);
          fmt::print("tracker: finger-pose prior {} ({} poses of {})\n", args->pose_prior, inputs.pose_prior->frames(),
                     inputs.pose_prior->source());
        }
        if (const std::optional<HandCalibration> calibration = calibrateDefaultHand(inputs, options))
          fmt::print("tracker: the default hand calibrated on {} frames: {} (calibrate.automatic; --hand FILE or --set "
                     "calibrate.automatic=false keeps a hand as it is)\n",
                     options.calibrate.frames, calibration->summary());
        tracked_hand = *inputs.hand;
        header["hand_model"] = tracked_hand->toJson();
        TrackerObjectModel tracked_object;
        TrackerFrameObserver save_segmentation;
        if (!args->save_segmentation.empty()) {
          const std::filesystem::path folder(args->save_segmentation);
          std::error_code error;
          std::filesystem::create_directories(folder, error);
          if (error) throw InputError(folder.string(), "cannot be created: " + error.message(), "give a writable folder");
          save_segmentation = [folder](const FrameResult& result, const TrackingPipeline& pipeline) {
            const PinholeIntrinsics& depth = pipeline.tracker().trackingIntrinsics();
            std::array<Eigen::Vector3d, kFingerCount> tips;
            for (int f = 0; f < kFingerCount; ++f) tips[f] = result.tips[f].final_tip;
            const std::filesystem::path file = folder / fmt::format("{:06d}.png", result.index);
            if (!cv::imwrite(file.string(), renderPixelClasses(pipeline.tracker().pixelClasses(), depth, tips)))
              throw InputError(file.string(), "cannot be written", "give a writable folder");
          };
        }
        results = runTracker(inputs, options, mode, args->frames, control, &tracked_object, save_segmentation);
        // The fused model goes beside the results (the workbench re-solves frames against it).
        const std::shared_ptr<const ObjectShape>& fused = tracked_object.fused;
        if (fused && !fused->mesh().empty()) {
          if (!inputs.known_object)
            object_report = unseenSurfaceReport(tracked_object.unseen_surface_fraction, options.tracker.tsdf.hidden_depth_m);
          const std::filesystem::path out(args->out);
          const std::filesystem::path model = args->save_model.empty()
                                                  ? out.parent_path() / (out.stem().string() + ".object.ply")
                                                  : std::filesystem::path(args->save_model);
          saveTriangleMeshPly(fused->mesh(), model);
          object_model_distance = fused->distanceQuery();
          object_model = model.parent_path() == out.parent_path() ? model.filename().string()
                                                                    : std::filesystem::absolute(model).string();
          // object.nonrigid: the surface before the deformation, which each frame's object_deformation
          // warps (the workbench draws every frame's deformed surface from it).
          if (tracked_object.canonical_surface) {
            const std::filesystem::path canonical = model.parent_path() / (model.stem().string() + ".canonical.ply");
            saveTriangleMeshPly(*tracked_object.canonical_surface, canonical);
            object_canonical_model = canonical.parent_path() == out.parent_path()
                                         ? canonical.filename().string()
                                         : std::filesystem::absolute(canonical).string();
          }
        }
      } else {
        if (!args->object_model.empty())
          throw InputError("--object-model", "is for the tracker", "perturbed-gt uses the sequence's own object model");
        PerturbedGtInputs inputs = loadPerturbedGtInputs(args->sequence);
        name = inputs.source->info().name;
        results = runPerturbedGroundTruth(inputs, options, mode, args->frames, control);
      }
    } catch (const InputError&) {
      if (checkpoints.exists())
        fmt::print(stderr, "hoi run: the frames up to the last checkpoint are kept in {}; --resume continues from there\n",
                   checkpoints.checkpointPath().string());
      throw;
    }
    if (tty) fmt::print(stderr, "\n");
    writeResults(args->out, name, refinementModeName(mode), args->kinematics, registry.toJson(), results, object_model,
                 object_model_distance, tracked_hand ? &*tracked_hand : nullptr, object_canonical_model);
    auto median = [&](auto field) {
      std::vector<double> values;
      for (const auto& r : results) values.push_back(field(r));
      std::sort(values.begin(), values.end());
      return values.empty() ? 0.0 : values[values.size() / 2];
    };
    const auto lost = std::count_if(results.begin(), results.end(), [](const FrameResult& r) { return r.object_lost; });
    const auto unseen = std::count_if(results.begin(), results.end(), [](const FrameResult& r) { return r.hand_lost; });
    const auto tracking_lost = std::count_if(results.begin(), results.end(), [](const FrameResult& r) { return r.lost; });
    const auto recovered = std::count_if(results.begin(), results.end(), [](const FrameResult& r) { return r.recovered; });
    fmt::print("{}: {} frames of {} in mode {} -> {} (median kinematic {:.1f} ms, physics {:.3f} ms a frame){}{}{}{}\n",
               args->kinematics, results.size(), name, refinementModeName(mode), args->out,
               median([](const FrameResult& r) { return r.kinematic_ms; }),
               median([](const FrameResult& r) { return r.physics_ms; }),
               lost ? fmt::format("; the object was lost in {} frames and kept its last pose", lost) : std::string(),
               unseen ? fmt::format("; the hand was not seen in {} frames and kept its last pose", unseen) : std::string(),
               tracking_lost ? fmt::format("; {} frames were lost (tracking health, docs/tracker.md), {} recovered",
                                           tracking_lost, recovered)
                             : std::string(),
               g_interrupted && checkpointed_frames == results.size() ? " [interrupted]" : "");
    if (!object_report.empty()) fmt::print("{}\n", object_report);
    if (registry.get("object.nonrigid") != 0.0 && args->kinematics == "tracker") {
      double largest = 0.0;
      for (const FrameResult& r : results) largest = std::max(largest, r.object_deformation_mm);
      fmt::print("tracker: the object's deformation graph moved its nodes by {:.1f} mm in the median frame, {:.1f} mm at most "
                 "(object.nonrigid; object_deformation_mm and each frame's graph in {}{})\n",
                 median([](const FrameResult& r) { return r.object_deformation_mm; }), largest, args->out,
                 object_canonical_model.empty() ? std::string()
                                                : ", the surface it deforms in " + object_canonical_model);
    }
    // Interrupted during the last frame, the run is whole: runFrames checkpoints only a run it stopped.
    if (g_interrupted && checkpointed_frames == results.size()) {
      fmt::print("interrupted: {} keeps the run; the same command with --resume continues from frame {}\n",
                 checkpoints.checkpointPath().string(), results.size());
      return 130;
    }
    checkpoints.discard();
    return kExitOk;
  };
}

}  // namespace hoi::cli
