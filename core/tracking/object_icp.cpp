#include "tracking/object_icp.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <cmath>

#include "geometry/rigid_transform.h"
#include "base/error.h"
#include "base/option_fields.h"

namespace hoi {

void ObjectIcpOptions::validate() const {
  checkOptionRanges(*this);
}

namespace {

// The small motion xi = (v, omega) as a rigid transform (first-order exponential map).
Eigen::Isometry3d smallMotion(const Eigen::Matrix<double, 6, 1>& xi) {
  return rigidFromAxisAngle(xi.tail<3>(), xi.head<3>());
}

}  // namespace

ObjectIcpResult trackObject(const std::vector<Eigen::Vector3f>& points, const TsdfVolume& model,
                            const Eigen::Isometry3d& initial, const ObjectIcpOptions& options,
                            const Eigen::Isometry3d* previous) {
  ObjectIcpResult result;
  result.camera_from_object = initial;
  if (model.integratedFrames() == 0) return result;
  auto lost = [&] {
    result.lost = true;
    result.converged = false;
    result.camera_from_object = previous ? *previous : initial;
    return result;
  };
  if (points.empty()) return lost();
  const size_t stride = std::max<size_t>(1, points.size() / options.max_points);
  const float limit = static_cast<float>(options.max_residual_fraction * model.options().truncation_m);
  const double scale = 1.0 / model.options().truncation_m;  // residuals in truncation units
  Eigen::Isometry3d W = initial;
  Eigen::Matrix<double, 6, 6> information = Eigen::Matrix<double, 6, 6>::Zero();  // of the last iteration, undamped
  double mean_squared_radius = 0.0;
  for (int iteration = 0; iteration < options.max_iterations; ++iteration) {
    // W' = W exp(xi) (xi in the object frame): q' = q - v + q x omega to first order, so
    // d(q') = d(q) + g.(-v) + omega.(g x q).
    Eigen::Matrix<double, 6, 6> JtJ = Eigen::Matrix<double, 6, 6>::Zero();
    Eigen::Matrix<double, 6, 1> Jtr = Eigen::Matrix<double, 6, 1>::Zero();
    double squared = 0.0, radius_squared = 0.0;
    int inliers = 0;
    const Eigen::Isometry3f to_object = W.inverse().cast<float>();
    for (size_t i = 0; i < points.size(); i += stride) {
      const Eigen::Vector3f q = to_object * points[i];
      float d;
      Eigen::Vector3f g;
      if (!model.distanceAndGradient(q, &d, &g) || std::abs(d) > limit || g.squaredNorm() < 0.25f) continue;
      Eigen::Matrix<double, 6, 1> J;
      J.head<3>() = -g.cast<double>() * scale;
      J.tail<3>() = g.cast<double>().cross(q.cast<double>()) * scale;
      const double r = d * scale;
      const double huber = options.huber_m * scale;
      const double w = std::abs(r) <= huber ? 1.0 : huber / std::abs(r);
      JtJ += w * J * J.transpose();
      Jtr += w * J * r;
      squared += double(d) * d;
      radius_squared += q.cast<double>().squaredNorm();
      ++inliers;
    }
    result.inliers = inliers;
    if (iteration == 0) result.initial_inliers = inliers;
    if (inliers < 12) {
      if (iteration == 0) return lost();
      break;
    }
    result.rms_m = std::sqrt(squared / inliers);
    information = JtJ;
    mean_squared_radius = radius_squared / inliers;
    // Damping towards the prediction: W stays put along directions the points do not constrain.
    const double prior = options.motion_prior_weight * inliers / 100.0;
    JtJ.diagonal().array() += prior + 1e-9;
    const Eigen::Matrix<double, 6, 1> xi = JtJ.ldlt().solve(-Jtr);
    if (!xi.allFinite()) break;
    W = W * smallMotion(xi);
    result.iterations = iteration + 1;
    if (xi.head<3>().norm() + xi.tail<3>().norm() * 0.05 < options.min_update_m) {
      result.converged = true;
      break;
    }
  }
  if (previous && options.unobservable_ratio > 0.0 && result.inliers >= 12 && mean_squared_radius > 0.0) {
    // In coordinates y = (v, L omega), L the points' rms radius, a turn counts as the surface motion it
    // makes; directions of little information take the previous pose's component (to first order).
    const double L = std::sqrt(mean_squared_radius);
    Eigen::Matrix<double, 6, 1> x_from_y;  // xi = diag(x_from_y) y
    x_from_y << 1.0, 1.0, 1.0, 1.0 / L, 1.0 / L, 1.0 / L;
    const Eigen::Matrix<double, 6, 6> H = x_from_y.asDiagonal() * information * x_from_y.asDiagonal();
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> eigen(H);
    const Eigen::Isometry3d to_previous = W.inverse() * *previous;  // in the object frame, as xi
    Eigen::Matrix<double, 6, 1> y;
    y.head<3>() = to_previous.translation();
    const Eigen::AngleAxisd turn(to_previous.linear());
    y.tail<3>() = L * turn.angle() * turn.axis();
    Eigen::Matrix<double, 6, 1> held = Eigen::Matrix<double, 6, 1>::Zero();
    const double largest = eigen.eigenvalues().maxCoeff();
    for (int k = 0; k < 6; ++k)
      if (eigen.eigenvalues()[k] < options.unobservable_ratio * largest) {
        held += eigen.eigenvectors().col(k) * eigen.eigenvectors().col(k).dot(y);
        ++result.held_directions;
      }
    if (result.held_directions > 0) W = W * smallMotion(x_from_y.asDiagonal() * held);
  }
  // A jump no hand makes in a frame, or an ICP that walked away from the points: keep the prediction.
  if ((W.translation() - initial.translation()).norm() > options.max_motion_m ||
      result.inliers < options.min_inlier_retention * result.initial_inliers) {
    result.refused = true;
    result.converged = false;
    return result;
  }
  result.camera_from_object = orthonormalized(W);
  return result;
}

}  // namespace hoi
