// hoi learn-pose-prior --ijcv16 DIR --out prior.json: the finger-pose prior of the hand ICP
// (tracking/hand_pose_prior.h) learned by PCA from recorded hand motion (the ijcv16 sequences, the
// project's sphere-mesh hand fitted to every frame) and/or from the theta of ground_truth.json files.
// resources/hand_pose_prior.json, the prior the project ships, is made by the command in
// docs/tracker.md ("Pose prior").
#include <fmt/core.h>

#include <memory>
#include <string>
#include <vector>

#include "cli/commands.h"
#include "base/error.h"
#include "io/ground_truth.h"
#include "synth/ijcv16_import.h"
#include "tracking/hand_pose_prior.h"

namespace hoi::cli {
namespace {

struct LearnPosePriorArguments {
  std::string ijcv16, out;
  std::vector<int> sequences = {8, 9, 10, 11, 12, 13, 14};
  std::vector<std::string> truths;
  int frames = 0;
  HandPosePriorOptions prior;
};

}  // namespace

CommandRunner registerLearnPosePriorCommand(CLI::App& app) {
  auto args = std::make_shared<LearnPosePriorArguments>();
  app.add_option("--ijcv16", args->ijcv16, "the ijcv16 folder (holding Models/): its recorded hand motion is fitted frame by frame");
  app.add_option("--sequences", args->sequences, "the ijcv16 sequences to learn from (8-14: the hand alone)")
      ->delimiter(',')
      ->capture_default_str();
  app.add_option("--truth", args->truths, "a ground_truth.json (or a sequence folder holding one) whose theta to learn from (repeatable)");
  app.add_option("--frames", args->frames, "fit only the first N frames of each ijcv16 sequence (0: all)")->check(CLI::NonNegativeNumber);
  app.add_option("--components", args->prior.components, "principal directions with their own variance")->capture_default_str();
  app.add_option("--out", args->out, "the prior to write (hoi-hand-pose-prior/1 JSON)")->required();
  return [args]() {
    args->prior.validate();
    if (args->ijcv16.empty() && args->truths.empty())
      throw InputError("learn-pose-prior", "has nothing to learn from", "give --ijcv16 DIR and/or --truth FILE");
    std::vector<HandPose> poses;
    std::string source;
    if (!args->ijcv16.empty()) {
      source = "ijcv16 sequences";
      for (int sequence : args->sequences) {
        const auto fitted = fitRecordedHandMotion(args->ijcv16, sequence, args->frames, [&](int done, int total) {
          if (done == total || done % 50 == 0) fmt::print("learn-pose-prior: ijcv16 sequence {}: {}/{} frames fitted\n", sequence, done, total);
        });
        poses.insert(poses.end(), fitted.begin(), fitted.end());
        source += " " + std::to_string(sequence);
      }
    }
    for (const std::string& truth : args->truths) {
      std::filesystem::path path = truth;
      if (std::filesystem::is_directory(path)) path /= "ground_truth.json";
      const GroundTruth gt = readGroundTruth(path);
      int used = 0;
      for (const auto& frame : gt.frames)
        if (frame.has_theta) {
          poses.push_back(frame.theta);
          ++used;
        }
      if (used == 0) throw InputError(path.string(), "holds no theta", "give a ground truth written with the hand's pose");
      source += (source.empty() ? "" : ", ") + std::string("ground truth ") + gt.sequence;
    }
    const HandPosePrior prior = learnHandPosePrior(poses, args->prior, source);
    prior.save(args->out);
    const double kept = prior.variancesRad2().sum();
    const double total = kept + prior.residualVarianceRad2() * (kFingerDofCount - prior.components().cols());
    fmt::print("learn-pose-prior: {} poses, {} components keep {:.1f} % of the variance -> {}\n", prior.frames(),
               prior.components().cols(), 100.0 * kept / total, args->out);
    return kExitOk;
  };
}

}  // namespace hoi::cli
