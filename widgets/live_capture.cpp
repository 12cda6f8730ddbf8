#include "widgets/live_capture.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "base/error.h"
#include "pipeline/sequence_run.h"

namespace hoi {

std::pair<HandPose, Eigen::Isometry3d> placedTrackerStart(const cv::Mat& depth_m, const PinholeIntrinsics& depth_camera,
                                                           const HandModel& hand, const Eigen::Vector2d& hand_pixel,
                                                           const Eigen::Vector2d& object_pixel) {
  // The median depth of the valid pixels in a 7x7 window about the click.
  const auto pointAt = [&](const Eigen::Vector2d& pixel, const std::string& what) {
    std::vector<float> values;
    for (int dv = -3; dv <= 3; ++dv)
      for (int du = -3; du <= 3; ++du) {
        const int u = static_cast<int>(std::lround(pixel.x())) + du, v = static_cast<int>(std::lround(pixel.y())) + dv;
        if (u >= 0 && v >= 0 && u < depth_m.cols && v < depth_m.rows && depth_m.at<float>(v, u) > 0)
          values.push_back(depth_m.at<float>(v, u));
      }
    if (values.empty())
      throw InputError("tracker placement: the " + what, "was clicked where the depth has no data", "click on the " + what + " itself");
    std::nth_element(values.begin(), values.begin() + values.size() / 2, values.end());
    return depth_camera.backProject(pixel.x(), pixel.y(), values[values.size() / 2]);
  };
  const Eigen::Vector3d hand_point = pointAt(hand_pixel, "hand"), object_point = pointAt(object_pixel, "object");
  HandPose theta = hand.restPose();
  const PosedHand rest = hand.pose(theta);
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (const auto& c : rest.centres) centre += c / static_cast<double>(rest.centres.size());
  theta.head<3>() += hand_point + Eigen::Vector3d(0, 0, 0.015) - centre;  // the palm's middle, behind its skin
  Eigen::Isometry3d object_pose = Eigen::Isometry3d::Identity();
  object_pose.translation() = object_point + Eigen::Vector3d(0, 0, 0.02);
  return {theta, object_pose};
}

void LiveCapture::reset() {
  if (recorder_) {
    std::string ignored;
    stopRecording(&ignored);
  }
  pipeline_.reset();
  start_.reset();
  streamed_frames_ = 0;
  fps_ = 0.0;
}

int LiveCapture::countFrame() {
  const auto now = std::chrono::steady_clock::now();
  if (streamed_frames_ > 0) {
    const double dt = std::chrono::duration<double>(now - last_frame_).count();
    if (dt > 0) fps_ = fps_ > 0 ? 0.9 * fps_ + 0.1 / dt : 1.0 / dt;
  }
  last_frame_ = now;
  return streamed_frames_++;
}

void LiveCapture::startRecording(const std::filesystem::path& folder, SequenceInfo stream_info) {
  stream_info.frame_count = 0;
  if (stream_info.name.empty()) stream_info.name = folder.filename().string();
  recorder_ = std::make_unique<SequenceFolderWriter>(folder, stream_info);  // throws InputError
}

int LiveCapture::stopRecording(std::string* error) {
  if (!recorder_) return 0;
  const int written = recorder_->framesWritten();
  try {
    recorder_->finish();
  } catch (const InputError& e) {
    if (error) *error = e.what();
  }
  recorder_.reset();
  return written;
}

void LiveCapture::setTrackerStart(const HandPose& theta, const Eigen::Isometry3d& object_pose) {
  if (!theta.allFinite() || !object_pose.matrix().allFinite())
    throw InputError("tracker start pose", "holds NaN or infinity", "place the hand and the object again");
  start_ = std::make_pair(theta, object_pose);
}

TrackingPipeline& LiveCapture::startTracking(const HandModel& hand, const RgbdCameraRig& cameras, double fps,
                                             const PipelineOptions& options, RefinementMode mode) {
  if (!start_)
    throw InputError("live tracking", "has no start pose", "Capture > Place the tracker: click the hand, then the object");
  pipeline_ = std::make_unique<TrackingPipeline>(hand, cameras, fps, options, mode, start_->first, start_->second);
  if (known_object_) pipeline_->useKnownObject(known_object_);
  return *pipeline_;
}

void LiveCapture::setKnownObjectModel(const std::string& path, double voxel_m) {
  if (path.empty()) {
    known_object_.reset();
    known_object_path_.clear();
    return;
  }
  known_object_ = loadKnownObjectModel(path, voxel_m);
  known_object_path_ = path;
}

}  // namespace hoi
