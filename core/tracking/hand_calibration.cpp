#include "tracking/hand_calibration.h"

#include <cmath>
#include <cstdint>
#include <cstdio>

#include "base/error.h"
#include "base/option_fields.h"

namespace hoi {

void HandCalibrationOptions::validate() const {
  checkOptionRanges(*this);
}

std::string HandCalibration::summary() const {
  char text[320];
  std::snprintf(text, sizeof(text),
                "hand length %.1f mm (x%.3f), palm width %.1f mm (x%.3f); fit score %.3f against %.3f at the "
                "model's own size, over %d frames and %zu candidates",
                1000.0 * hand.handLengthM(), length_scale, 1000.0 * hand.palmWidthM(), width_scale, score,
                unscaled_score, frames, candidates.size());
  return text;
}

HandCalibration calibrateHandSize(const HandModel& hand, const std::vector<Frame>& frames, double depth_scale_m,
                                  const RgbdCameraRig& cameras, const HandPose& start_theta,
                                  const Eigen::Isometry3d& start_object_pose, const DepthPreprocessOptions& preprocess,
                                  TrackerOptions tracker, const HandCalibrationOptions& options) {
  options.validate();
  if (frames.empty()) throw InputError("hand calibration", "has no frames", "give a frame range with the hand in view");
  tracker.recover = false;
  tracker.validate();
  const int used = std::min<int>(options.frames, static_cast<int>(frames.size()));
  HandCalibration result;
  result.hand = hand;
  result.frames = used;
  // The mean fit score of one size over the frames, tracked from the start (see the header).
  const auto scoreOf = [&](double length_scale, double width_scale) {
    for (const HandSizeCandidate& c : result.candidates)
      if (c.length_scale == length_scale && c.width_scale == width_scale) return c.score;
    const HandModel candidate = hand.scaled(length_scale, width_scale);
    KinematicTracker fit(candidate, cameras, preprocess, tracker);
    fit.initialise(start_theta, start_object_pose);
    double sum = 0.0;
    for (int k = 0; k < used; ++k) {
      const KinematicEstimate e = fit.track(frames[static_cast<size_t>(k)], depth_scale_m);
      if (e.hand_lost) {
        sum -= 1.0;
        continue;
      }
      // In a band tighter than the tracker's health band: at 10 mm a size 10 % off still explains
      // every point.
      const cv::Mat& classes = fit.pixelClasses();
      const cv::Mat& depth = fit.filteredDepthMetres();
      const PinholeIntrinsics& intrinsics = fit.trackingIntrinsics();
      std::vector<Eigen::Vector3f> hand_points;
      for (int v = 0; v < classes.rows; ++v)
        for (int u = 0; u < classes.cols; ++u) {
          const float z = depth.at<float>(v, u);
          if (classes.at<std::uint8_t>(v, u) == static_cast<std::uint8_t>(PixelClass::kHand) && z > 0.0f)
            hand_points.push_back(intrinsics.backProject(u, v, z).cast<float>());
        }
      const PosedHand posed = candidate.pose(e.theta);
      const HandHealth health = measureHandHealth(candidate, posed, hand_points, depth, intrinsics, options.band_m);
      double misfit = 0.0;  // the points' mean distance to the surface, capped at the band, in bands
      for (size_t i = 0; i < hand_points.size(); i += 2)
        misfit += std::min(std::abs(candidate.querySurface(posed, hand_points[i].cast<double>()).signed_distance),
                           options.band_m) / options.band_m;
      misfit /= std::max<size_t>(1, (hand_points.size() + 1) / 2);
      sum += (1.0 - misfit) - health.unsupported_ratio;
    }
    result.candidates.push_back({length_scale, width_scale, sum / used});
    return sum / used;
  };
  std::vector<double> scales;
  for (int k = -options.steps; k <= options.steps; ++k) scales.push_back(1.0 + options.max_scale_change * k / options.steps);
  // The length at the model's width, then the width at that length; ties keep the scale nearer 1.
  const auto best = [&](auto score_at) {
    double chosen = 1.0, chosen_score = score_at(1.0);
    for (double s : scales) {
      const double value = score_at(s);
      if (value > chosen_score + 1e-9 || (std::abs(value - chosen_score) <= 1e-9 && std::abs(s - 1.0) < std::abs(chosen - 1.0))) {
        chosen = s;
        chosen_score = value;
      }
    }
    return std::make_pair(chosen, chosen_score);
  };
  result.unscaled_score = scoreOf(1.0, 1.0);
  if (result.unscaled_score <= -1.0 + 1e-9)
    throw InputError("hand calibration", "never sees the hand in its frames",
                     "give frames with the hand in view, or a start pose on the hand");
  const double length_scale = best([&](double s) { return scoreOf(s, 1.0); }).first;
  const auto [width_scale, width_score] = best([&](double s) { return scoreOf(length_scale, s); });
  result.length_scale = length_scale;
  result.width_scale = width_scale;
  result.score = width_score;
  result.hand = hand.scaled(length_scale, width_scale);
  return result;
}

}  // namespace hoi
