// hoi labels validate|to-coco|from-coco|from-ground-truth: fingertip label files (annotations/README.md).
#include <fmt/core.h>

#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>

#include "cli/commands.h"
#include "eval/coco_keypoints.h"
#include "eval/fingertip_labels.h"
#include "base/error.h"
#include "base/json_io.h"
#include "io/sequence_folder.h"
#include "io/ground_truth.h"

namespace hoi::cli {

namespace {

void refuseToReplace(const std::string& path, bool overwrite) {
  if (!overwrite && std::filesystem::exists(path))
    throw InputError(path, "already exists", "pass --overwrite to replace it, or choose another file");
}

void printSummary(const FingertipLabels& labels, const std::string& what) {
  int points = 0, occluded = 0, copied = 0, interpolated = 0;
  for (const auto& [index, tips] : labels.frames)
    for (const auto& l : tips) {
      if (!l.labelled()) continue;
      ++points;
      occluded += l.visibility == kLabelledOccluded;
      copied += l.placement == LabelPlacement::kCopied;
      interpolated += l.placement == LabelPlacement::kInterpolated;
    }
  fmt::print("{}: sequence \"{}\", {}x{} image, {} frames, {} fingertips ({} occluded, {} copied, {} interpolated)\n",
             what, labels.sequence, labels.image_width, labels.image_height, labels.frames.size(), points, occluded,
             copied, interpolated);
}

}  // namespace

CommandRunner registerLabelsCommand(CLI::App& app) {
  struct Arguments {
    std::string labels, coco, sequence, out;
    bool overwrite = false;
  };
  auto args = std::make_shared<Arguments>();
  app.require_subcommand(1);

  CLI::App* validate = app.add_subcommand("validate", "Check a label file (and that it belongs to SEQ)");
  validate->add_option("labels", args->labels, "label file")->required();
  validate->add_option("--sequence", args->sequence, "also check it against this sequence folder");

  CLI::App* to_coco = app.add_subcommand("to-coco", "Export labels as COCO keypoints JSON");
  to_coco->add_option("labels", args->labels, "label file")->required();
  to_coco->add_option("out", args->out, "COCO JSON to write")->required();
  to_coco->add_option("--sequence", args->sequence, "sequence folder (checks it, names colour files by its extension)");
  to_coco->add_flag("--overwrite", args->overwrite, "replace OUT if it exists");

  CLI::App* from_coco = app.add_subcommand("from-coco", "Import COCO keypoints JSON as a label file");
  from_coco->add_option("coco", args->coco, "COCO keypoints JSON")->required();
  from_coco->add_option("--sequence", args->sequence, "sequence folder the images belong to")->required();
  from_coco->add_option("--out", args->out, "label file to write")->required();
  from_coco->add_flag("--overwrite", args->overwrite, "replace OUT if it exists");

  CLI::App* from_gt = app.add_subcommand("from-ground-truth", "Labels from a generated sequence's ground truth");
  from_gt->add_option("--sequence", args->sequence, "sequence folder with ground_truth.json")->required();
  from_gt->add_option("--out", args->out, "label file to write")->required();
  from_gt->add_flag("--overwrite", args->overwrite, "replace OUT if it exists");

  return [args, validate, to_coco, from_coco, from_gt]() {
    if (validate->parsed()) {
      const FingertipLabels labels = readLabels(args->labels);
      if (!args->sequence.empty())
        requireLabelsMatchSequence(labels, SequenceFolderSource(args->sequence).info(), args->labels);
      printSummary(labels, args->labels + " is valid");
    } else if (to_coco->parsed()) {
      const FingertipLabels labels = readLabels(args->labels);
      std::string extension = "png";
      if (!args->sequence.empty()) {
        const SequenceFolderSource sequence(args->sequence);
        requireLabelsMatchSequence(labels, sequence.info(), args->labels);
        extension = sequence.info().color_extension;
      }
      refuseToReplace(args->out, args->overwrite);
      writeJsonFileAtomically(args->out, labelsToCoco(labels, extension));
      printSummary(labels, "wrote " + args->out);
    } else if (from_coco->parsed()) {
      const SequenceFolderSource sequence(args->sequence);
      const FingertipLabels labels = labelsFromCoco(readJsonFileRejectingDuplicateKeys(args->coco), args->coco, sequence.info());
      refuseToReplace(args->out, args->overwrite);
      writeLabels(labels, args->out);
      printSummary(labels, "wrote " + args->out);
    } else if (from_gt->parsed()) {
      const SequenceFolderSource sequence(args->sequence);
      if (!sequence.info().hasColor())
        throw InputError(args->sequence, "has no colour stream", "labels are placed on colour images");
      const GroundTruth truth = readGroundTruth(std::filesystem::path(args->sequence) / "ground_truth.json");
      const auto& color = *sequence.info().cameras.color;
      FingertipLabels labels = labelsFromGroundTruth(truth, color.width, color.height);
      if (labels.sequence.empty()) labels.sequence = sequence.info().name;
      labels.sequence_frame_count = sequence.info().frame_count;
      requireLabelsMatchSequence(labels, sequence.info(), args->out);
      refuseToReplace(args->out, args->overwrite);
      writeLabels(labels, args->out);
      printSummary(labels, "wrote " + args->out);
    }
    return kExitOk;
  };
}

}  // namespace hoi::cli
