#pragma once
// Frames of a sequence folder read, preprocessed and converted for display on a worker thread,
// ahead of the scrub, so that stepping or playing through a sequence only draws: the PNG decoding,
// the depth filtering and back-projection (core preprocessing) and the image conversions of the
// next frames happen while the current one is on screen. Prepared frames are kept in a small cache
// of the most recently used ones, which makes stepping back free as well.
#include <QImage>
#include <condition_variable>
#include <deque>
#include <functional>
#include <list>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "io/frame.h"
#include "io/frame_source.h"
#include "tracking/depth_preprocessing.h"

namespace hoi {

// One frame as the workbench shows it.
struct PreparedFrame {
  int index = -1;
  Frame frame;
  DepthPointCloud cloud;  // core preprocessing of frame.depth
  QImage depth_image;     // colour-mapped depth, Format_RGB32 (what ImageView draws directly)
  QImage color_image;     // Format_RGB32, null without a colour stream
  std::string error;      // the InputError's text when the frame could not be read
};

// Reads frame `index` of `source` (or takes `frame` as read) and prepares it. Never throws for
// bad input: an unreadable frame comes back with `error` set.
PreparedFrame prepareFrame(FrameSource& source, int index, DepthPreprocessor& preprocessor);
PreparedFrame prepareFrame(Frame frame, const SequenceInfo& info, DepthPreprocessor& preprocessor);

class FramePrefetcher {
 public:
  // `source` is the worker's own reader of the sequence (not shared with the caller's).
  FramePrefetcher(std::unique_ptr<FrameSource> source, DepthPreprocessOptions options, size_t capacity = 16);
  ~FramePrefetcher();
  FramePrefetcher(const FramePrefetcher&) = delete;
  FramePrefetcher& operator=(const FramePrefetcher&) = delete;

  // The prepared frame `index`: from the cache, or waiting for the worker when it is preparing that
  // very frame; null when it was neither (the caller then prepares it itself). A frame that failed to
  // read is handed out once with its error and not kept.
  std::shared_ptr<const PreparedFrame> take(int index);
  // Prepare `count` frames from `first` on, stepping by `step` (+1 forward, -1 back), in that order;
  // replaces the previous request. Frames outside the sequence and cached frames are skipped.
  void prefetch(int first, int step, int count);
  // Cached frames (for tests and the memory figure).
  size_t cachedCount() const;

 private:
  void work();
  void remember(std::shared_ptr<const PreparedFrame> prepared);  // mutex held

  std::unique_ptr<FrameSource> source_;
  DepthPreprocessor preprocessor_;
  const size_t capacity_;
  const int frame_count_;
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<int> wanted_;
  int in_flight_ = -1;
  std::list<std::shared_ptr<const PreparedFrame>> cache_;  // most recently used first
  bool stopping_ = false;
  std::thread worker_;
};

}  // namespace hoi
