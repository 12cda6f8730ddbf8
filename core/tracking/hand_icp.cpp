#include "tracking/hand_icp.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>

#include "base/error.h"
#include "base/option_fields.h"

namespace hoi {

void HandIcpOptions::validate() const {
  checkOptionRanges(*this);
}

NearestMaskPixel::NearestMaskPixel(const cv::Mat& mask) {
  if (mask.empty()) return;  // no mask (a fit to points alone): no silhouette term
  // distanceTransform measures to the nearest zero pixel: hand pixels become the zeros. With
  // DIST_LABEL_PIXEL every zero pixel gets its own label, in raster order from 1.
  cv::Mat source = mask == 0;
  for (int v = 0; v < mask.rows; ++v)
    for (int u = 0; u < mask.cols; ++u)
      if (mask.at<std::uint8_t>(v, u)) pixels_.emplace_back(float(u), float(v));
  if (pixels_.empty()) return;
  cv::Mat distance;
  cv::distanceTransform(source, distance, labels_, cv::DIST_L2, cv::DIST_MASK_5, cv::DIST_LABEL_PIXEL);
}

Eigen::Vector2f NearestMaskPixel::nearest(int u, int v) const {
  const int label = labels_.at<int>(v, u);
  return pixels_[std::clamp(label - 1, 0, static_cast<int>(pixels_.size()) - 1)];
}

namespace {

using RowJacobian = Eigen::Matrix<double, 1, kHandDofCount>;
using Hessian = Eigen::Matrix<double, kHandDofCount, kHandDofCount>;
using Gradient = Eigen::Matrix<double, kHandDofCount, 1>;

struct NormalEquations {
  double energy = 0.0;
  Hessian H = Hessian::Zero();
  Gradient g = Gradient::Zero();
  double data_squared_mm = 0.0;
  int data_count = 0;
  void add(double r, const RowJacobian& J, double weight) {
    energy += weight * r * r;
    H.noalias() += weight * J.transpose() * J;
    g.noalias() += weight * J.transpose() * r;
  }
};

class HandEnergy {
 public:
  HandEnergy(const HandModel& hand, const HandPose& previous, const HandIcpInput& input, const HandIcpOptions& options)
      : hand_(hand), previous_(previous), input_(input), options_(options), silhouette_(input.hand_mask) {
    const size_t stride = std::max<size_t>(1, input.points.size() / options.max_points);
    for (size_t i = 0; i < input.points.size(); i += stride) points_.push_back(input.points[i].cast<double>());
    if (options.max_arm_points > 0) {
      const size_t arm_stride = std::max<size_t>(1, input.arm_points.size() / options.max_arm_points);
      for (size_t i = 0; i < input.arm_points.size(); i += arm_stride) arm_points_.push_back(input.arm_points[i].cast<double>());
    }
    finger_of_sphere_.reserve(hand.spheres().size());
    for (const auto& sphere : hand.spheres()) finger_of_sphere_.push_back(fingerOfDof(hand.joints()[sphere.joint].dof));
    // Finger-finger pairs, skipping the knuckle spheres (their overlap is part of the palm).
    for (size_t a = 0; a < hand.spheres().size(); ++a)
      for (size_t b = a + 1; b < hand.spheres().size(); ++b)
        if (finger_of_sphere_[a] >= 0 && finger_of_sphere_[b] >= 0 && finger_of_sphere_[a] != finger_of_sphere_[b] &&
            !isKnuckle(a) && !isKnuckle(b))
          collision_pairs_.emplace_back(int(a), int(b));
  }
  int pointsUsed() const { return static_cast<int>(points_.size()); }

