// hoi info SEQ: verify every frame and print what the sequence holds.
#include <fmt/core.h>
#include <unistd.h>

#include <memory>

#include "cli/commands.h"
#include "io/open_frame_source.h"
#include "io/sequence_folder.h"

namespace hoi::cli {
namespace {

void printIntrinsics(const char* label, const PinholeIntrinsics& k) {
  fmt::print("{:<14} {}x{}  fx {:.2f}  fy {:.2f}  cx {:.2f}  cy {:.2f}\n", label, k.width, k.height,
             k.fx, k.fy, k.cx, k.cy);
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
    if (auto* folder = dynamic_cast<SequenceFolderSource*>(source.get())) {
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
    fmt::print("frames         {}{}\n", info.frame_count,
               checked == info.frame_count ? " (all checked)" : "");
    fmt::print("fps            {:.2f}\n", info.fps);
    fmt::print("duration       {:.2f} s\n", info.frame_count / info.fps);
    printIntrinsics("depth", info.cameras.depth);
    fmt::print("depth scale    {} m per unit\n", info.depth_scale_m);
    if (info.cameras.color) {
      printIntrinsics("color", *info.cameras.color);
      const auto t = info.cameras.depth_to_color.translation();
      fmt::print("depth->color   t = ({:.4f}, {:.4f}, {:.4f}) m\n", t.x(), t.y(), t.z());
    }
    std::string streams = "depth";
    if (info.hasColor()) streams += ", color (" + info.color_extension + ")";
    if (auto* folder = dynamic_cast<SequenceFolderSource*>(source.get())) {
      if (std::filesystem::exists(folder->folder() / "ground_truth.json")) streams += ", ground truth";
    }
    fmt::print("streams        {}\n", streams);
    return kExitOk;
  };
}

}  // namespace hoi::cli
