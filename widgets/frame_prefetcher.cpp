#include "widgets/frame_prefetcher.h"

#include <algorithm>

#include "base/error.h"
#include "widgets/image_conversion.h"

namespace hoi {

PreparedFrame prepareFrame(Frame frame, const SequenceInfo& info, DepthPreprocessor& preprocessor) {
  PreparedFrame prepared;
  prepared.index = frame.index;
  prepared.cloud = preprocessor.process(frame.depth, info.depth_scale_m, info.cameras.depth);
  const DepthPreprocessOptions& options = preprocessor.options();
  prepared.depth_image = qimageFromDepth(frame.depth, info.depth_scale_m, options.min_depth_m, options.max_depth_m);
  prepared.color_image = qimageFromBgr(frame.color);
  prepared.frame = std::move(frame);
  return prepared;
}

PreparedFrame prepareFrame(FrameSource& source, int index, DepthPreprocessor& preprocessor) {
  try {
    PreparedFrame prepared = prepareFrame(source.read(index), source.info(), preprocessor);
    prepared.index = index;
    return prepared;
  } catch (const InputError& e) {
    PreparedFrame failed;
    failed.index = index;
    failed.error = e.what();
    return failed;
  }
}

FramePrefetcher::FramePrefetcher(std::unique_ptr<FrameSource> source, DepthPreprocessOptions options, size_t capacity)
    : source_(std::move(source)),
      preprocessor_(options),
      capacity_(std::max<size_t>(1, capacity)),
      frame_count_(source_->info().frame_count) {
  worker_ = std::thread([this] { work(); });
}

FramePrefetcher::~FramePrefetcher() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
    wanted_.clear();
  }
  changed_.notify_all();
  worker_.join();
}

std::shared_ptr<const PreparedFrame> FramePrefetcher::take(int index) {
  std::unique_lock<std::mutex> lock(mutex_);
  changed_.wait(lock, [&] { return in_flight_ != index; });
  const auto found = std::find_if(cache_.begin(), cache_.end(), [&](const auto& p) { return p->index == index; });
  if (found == cache_.end()) return nullptr;
  std::shared_ptr<const PreparedFrame> prepared = *found;
  cache_.erase(found);
  if (prepared->error.empty()) cache_.push_front(prepared);  // most recently used
  return prepared;
}

void FramePrefetcher::prefetch(int first, int step, int count) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    wanted_.clear();
    for (int k = 0, index = first; k < count; ++k, index += step) {
      if (index < 0 || (frame_count_ >= 0 && index >= frame_count_)) break;
      const bool cached = std::any_of(cache_.begin(), cache_.end(), [&](const auto& p) { return p->index == index; });
      if (!cached && index != in_flight_) wanted_.push_back(index);
    }
  }
  changed_.notify_all();
}

size_t FramePrefetcher::cachedCount() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return cache_.size();
}

void FramePrefetcher::remember(std::shared_ptr<const PreparedFrame> prepared) {
  cache_.push_front(std::move(prepared));
  while (cache_.size() > capacity_) cache_.pop_back();
}

void FramePrefetcher::work() {
  std::unique_lock<std::mutex> lock(mutex_);
  while (true) {
    changed_.wait(lock, [&] { return stopping_ || !wanted_.empty(); });
    if (stopping_) return;
    const int index = wanted_.front();
    wanted_.pop_front();
    in_flight_ = index;
    lock.unlock();
    auto prepared = std::make_shared<PreparedFrame>(prepareFrame(*source_, index, preprocessor_));
    lock.lock();
    remember(std::move(prepared));
    in_flight_ = -1;
    changed_.notify_all();
  }
}

}  // namespace hoi