  // E_prior acts on the fingers the data does not hold: those with fewer than
  // pose_prior_hidden_points of the hand points nearest to their spheres (knuckles left out) at
  // `start`. The seen fingers are the condition: the prior moves only the hidden ones, towards
  // their most likely pose given the seen ones (the Gaussian's conditional mean).
  void markHiddenFingers(const HandPose& start) {
    hidden_.fill(false);
    if (options_.pose_prior_weight <= 0.0) return;
    const PosedHand posed = hand_.pose(start);
    std::array<int, kFingerCount> counts{};
    for (const Eigen::Vector3d& p : points_) {
      double nearest = std::numeric_limits<double>::infinity();
      int finger = -1;
      for (size_t s = 0; s < hand_.spheres().size(); ++s) {
        const double d = (p - posed.centres[s]).norm() - hand_.spheres()[s].radius;
        if (d < nearest) {
          nearest = d;
          finger = isKnuckle(s) ? -1 : finger_of_sphere_[s];
        }
      }
      if (finger >= 0) ++counts[finger];
    }
    for (int f = 0; f < kFingerCount; ++f) hidden_[f] = counts[f] < options_.pose_prior_hidden_points;
  }
  const std::array<bool, kFingerCount>& hiddenFingers() const { return hidden_; }

  NormalEquations evaluate(const HandPose& theta) const {
    NormalEquations eq;
    const PosedHand posed = hand_.pose(theta);
    addData(posed, eq);
    addArm(posed, eq);
    addSilhouette(posed, eq);
    addLimits(theta, eq);
    addTemporal(theta, eq);
    addCollisions(posed, eq);
    addPenetration(posed, eq);
    addPosePrior(theta, eq);
    return eq;
  }

 private:
  bool isKnuckle(size_t sphere) const {
    const int dof = hand_.joints()[hand_.spheres()[sphere].joint].dof;
    return dof >= fingerDofBase(0) && (dof - fingerDofBase(0)) % 4 == 0 && finger_of_sphere_[sphere] != 0;
  }

  void addData(const PosedHand& posed, NormalEquations& eq) const {
    if (points_.empty() || options_.data_weight <= 0.0) return;
    const double weight = options_.data_weight / points_.size();
    // The closest points on both cores (each point's own query); the sums below stay in order, so
    // the result does not depend on the thread count.
    const int count = static_cast<int>(points_.size());
    std::vector<HandSurfaceQuery> queries(points_.size());
#pragma omp parallel for schedule(static) if (count >= 64)
    for (int i = 0; i < count; ++i) queries[static_cast<size_t>(i)] = hand_.querySurface(posed, points_[static_cast<size_t>(i)]);
    for (const HandSurfaceQuery& q : queries) {
      if (q.block < 0) continue;
      // The closest point moves with the block's sphere nearest to it.
      const HandBlock& block = hand_.blocks()[q.block];
      int sphere = block.spheres[0];
      double best = std::numeric_limits<double>::infinity();
      for (int k : block.spheres) {
        if (k < 0) continue;
        const double d = (posed.centres[k] - q.closest_point).squaredNorm();
        if (d < best) { best = d; sphere = k; }
      }
      const auto J = hand_.pointJacobian(posed, hand_.spheres()[sphere].joint, q.closest_point);
      const double r = 1000.0 * q.signed_distance;  // mm
      const RowJacobian Jr = -1000.0 * q.normal.transpose() * J;
      const double huber = options_.data_huber_mm;
      const double robust = std::abs(r) <= huber ? 1.0 : huber / std::abs(r);
      eq.add(r, Jr, weight * robust);
      eq.data_squared_mm += r * r;
      ++eq.data_count;
    }
  }

