#pragma once
// The checkpoint of `hoi run` (docs/formats.md): what an interrupted or killed run leaves so that
// `hoi run ... --resume` continues from its last finished frame with the results the uninterrupted
// run would have given. Two files beside the results:
//   OUT.journal     the finished frames, one results.json frame object per line, appended;
//   OUT.checkpoint  the run's description (header), how many journal lines and bytes it covers,
//                   and the pipeline's state after the last of them; rewritten atomically.
// A kill between the two writes leaves a journal longer than the checkpoint says: its extra lines
// are dropped on resume. Both files go once the run has finished.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "pipeline/sequence_run.h"

namespace hoi {

inline constexpr const char* kCheckpointFormatTag = "hoi-checkpoint/1";

// OUT.checkpoint alone: the run's description, how much of the journal it covers, the state.
// Throws InputError naming the file when it is missing, cut or corrupt.
struct CheckpointFile {
  nlohmann::json header;
  std::uint64_t frames = 0, journal_bytes = 0;
  std::string state;
};
CheckpointFile readCheckpointFile(const std::filesystem::path& path);

class RunCheckpointFiles {
 public:
  explicit RunCheckpointFiles(const std::filesystem::path& results_path);

  const std::filesystem::path& checkpointPath() const { return checkpoint_; }
  const std::filesystem::path& journalPath() const { return journal_; }
  bool exists() const;

  // Starts a fresh journal (a run without --resume): both files of an earlier run go.
  void discard();
  // Appends the frames beyond those journaled so far, flushed to disk, then rewrites the
  // checkpoint. header: what must match for a resume (the CLI's command), kept as given.
  // Throws InputError naming the file that cannot be written.
  void save(const nlohmann::json& header, const std::vector<FrameResult>& frames, const std::string& state);

  struct Loaded {
    nlohmann::json header;
    RunCheckpoint checkpoint;
  };
  // Reads both files; the journal is cut back to what the checkpoint covers and further saves
  // append after it. friction_mu: the run's optimizer.friction_mu (frameResultFromJson). Throws
  // InputError naming the file: missing, truncated, corrupt, or a journal shorter than the checkpoint.
  Loaded load(double friction_mu);

 private:
  std::filesystem::path checkpoint_, journal_;
  size_t journaled_frames_ = 0;
  std::uint64_t journal_bytes_ = 0;
};

}  // namespace hoi
