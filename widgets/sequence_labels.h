#pragma once
// The fingertip labels of the open sequence (annotations/README.md), without Qt: the editor that
// holds them and where it autosaves. Opening a sequence folder loads <folder>/fingertip_labels.json
// when it exists, else starts empty and autosaves there after the first edit. A file that cannot be
// read or belongs to another sequence is never overwritten: the labels then start empty without
// autosave (warning() says why) until saved under another name.
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "eval/label_editor.h"
#include "io/sequence_info.h"

namespace hoi {

class SequenceLabels {
 public:
  SequenceLabels();  // no labels, no autosave

  // The labels of a sequence: those of `folder` (a sequence folder), or empty ones without autosave
  // for a stream (no folder).
  void openDefault(const SequenceInfo& info, const std::optional<std::filesystem::path>& folder);
  // Another label file of this sequence; throws InputError (naming the file) and changes nothing then.
  void open(const std::filesystem::path& path, const SequenceInfo& info);
  // Saves to `path` (atomically) and autosaves there from now on; on failure the previous autosave
  // path stays and InputError is thrown.
  void saveAs(const std::filesystem::path& path);

  LabelEditor& editor() { return *editor_; }
  const LabelEditor& editor() const { return *editor_; }
  const std::string& warning() const { return warning_; }

 private:
  std::unique_ptr<LabelEditor> editor_;
  std::string warning_;
};

}  // namespace hoi