  void addArm(const PosedHand& posed, NormalEquations& eq) const {
    if (arm_points_.empty() || options_.arm_weight <= 0.0 || options_.data_weight <= 0.0) return;
    const int joint = hand_.forearmJoint();
    const Eigen::Isometry3d& frame = posed.joint_frames[static_cast<size_t>(joint)];
    const Eigen::Vector3d wrist = frame.translation();
    const Eigen::Vector3d along_arm = -frame.linear().col(1);
    const double radius = hand_.forearmRadiusM();
    // The arm is seen only where some of its points lie arm_seen_from_m or more up the arm; nearer
    // the wrist, the hand's own back passes the forearm cut, and a hand seen without its arm would
    // have the capsule dragged onto it.
    int up_the_arm = 0;
    for (const Eigen::Vector3d& p : arm_points_) up_the_arm += (p - wrist).dot(along_arm) >= options_.arm_seen_from_m;
    if (up_the_arm < options_.arm_seen_points) return;
    const double weight = options_.data_weight * options_.arm_weight / arm_points_.size();
    const double huber = options_.data_huber_mm;
    for (const Eigen::Vector3d& p : arm_points_) {
      // The capsule's axis runs from the wrist up the arm; its far end lies beyond any region of interest.
      const double along = std::max(0.0, (p - wrist).dot(along_arm));
      const Eigen::Vector3d axis_point = wrist + along * along_arm;
      const Eigen::Vector3d offset = p - axis_point;
      const double distance = offset.norm();
      if (distance < 1e-9) continue;
      const Eigen::Vector3d n = offset / distance;
      const auto J = hand_.pointJacobian(posed, joint, axis_point);
      const double r = 1000.0 * (distance - radius);
      const RowJacobian Jr = -1000.0 * n.transpose() * J;
      const double robust = std::abs(r) <= huber ? 1.0 : huber / std::abs(r);
      eq.add(r, Jr, weight * robust);
    }
  }

  void addSilhouette(const PosedHand& posed, NormalEquations& eq) const {
    if (silhouette_.empty() || options_.silhouette_weight <= 0.0) return;
    const PinholeIntrinsics& K = input_.intrinsics;
    const double weight = options_.silhouette_weight / hand_.spheres().size();
    for (size_t s = 0; s < hand_.spheres().size(); ++s) {
      const Eigen::Vector3d c = posed.centres[s];
      if (c.z() <= 0.05) continue;
      const Eigen::Vector3d x = c - hand_.spheres()[s].radius * c.normalized();  // faces the camera
      const Eigen::Vector2d pixel = K.project(x);
      const int u = static_cast<int>(std::lround(pixel.x())), v = static_cast<int>(std::lround(pixel.y()));
      if (u < 0 || v < 0 || u >= K.width || v >= K.height) continue;
      if (input_.hand_mask.at<std::uint8_t>(v, u)) continue;
      const float depth = input_.depth_m.empty() ? 0.0f : input_.depth_m.at<float>(v, u);
      if (depth > 0.0f && depth < x.z() - 0.01) continue;  // hidden behind something in front (the object)
      const Eigen::Vector2f target = silhouette_.nearest(u, v);
      Eigen::Matrix<double, 2, 3> projection;
      projection << K.fx / x.z(), 0.0, -K.fx * x.x() / (x.z() * x.z()), 0.0, K.fy / x.z(), -K.fy * x.y() / (x.z() * x.z());
      const auto J = hand_.pointJacobian(posed, hand_.spheres()[s].joint, c);
      const Eigen::Matrix<double, 2, kHandDofCount> Jp = projection * J;
      eq.add(pixel.x() - target.x(), Jp.row(0), weight);
      eq.add(pixel.y() - target.y(), Jp.row(1), weight);
    }
  }

  void addLimits(const HandPose& theta, NormalEquations& eq) const {
    if (options_.limit_weight <= 0.0) return;
    const auto& limits = hand_.limits();
    for (int i = 0; i < kHandDofCount; ++i) {
      RowJacobian J = RowJacobian::Zero();
      J[i] = 1.0;
      if (theta[i] > limits.upper[i]) eq.add(theta[i] - limits.upper[i], J, options_.limit_weight);
      if (theta[i] < limits.lower[i]) eq.add(theta[i] - limits.lower[i], J, options_.limit_weight);
    }
  }

