// hoi convert IN OUT: a sequence folder to an OpenNI2 recording (through the project's virtual
// device and openni::Recorder), or an .oni recording to a sequence folder.
#include <fmt/core.h>
#include <unistd.h>

#include <filesystem>
#include <memory>

#include "base/error.h"
#include "cli/commands.h"
#include "io/openni_source.h"
#include "io/sequence_folder.h"

namespace hoi::cli {
namespace {

struct ConvertArguments {
  std::string input, output;
  bool overwrite = false;
};

bool isOni(const std::filesystem::path& path) { return path.extension() == ".oni"; }

}  // namespace

CommandRunner registerConvertCommand(CLI::App& app) {
  auto args = std::make_shared<ConvertArguments>();
  app.add_option("IN", args->input, "a sequence folder, or an .oni recording")->required();
  app.add_option("OUT", args->output, "the .oni file to write (from a folder), or the folder to write (from an .oni)")
      ->required();
  app.add_flag("--overwrite", args->overwrite, "replace OUT where it exists");
  return [args]() {
    const std::filesystem::path in(args->input), out(args->output);
    const bool tty = ::isatty(fileno(stderr));
    auto progress = [&](int done, int total) {
      if (tty && (done % 10 == 0 || done == total)) fmt::print(stderr, "\rconverting {}/{}", done, total);
    };
    if (std::filesystem::is_directory(in)) {
      if (!isOni(out)) throw InputError(out.string(), "is not an .oni file name", "a folder converts to NAME.oni");
      if (std::filesystem::exists(out) && !args->overwrite)
        throw InputError(out.string(), "exists", "pass --overwrite to replace it");
      const int frames = recordSequenceToOni(in, out, progress);
      if (tty) fmt::print(stderr, "\n");
      fmt::print("recorded {} frames of {} to {}\n", frames, in.string(), out.string());
      return kExitOk;
    }
    if (!isOni(in)) throw InputError(in.string(), "is neither a sequence folder nor an .oni recording");
    auto source = OpenNISource::openFile(in.string());
    SequenceInfo info = source->info();
    SequenceFolderWriter writer(out, info, args->overwrite);  // refuses a sequence there unless --overwrite
    while (std::optional<Frame> frame = source->next()) {
      writer.write(*frame);
      progress(writer.framesWritten(), info.frame_count);
    }
    writer.finish();
    if (tty) fmt::print(stderr, "\n");
    fmt::print("wrote {} frames of {} to {}\n", writer.framesWritten(), in.string(), out.string());
    return kExitOk;
  };
}

}  // namespace hoi::cli
