#include "widgets/tuning.h"

#include "base/error.h"
#include "base/json_io.h"

namespace hoi {

void Tuning::load(const std::filesystem::path& path) {
  const PipelineOptions backup = options_;
  try {
    registry_.applyJson(readJsonFile(path), path.string());
    options_.validate();
  } catch (const InputError&) {
    options_ = backup;  // nothing changes on a bad file
    throw;
  }
}

void Tuning::save(const std::filesystem::path& path) const { writeJsonFileAtomically(path, registry_.toJson()); }

void Tuning::setResolved(FrameResult solved, const FrameResult& run_frame) {
  if (resolved_ && resolved_->index == solved.index)
    ghost_ = std::move(resolved_);
  else
    ghost_ = run_frame;
  resolved_ = std::move(solved);
}

const FrameResult* Tuning::resolved(int index) const {
  return resolved_ && resolved_->index == index ? &*resolved_ : nullptr;
}

const FrameResult* Tuning::ghost(int index) const {
  return ghost_ && ghost_->index == index && resolved(index) ? &*ghost_ : nullptr;
}

void Tuning::forgetResolved() {
  resolved_.reset();
  ghost_.reset();
}

}  // namespace hoi