  void addTemporal(const HandPose& theta, NormalEquations& eq) const {
    if (options_.temporal_weight <= 0.0) return;
    for (int i = 0; i < kHandDofCount; ++i) {
      // mm: the wrist's translation, and the joints below the wrist's global turn by their lever.
      const double unit = i < 3 ? 1000.0 : i < 6 ? 1.0 : options_.temporal_joint_lever_mm;
      RowJacobian J = RowJacobian::Zero();
      J[i] = unit;
      eq.add(unit * (theta[i] - previous_[i]), J, options_.temporal_weight / kHandDofCount);
    }
  }

  // E_prior = |U (theta_f - mean)|^2 (tracking/hand_pose_prior.h), one residual per finger DOF.
  void addPosePrior(const HandPose& theta, NormalEquations& eq) const {
    if (options_.pose_prior_weight <= 0.0 || std::none_of(hidden_.begin(), hidden_.end(), [](bool h) { return h; })) return;
    const HandPosePrior& prior = input_.pose_prior ? *input_.pose_prior : shippedHandPosePrior();
    const FingerPose residuals = prior.whitening() * (fingerPose(theta) - prior.meanRad());
    const double weight = options_.pose_prior_weight / kFingerDofCount;
    for (int i = 0; i < kFingerDofCount; ++i) {
      RowJacobian J = RowJacobian::Zero();
      for (int f = 0; f < kFingerCount; ++f)  // derivatives for the hidden fingers' DOFs only
        if (hidden_[f]) J.segment<4>(fingerDofBase(f)) = prior.whitening().row(i).segment<4>(4 * f);
      eq.add(residuals[i], J, weight);
    }
  }

  void addCollisions(const PosedHand& posed, NormalEquations& eq) const {
    if (options_.collision_weight <= 0.0) return;
    const double weight = options_.collision_weight / std::max<size_t>(1, collision_pairs_.size()) * 10.0;
    for (const auto& [a, b] : collision_pairs_) {
      const Eigen::Vector3d offset = posed.centres[a] - posed.centres[b];
      const double distance = offset.norm();
      const double overlap = hand_.spheres()[a].radius + hand_.spheres()[b].radius - distance;
      if (overlap <= 0.0 || distance < 1e-9) continue;
      const Eigen::Vector3d u = offset / distance;
      const auto Ja = hand_.pointJacobian(posed, hand_.spheres()[a].joint, posed.centres[a]);
      const auto Jb = hand_.pointJacobian(posed, hand_.spheres()[b].joint, posed.centres[b]);
      eq.add(1000.0 * overlap, -1000.0 * u.transpose() * (Ja - Jb), weight);
    }
  }

  void addPenetration(const PosedHand& posed, NormalEquations& eq) const {
    if (!input_.object || options_.penetration_weight <= 0.0 || input_.object->integratedFrames() == 0) return;
    const Eigen::Isometry3d to_object = input_.camera_from_object.inverse();
    const Eigen::Matrix3d rotation = input_.camera_from_object.linear();
    const float band = 0.9f * static_cast<float>(input_.object->options().truncation_m);
    const double weight = options_.penetration_weight / hand_.spheres().size() * 10.0;
    for (size_t s = 0; s < hand_.spheres().size(); ++s) {
      float d;
      Eigen::Vector3f gradient;
      const Eigen::Vector3f centre = (to_object * posed.centres[s]).cast<float>();
      const bool found = options_.penetration_in_hull ? input_.object->hullDistanceAndGradient(centre, &d, &gradient)
                                                      : input_.object->distanceAndGradient(centre, &d, &gradient);
      if (!found || d > band) continue;
      const double depth = hand_.spheres()[s].radius - d - 0.001 * options_.penetration_tolerance_mm;
      if (depth <= 0.0 || gradient.squaredNorm() < 0.25f) continue;
      const Eigen::Vector3d n = rotation * gradient.cast<double>().normalized();
      const auto J = hand_.pointJacobian(posed, hand_.spheres()[s].joint, posed.centres[s]);
      eq.add(1000.0 * depth, -1000.0 * n.transpose() * J, weight);
    }
  }

