#include "widgets/session.h"

#include <algorithm>

#include "io/error.h"
#include "io/open_frame_source.h"

namespace hoi {

Session::Session(QObject* parent) : QObject(parent) {}
Session::~Session() = default;

void Session::openSequence(const QString& spec) {
  auto source = openFrameSource(spec.toStdString());  // throws InputError; state unchanged
  source_ = std::move(source);
  spec_ = spec;
  current_index_ = -1;
  current_frame_ = Frame();
  emit sequenceOpened();
  setCurrentFrame(0);
}

const SequenceInfo& Session::info() const {
  return source_ ? source_->info() : no_sequence_info_;
}

int Session::frameCount() const { return source_ ? std::max(0, source_->info().frame_count) : 0; }

bool Session::setCurrentFrame(int index) {
  if (!source_) return false;
  const int count = frameCount();
  if (count > 0) index = std::clamp(index, 0, count - 1);
  if (index == current_index_) return true;
  try {
    Frame frame = source_->isSeekable() ? source_->read(index) : source_->next().value_or(Frame());
    preprocessor_.process(frame.depth, source_->info().depth_scale_m, source_->info().cameras.depth);
    current_frame_ = std::move(frame);
    current_index_ = index;
  } catch (const InputError& e) {
    emit errorOccurred(QString::fromStdString(e.what()));
    return false;
  }
  emit currentFrameChanged(current_index_);
  return true;
}

}  // namespace hoi
