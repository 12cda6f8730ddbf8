#include "pipeline/run_checkpoint.h"

#include <unistd.h>

#include <cstdio>

#include "base/error.h"
#include "base/file_io.h"
#include "base/json_io.h"
#include "base/state_stream.h"

namespace hoi {
namespace fs = std::filesystem;

RunCheckpointFiles::RunCheckpointFiles(const fs::path& results_path)
    : checkpoint_(results_path.string() + ".checkpoint"), journal_(results_path.string() + ".journal") {}

bool RunCheckpointFiles::exists() const { return fs::exists(checkpoint_); }

void RunCheckpointFiles::discard() {
  std::error_code ignored;
  fs::remove(checkpoint_, ignored);
  fs::remove(journal_, ignored);
  journaled_frames_ = 0;
  journal_bytes_ = 0;
}

void RunCheckpointFiles::save(const nlohmann::json& header, const std::vector<FrameResult>& frames,
                              const std::string& state) {
  if (frames.size() < journaled_frames_)
    throw InputError(journal_.string(), "would lose frames", "this is a bug: report it");
  std::string lines;
  for (size_t i = journaled_frames_; i < frames.size(); ++i) lines += frameResultToJson(frames[i]).dump() + "\n";
  {
    FILE* file = std::fopen(journal_.c_str(), journaled_frames_ == 0 && journal_bytes_ == 0 ? "wb" : "ab");
    if (!file) throw InputError(journal_.string(), "cannot be written", "check that the folder is writable");
    const bool written = std::fwrite(lines.data(), 1, lines.size(), file) == lines.size() && std::fflush(file) == 0 &&
                         ::fsync(fileno(file)) == 0;
    std::fclose(file);
    if (!written) throw InputError(journal_.string(), "write failed", "check free disk space");
  }
  journaled_frames_ = frames.size();
  journal_bytes_ += lines.size();
  StateWriter out;
  out.write(std::string(kCheckpointFormatTag));
  out.write(header.dump());
  out.write(static_cast<std::uint64_t>(journaled_frames_));
  out.write(journal_bytes_);
  out.write(state);
  writeFileAtomically(checkpoint_, out.bytes());
}

CheckpointFile readCheckpointFile(const fs::path& path) {
  if (!fs::exists(path))
    throw InputError(path.string(), "missing: there is no interrupted run to resume",
                     "run without --resume, or give the --out of the interrupted run");
  const std::string bytes = readFileContents(path);
  StateReader in(bytes, path.string());
  std::string format, header_text;
  in.read(format);
  if (format != kCheckpointFormatTag) in.corrupt("the format tag " + std::string(kCheckpointFormatTag));
  in.read(header_text);
  CheckpointFile file;
  file.header = nlohmann::json::parse(header_text, nullptr, false);
  if (file.header.is_discarded() || !file.header.is_object()) in.corrupt("the run's description");
  in.read(file.frames);
  in.read(file.journal_bytes);
  in.read(file.state);
  if (!in.atEnd()) in.corrupt("bytes after the state");
  return file;
}

RunCheckpointFiles::Loaded RunCheckpointFiles::load(double friction_mu) {
  CheckpointFile file = readCheckpointFile(checkpoint_);
  Loaded loaded;
  loaded.header = std::move(file.header);
  loaded.checkpoint.state = std::move(file.state);
  const std::uint64_t frames = file.frames, journal_bytes = file.journal_bytes;
  const std::string journal = fs::exists(journal_) ? readFileContents(journal_) : std::string();
  if (journal.size() < journal_bytes)
    throw InputError(journal_.string(), "is shorter than its checkpoint says (" + std::to_string(journal.size()) + " of " +
                                            std::to_string(journal_bytes) + " bytes)",
                     "delete it and " + checkpoint_.filename().string() + ", and run again without --resume");
  size_t begin = 0;
  for (std::uint64_t k = 0; k < frames; ++k) {
    const size_t end = journal.find('\n', begin);
    const std::string where = journal_.string() + ": line " + std::to_string(k + 1);
    if (end == std::string::npos || end >= journal_bytes)
      throw InputError(where, "is missing: the journal holds fewer frames than its checkpoint",
                       "delete the journal and the checkpoint, and run again without --resume");
    const nlohmann::json frame = nlohmann::json::parse(journal.substr(begin, end - begin), nullptr, false);
    if (frame.is_discarded() || !frame.is_object()) throw InputError(where, "is not a JSON frame object");
    loaded.checkpoint.frames.push_back(
        parseJsonReporting(where, [&] { return frameResultFromJson(frame, friction_mu, where + ": frame"); }));
    begin = end + 1;
  }
  if (begin != journal_bytes)
    throw InputError(journal_.string(), "does not end where its checkpoint says",
                     "delete the journal and the checkpoint, and run again without --resume");
  // Lines beyond the checkpoint (a kill between the two writes) are dropped.
  if (journal.size() > journal_bytes) {
    std::error_code error;
    fs::resize_file(journal_, journal_bytes, error);
    if (error) throw InputError(journal_.string(), "cannot be cut back: " + error.message(), "check that it is writable");
  }
  journaled_frames_ = frames;
  journal_bytes_ = journal_bytes;
  return loaded;
}

}  // namespace hoi
