#include "tracking/hand_detection.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "base/error.h"
#include "base/option_fields.h"

namespace hoi {

void HandDetectionOptions::validate() const {
  checkOptionRanges(*this);
}

std::string HandDetection::summary() const {
  if (!found) return "no hand found";
  char text[320];
  std::snprintf(text, sizeof(text),
                "a hand of %d points (%s), %.0f %% of them explained, %.0f %% of the model unsupported (score %.2f of 1)",
                blob_points, used_colour ? "skin and depth" : "depth only", 100.0 * health.explained_ratio,
                100.0 * health.unsupported_ratio, score());
  std::string result = text;
  if (object_found) {
    std::snprintf(text, sizeof(text), "; the object: %d points at (%.3f, %.3f, %.3f) m", object_points,
                  object_pose.translation().x(), object_pose.translation().y(), object_pose.translation().z());
    result += text;
  } else {
    result += "; no object beside it";
  }
  return result;
}

Eigen::Vector3d palmCentre(const HandModel& hand, const PosedHand& posed) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  int count = 0;
  for (size_t s = 0; s < hand.spheres().size(); ++s)
    if (hand.joints()[static_cast<size_t>(hand.spheres()[s].joint)].dof == 7) {
      sum += posed.centres[s];
      ++count;
    }
  return count ? Eigen::Vector3d(sum / count) : posed.joint_frames[static_cast<size_t>(hand.forearmJoint())].translation();
}

namespace {

// Connected components over the depth grid of the points with candidate[i]; returns a label per
// point (-1: not a candidate) and the components' point lists.
std::vector<std::vector<int>> connectedComponents(const DepthPointCloud& cloud, const std::vector<std::uint8_t>& candidate,
                                                  int width, int height, float step) {
  cv::Mat point_at(height, width, CV_32SC1, cv::Scalar(-1));
  for (size_t i = 0; i < cloud.size(); ++i)
    if (candidate[i]) point_at.at<int>(cloud.pixels[i].y(), cloud.pixels[i].x()) = static_cast<int>(i);
  std::vector<std::uint8_t> visited(cloud.size(), 0);
  std::vector<std::vector<int>> components;
  for (size_t seed = 0; seed < cloud.size(); ++seed) {
    if (!candidate[seed] || visited[seed]) continue;
    std::vector<int> component{static_cast<int>(seed)};
    visited[seed] = 1;
    for (size_t k = 0; k < component.size(); ++k) {
      const int i = component[k];
      const Eigen::Vector2i& pixel = cloud.pixels[static_cast<size_t>(i)];
      for (int dv = -1; dv <= 1; ++dv)
        for (int du = -1; du <= 1; ++du) {
          const int u = pixel.x() + du, v = pixel.y() + dv;
          if (u < 0 || v < 0 || u >= width || v >= height) continue;
          const int j = point_at.at<int>(v, u);
          if (j < 0 || visited[static_cast<size_t>(j)]) continue;
          if ((cloud.points[static_cast<size_t>(j)] - cloud.points[static_cast<size_t>(i)]).norm() > step) continue;
          visited[static_cast<size_t>(j)] = 1;
          component.push_back(j);
        }
    }
    components.push_back(std::move(component));
  }
  return components;
}

double borderDistancePx(const Eigen::Vector2i& pixel, int width, int height) {
  return std::min({pixel.x(), pixel.y(), width - 1 - pixel.x(), height - 1 - pixel.y()});
}

}  // namespace

