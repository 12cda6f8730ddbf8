#pragma once
// The capture of a stream (a live device, an .oni file): its measured rate, the recording to a
// sequence folder, the tracker's start pose (the ground truth's first frame, or placed by two clicks)
// and the live TrackingPipeline, the same as `hoi run`'s. No Qt: Session drives it frame by frame.
#include <chrono>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <utility>

#include <opencv2/core.hpp>

#include "geometry/camera.h"
#include "hand/hand_model.h"
#include "io/frame.h"
#include "io/sequence_folder.h"
#include "object/object_shape.h"
#include "pipeline/tracking_pipeline.h"

namespace hoi {

// The rest hand with its palm's middle 15 mm behind the depth at hand_pixel, and the object's frame
// 20 mm behind the depth at object_pixel (identity rotation); each depth is the median of the valid
// pixels in a 7x7 window. Throws InputError naming the click that has no depth.
std::pair<HandPose, Eigen::Isometry3d> placedTrackerStart(const cv::Mat& depth_m, const PinholeIntrinsics& depth_camera,
                                                           const HandModel& hand, const Eigen::Vector2d& hand_pixel,
                                                           const Eigen::Vector2d& object_pixel);

class LiveCapture {
 public:
  // A new stream: no recording, no tracking, no start pose, the counters at zero.
  void reset();
  // The index of the next streamed frame; updates the measured rate.
  int countFrame();
  double fps() const { return fps_; }
  int streamedFrames() const { return streamed_frames_; }

  // Recording: a new sequence folder with the stream's description (InputError when it cannot be
  // created); stopRecording finishes sequence.json and returns the frames written, a failure to
  // finish in `error`.
  void startRecording(const std::filesystem::path& folder, SequenceInfo stream_info);
  bool recording() const { return recorder_ != nullptr; }
  void record(const Frame& frame) { recorder_->write(frame); }
  int stopRecording(std::string* error);

  // Throws InputError for a pose with NaN or infinity.
  void setTrackerStart(const HandPose& theta, const Eigen::Isometry3d& object_pose);
  bool hasTrackerStart() const { return start_.has_value(); }
  // Throws InputError without a start pose.
  TrackingPipeline& startTracking(const HandModel& hand, const RgbdCameraRig& cameras, double fps,
                                  const PipelineOptions& options, RefinementMode mode);
  void stopTracking() { pipeline_.reset(); }
  TrackingPipeline* pipeline() const { return pipeline_.get(); }

  // A known object model for the tracker instead of fusing one; an empty path goes back to fusion.
  void setKnownObjectModel(const std::string& path, double voxel_m);
  const std::string& knownObjectModelPath() const { return known_object_path_; }

 private:
  std::unique_ptr<SequenceFolderWriter> recorder_;
  double fps_ = 0.0;
  int streamed_frames_ = 0;
  std::chrono::steady_clock::time_point last_frame_;
  std::optional<std::pair<HandPose, Eigen::Isometry3d>> start_;
  std::unique_ptr<TrackingPipeline> pipeline_;
  std::shared_ptr<const ObjectShape> known_object_;  // null: fuse
  std::string known_object_path_;
};

}  // namespace hoi