  const HandModel& hand_;
  const HandPose& previous_;
  const HandIcpInput& input_;
  const HandIcpOptions& options_;
  NearestMaskPixel silhouette_;
  std::vector<Eigen::Vector3d> points_;
  std::vector<Eigen::Vector3d> arm_points_;
  std::vector<int> finger_of_sphere_;
  std::vector<std::pair<int, int>> collision_pairs_;
  std::array<bool, kFingerCount> hidden_{};
};

}  // namespace

HandHealth measureHandHealth(const HandModel& hand, const PosedHand& posed, const std::vector<Eigen::Vector3f>& hand_points,
                             const cv::Mat& depth_m, const PinholeIntrinsics& intrinsics, double band_m) {
  HandHealth health;
  if (!hand_points.empty()) {
    const int stride = static_cast<int>(std::max<size_t>(1, hand_points.size() / 400));
    const int counted = (static_cast<int>(hand_points.size()) + stride - 1) / stride;
    int explained = 0;
#pragma omp parallel for schedule(static) reduction(+ : explained)
    for (int k = 0; k < counted; ++k)
      if (std::abs(hand.querySurface(posed, hand_points[static_cast<size_t>(k * stride)].cast<double>()).signed_distance) < band_m)
        ++explained;
    health.explained_ratio = static_cast<double>(explained) / counted;
  }
  int unsupported = 0;
  for (size_t s = 0; s < hand.spheres().size(); ++s) {
    const Eigen::Vector3d c = posed.centres[s];
    if (c.z() <= 0.05) continue;
    const Eigen::Vector3d front = c - hand.spheres()[s].radius * c.normalized();
    const Eigen::Vector2d pixel = intrinsics.project(front);
    const int u = static_cast<int>(std::lround(pixel.x())), v = static_cast<int>(std::lround(pixel.y()));
    if (u < 0 || v < 0 || u >= depth_m.cols || v >= depth_m.rows) continue;  // out of view: says nothing
    const float depth = depth_m.at<float>(v, u);
    if (depth > 0.0f && depth < front.z() - band_m) continue;  // hidden behind something in front
    ++health.model_points;
    if (!(depth > 0.0f) || depth > front.z() + band_m) ++unsupported;
  }
  health.unsupported_ratio = health.model_points ? static_cast<double>(unsupported) / health.model_points : 0.0;
  return health;
}

HandIcpResult trackHand(const HandModel& hand, const HandPose& initial, const HandPose& previous,
                        const HandIcpInput& input, const HandIcpOptions& options) {
  if (!initial.allFinite()) throw InputError("hand_icp initial theta", "holds NaN or infinity", "initialise the tracker again");
  HandEnergy energy(hand, previous, input, options);
  HandIcpResult result;
  result.points_used = energy.pointsUsed();
  HandPose theta = hand.limits().clamp(initial);
  energy.markHiddenFingers(theta);
  result.prior_fingers = energy.hiddenFingers();
  NormalEquations current = energy.evaluate(theta);
  result.energy_before = current.energy;
  double lambda = options.initial_damping;
  for (int iteration = 0; iteration < options.max_iterations; ++iteration) {
    Hessian A = current.H;
    A.diagonal() += lambda * current.H.diagonal() + Gradient::Constant(1e-6);
    const Gradient step = A.ldlt().solve(-current.g);
    if (!step.allFinite()) break;
    const HandPose candidate = hand.limits().clamp(theta + step);
    NormalEquations next = energy.evaluate(candidate);
    result.iterations = iteration + 1;
    if (next.energy < current.energy) {
      const double gain = current.energy - next.energy;
      theta = candidate;
      current = std::move(next);
      lambda = std::max(lambda / 3.0, 1e-7);
      if (gain < 1e-6 * std::max(1.0, current.energy)) break;
    } else {
      lambda *= 4.0;
    }
  }
  result.theta = theta;
  result.energy_after = current.energy;
  result.data_rms_mm = current.data_count ? std::sqrt(current.data_squared_mm / current.data_count) : 0.0;
  return result;
}

}  // namespace hoi