HandDetection detectHand(const DepthPointCloud& cloud, const cv::Mat& depth_m, const cv::Mat& colour,
                         const RgbdCameraRig& cameras, const HandModel& hand, const std::optional<SupportPlane>& plane,
                         const SegmentationOptions& segment, const HandIcpOptions& hand_icp,
                         const HandDetectionOptions& options, const std::optional<Eigen::Vector3d>& near_palm,
                         const std::vector<HandPose>& seeds) {
  options.validate();
  HandDetection detection;
  const int width = cameras.depth.width, height = cameras.depth.height;
  // 1. Candidates: above the table (or, when the tracker's table is not found, any plane that fills
  // a third of the view: a head-mounted camera looking down at it), in range; skin where there is
  // colour enough.
  const std::optional<SupportPlane> support =
      plane ? plane : fitDominantPlane(cloud, 0.006, 0.3, segment.support_min_extent_m);
  std::vector<std::uint8_t> scene(cloud.size(), 0), skin(cloud.size(), 0);
  int skin_count = 0;
  const bool have_colour = segment.use_colour && !colour.empty() && cameras.color;
  for (size_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector3f& p = cloud.points[i];
    if (p.z() > options.max_distance_m) continue;
    if (support && support->signedDistance(p) < options.above_plane_m) continue;
    scene[i] = 1;
    if (!have_colour) continue;
    if (skinAtPoint(p, colour, cameras, segment) == 1) {
      skin[i] = 1;
      ++skin_count;
    }
  }
  detection.used_colour = skin_count >= options.min_skin_points;
  const float step = static_cast<float>(options.grow_step_m);
  const auto components = connectedComponents(cloud, detection.used_colour ? skin : scene, width, height, step);
  // 2. The hand's blob.
  int best = -1;
  double best_value = -std::numeric_limits<double>::infinity();
  for (size_t c = 0; c < components.size(); ++c) {
    const auto& component = components[c];
    if (static_cast<int>(component.size()) < options.min_blob_points) continue;
    double value;
    if (near_palm) {
      int near = 0;
      for (int i : component)
        if ((cloud.points[static_cast<size_t>(i)].cast<double>() - *near_palm).norm() < options.recovery_radius_m) ++near;
      if (near < options.min_blob_points / 2) continue;
      value = near;
    } else if (detection.used_colour) {
      value = static_cast<double>(component.size());
    } else {
      std::vector<float> z;
      for (int i : component) z.push_back(cloud.points[static_cast<size_t>(i)].z());
      std::nth_element(z.begin(), z.begin() + z.size() / 2, z.end());
      value = -z[z.size() / 2];  // the nearest
    }
    if (value > best_value) {
      best_value = value;
      best = static_cast<int>(c);
    }
  }
  if (best < 0) return detection;
  const std::vector<int>& blob = components[static_cast<size_t>(best)];
  detection.blob_points = static_cast<int>(blob.size());

  // 3. The arm's axis and which end is the hand.
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (int i : blob) mean += cloud.points[static_cast<size_t>(i)].cast<double>();
  mean /= static_cast<double>(blob.size());
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  for (int i : blob) {
    const Eigen::Vector3d d = cloud.points[static_cast<size_t>(i)].cast<double>() - mean;
    covariance += d * d.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(covariance);
  Eigen::Vector3d axis = solver.eigenvectors().col(2).normalized();
  std::vector<std::pair<double, int>> along;
  for (int i : blob) along.emplace_back((cloud.points[static_cast<size_t>(i)].cast<double>() - mean).dot(axis), i);
  std::sort(along.begin(), along.end());
  const size_t tenth = std::max<size_t>(1, along.size() / 10);
  double low_border = 0.0, high_border = 0.0;
  for (size_t k = 0; k < tenth; ++k) {
    low_border += borderDistancePx(cloud.pixels[static_cast<size_t>(along[k].second)], width, height);
    high_border += borderDistancePx(cloud.pixels[static_cast<size_t>(along[along.size() - 1 - k].second)], width, height);
  }
  double hand_end = along.back().first;
  // The arm reaches in from the border. In recovery, an end farther than a hand length from the
  // last good palm is not the hand when the other end is nearer (an arm pointing at the camera need
  // not touch the border).
  bool low_is_hand = high_border < low_border;
  if (near_palm) {
    const double reach = hand.handLengthM();
    const double to_low = (mean + along.front().first * axis - *near_palm).norm();
    const double to_high = (mean + along.back().first * axis - *near_palm).norm();
    if (low_is_hand && to_low > reach && to_high < reach) low_is_hand = false;
    if (!low_is_hand && to_high > reach && to_low < reach) low_is_hand = true;
  }
  if (low_is_hand) {  // the high end is the arm
    axis = -axis;
    hand_end = -along.front().first;
  }
  const Eigen::Vector3d hand_tip = mean + hand_end * axis;  // the far end of the hand along the arm

  // 4. Hypotheses, each fitted and scored by its health.
  const double length = hand.handLengthM();
  HandIcpInput input;
  input.hand_mask = cv::Mat(height, width, CV_8UC1, cv::Scalar(0));
  for (int i : blob) input.hand_mask.at<std::uint8_t>(cloud.pixels[static_cast<size_t>(i)].y(), cloud.pixels[static_cast<size_t>(i)].x()) = 255;
  input.depth_m = depth_m;
  input.intrinsics = cameras.depth;
  HandIcpOptions fit = hand_icp;
  fit.temporal_weight = 0.0;
  fit.penetration_weight = 0.0;
  // A second axis across the arm, for the turns about it.
  Eigen::Vector3d across = axis.cross(Eigen::Vector3d::UnitZ());
  if (across.norm() < 0.2) across = axis.cross(Eigen::Vector3d::UnitX());
  across.normalize();
  const HandPose rest = hand.restPose();
  struct Hypothesis {
    HandPose theta;
    std::vector<Eigen::Vector3f> hand_points, arm_points;
    HandHealth health;
    bool seed = false;
  };
  std::vector<Hypothesis> hypotheses;
  // Behind a wrist (along towards_fingers) the blob is the arm (the ICP's arm term), in front of it,
  // within reach, the hand.
  const auto splitAt = [&](Hypothesis& h, const Eigen::Vector3d& wrist, const Eigen::Vector3d& towards_fingers) {
    for (int i : blob) {
      const Eigen::Vector3f& p = cloud.points[static_cast<size_t>(i)];
      const double ahead = (p.cast<double>() - wrist).dot(towards_fingers);
      if (ahead < -0.01)
        h.arm_points.push_back(p);
      else if (ahead < 1.3 * length)
        h.hand_points.push_back(p);
    }
  };
  // A seed splits the blob along its own forearm.
  for (const HandPose& seed : seeds) {
    Hypothesis h;
    h.theta = seed;
    h.seed = true;
    const Eigen::Isometry3d forearm = hand.pose(seed).joint_frames[static_cast<size_t>(hand.forearmJoint())];
    splitAt(h, forearm.translation(), forearm.linear().col(1));
    hypotheses.push_back(std::move(h));
  }
  for (const double back : {0.75, 0.95}) {
    const Eigen::Vector3d wrist = hand_tip - back * length * axis;
    for (int k = 0; k < options.rotation_hypotheses; ++k) {
      const double angle = 2.0 * M_PI * k / options.rotation_hypotheses;
      const Eigen::Vector3d x = Eigen::AngleAxisd(angle, axis) * across;
      Eigen::Matrix3d rotation;
      rotation.col(0) = x;
      rotation.col(1) = axis;
      rotation.col(2) = x.cross(axis);
      Eigen::Isometry3d wrist_pose = Eigen::Isometry3d::Identity();
      wrist_pose.linear() = rotation;
      wrist_pose.translation() = wrist;
      Hypothesis h;
      h.theta = rest;
      h.theta.segment<2>(6).setZero();
      setWristInTheta(h.theta, wrist_pose, rest);
      splitAt(h, wrist, axis);  // every point in front lies within back * length of the hand's end
      hypotheses.push_back(std::move(h));
    }
  }
  // Every hypothesis fitted fully, or (coarse_iterations) coarse to fine: a few iterations for each,
  // the rest for the two best.
  // Each fit has its own input (the points of its split), so that the hypotheses fit on both cores.
  const auto refine = [&](Hypothesis& h, int iterations) {
    HandIcpInput own = input;
    own.points = h.hand_points;
    own.arm_points = h.arm_points;
    HandIcpOptions own_fit = fit;
    own_fit.max_iterations = iterations;
    h.theta = trackHand(hand, h.theta, h.theta, own, own_fit).theta;
    h.health = measureHandHealth(hand, hand.pose(h.theta), h.hand_points, depth_m, cameras.depth, 0.01);
  };
  const int coarse = options.coarse_iterations > 0 ? std::min(options.coarse_iterations, options.fit_iterations)
                                                  : options.fit_iterations;
  const int hypothesis_count = static_cast<int>(hypotheses.size());
#pragma omp parallel for schedule(dynamic, 1)
  for (int k = 0; k < hypothesis_count; ++k) refine(hypotheses[static_cast<size_t>(k)], coarse);
  std::sort(hypotheses.begin(), hypotheses.end(),
            [](const Hypothesis& a, const Hypothesis& b) { return a.health.score() > b.health.score(); });
  for (size_t k = 0; k < std::min<size_t>(2, hypotheses.size()); ++k)
    if (options.fit_iterations > coarse) refine(hypotheses[k], options.fit_iterations - coarse);
  // The best; with seeds, a fresh hypothesis must beat the best seed by seed_margin.
  const Hypothesis* best_seed = nullptr;
  const Hypothesis* best_fresh = nullptr;
  for (const Hypothesis& h : hypotheses) {
    const Hypothesis*& best_of_kind = h.seed ? best_seed : best_fresh;
    if (!best_of_kind || h.health.score() > best_of_kind->health.score()) best_of_kind = &h;
  }
  const Hypothesis* winner = best_seed;
  if (best_fresh && (!best_seed || best_fresh->health.score() > best_seed->health.score() + options.seed_margin))
    winner = best_fresh;
  if (winner) {
    detection.found = true;
    detection.theta = winner->theta;
    detection.health = winner->health;
    detection.from_seed = winner->seed;
  }

  // 5. The object: the other component nearest to the fitted hand (it is what the hand reaches for).
  const PosedHand posed = hand.pose(detection.theta);
  std::vector<std::uint8_t> other(cloud.size(), 0);
  std::vector<std::uint8_t> in_blob(cloud.size(), 0);
  for (int i : blob) in_blob[static_cast<size_t>(i)] = 1;
  Eigen::AlignedBox3f reach;  // the fitted hand grown by the object's reach: nothing beyond is asked
  for (size_t s = 0; s < posed.centres.size(); ++s)
    for (double sign : {-1.0, 1.0})
      reach.extend((posed.centres[s] + Eigen::Vector3d::Constant(sign * (hand.spheres()[s].radius + options.object_reach_m)))
                       .cast<float>());
  for (size_t i = 0; i < cloud.size(); ++i)
    if (scene[i] && !in_blob[i] && reach.contains(cloud.points[i]) &&
        hand.querySurface(posed, cloud.points[i].cast<double>()).signed_distance > segment.hand_band_m)
      other[i] = 1;
  double nearest = std::numeric_limits<double>::infinity();
  for (const auto& component : connectedComponents(cloud, other, width, height, step)) {
    if (static_cast<int>(component.size()) < options.min_object_points) continue;
    double distance = std::numeric_limits<double>::infinity();
    for (size_t k = 0; k < component.size(); k += 3)
      distance = std::min(distance, hand.querySurface(posed, cloud.points[static_cast<size_t>(component[k])].cast<double>()).signed_distance);
    if (distance > options.object_reach_m || distance >= nearest) continue;
    nearest = distance;
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    for (int i : component) centre += cloud.points[static_cast<size_t>(i)].cast<double>();
    detection.object_pose = Eigen::Isometry3d::Identity();
    detection.object_pose.translation() = centre / static_cast<double>(component.size());
    detection.object_found = true;
    detection.object_points = static_cast<int>(component.size());
  }
  return detection;
}

}  // namespace hoi
