// hoi info SEQ: verify every frame, and the ground truth and labels beside them, and print what the
// sequence holds.
#include <fmt/core.h>
#include <unistd.h>

#include <memory>

#include "base/error.h"
#include "cli/commands.h"
#include "eval/fingertip_labels.h"
#include "io/ground_truth.h"
#include "io/open_frame_source.h"
#include "io/sequence_folder.h"

namespace hoi::cli {
namespace {

void printIntrinsics(const char* label, const PinholeIntrinsics& k) {
  fmt::print("{:<14} {}x{}  fx {:.2f}  fy {:.2f}  cx {:.2f}  cy {:.2f}\n", label, k.width, k.height,
             k.fx, k.fy, k.cx, k.cy);
}

// The optional files beside the frames, read as `hoi run`, `hoi eval` and the workbench read them:
// a file that they would refuse makes `hoi info` fail too, naming it.
void printFolderExtras(const std::filesystem::path& folder, const SequenceInfo& info) {
  const std::filesystem::path gt_path = folder / "ground_truth.json";
  if (std::filesystem::exists(gt_path)) {
    const GroundTruth truth = readGroundTruth(gt_path);
    int held = 0;
    for (const GroundTruthFrame& f : truth.frames) {
      if (f.index < 0 || f.index >= info.frame_count)
        throw InputError(gt_path.string() + ": frames", "holds frame " + std::to_string(f.index) + ", outside the sequence's 0.." +
                                                            std::to_string(info.frame_count - 1),
                         "regenerate the ground truth or fix frame_count in sequence.json");
      held += f.held_known && f.held;
    }
    fmt::print("ground truth   {} frames ({} held), object {} {:.3f} kg, mu {:.2f}\n", truth.frames.size(), held,
               truth.object_name.empty() ? "(unnamed)" : truth.object_name, truth.object_mass_kg, truth.friction_mu);
    for (const auto& [what, file] : {std::pair{"object mesh", truth.object_mesh_file}, std::pair{"hand model", truth.hand_model_file}})
      if (!file.empty())
        fmt::print("{:<14} {}{}\n", what, file, std::filesystem::exists(folder / file) ? "" : " (missing: shown without it)");
  }
  const std::filesystem::path labels_path = folder / "fingertip_labels.json";
  if (std::filesystem::exists(labels_path)) {
    const FingertipLabels labels = readLabels(labels_path);
    requireLabelsMatchSequence(labels, info, labels_path.string());
    fmt::print("labels         {} frames labelled\n", labels.frames.size());
  }
}

}  // namespace

CommandRunner registerInfoCommand(CLI::App& app) {
  auto sequence = std::make_shared<std::string>();
  app.add_option("SEQ", *sequence, "sequence folder, .oni file, or 'device'")->required();
  return [sequence]() {
    auto source = openFrameSource(*sequence);
    const SequenceInfo& info = source->info();
    const bool tty = ::isatty(fileno(stderr));
    int checked = 0;
    auto* folder = dynamic_cast<SequenceFolderSource*>(source.get());
    if (folder) {
      folder->verifyAllFrames([&](int done, int total) {
        checked = done;
        if (tty && (done % 10 == 0 || done == total))
          fmt::print(stderr, "\rchecking frames {}/{}", done, total);
      });
      if (tty) fmt::print(stderr, "\n");
    } else if (source->isSeekable()) {
      while (source->next()) ++checked;
    }
    fmt::print("source         {}\n", source->describe());
    fmt::print("name           {}\n", info.name.empty() ? "(unnamed)" : info.name);
    if (info.frame_count < 0) {
      fmt::print("frames         live stream\n");
      fmt::print("fps            {:.2f}\n", info.fps);
    } else {
      fmt::print("frames         {}{}\n", info.frame_count, checked == info.frame_count ? " (all checked)" : "");
      fmt::print("fps            {:.2f}\n", info.fps);
      fmt::print("duration       {:.2f} s\n", info.frame_count / info.fps);
    }
    printIntrinsics("depth", info.cameras.depth);
    fmt::print("depth scale    {} m per unit\n", info.depth_scale_m);
    if (info.cameras.color) {
      printIntrinsics("color", *info.cameras.color);
      const auto t = info.cameras.depth_to_color.translation();
      fmt::print("depth->color   t = ({:.4f}, {:.4f}, {:.4f}) m\n", t.x(), t.y(), t.z());
    }
    std::string streams = "depth";
    if (info.hasColor()) streams += ", color (" + info.color_extension + ")";
    if (folder && std::filesystem::exists(folder->folder() / "ground_truth.json")) streams += ", ground truth";
    fmt::print("streams        {}\n", streams);
    if (folder) printFolderExtras(folder->folder(), info);
    return kExitOk;
  };
}

}  // namespace hoi::cli
