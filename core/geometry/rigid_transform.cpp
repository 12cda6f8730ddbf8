#include "geometry/rigid_transform.h"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>

#include "base/error.h"

namespace hoi {

Eigen::Isometry3d rigidFromAxisAngle(const Eigen::Vector3d& axis_angle,
                                     const Eigen::Vector3d& translation) {
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  const double angle = axis_angle.norm();
  if (angle > 1e-12) out.linear() = Eigen::AngleAxisd(angle, axis_angle / angle).toRotationMatrix();
  out.translation() = translation;
  return out;
}

Eigen::Vector3d axisAngleOf(const Eigen::Isometry3d& transform) {
  const Eigen::AngleAxisd aa(transform.linear());
  return aa.axis() * aa.angle();
}

void validateRigid(const Eigen::Matrix4d& m, const std::string& field) {
  if (!m.allFinite()) throw InputError(field, "contains NaN or infinity", "give a finite 4x4 matrix");
  if (m.row(3).transpose() != Eigen::Vector4d(0, 0, 0, 1))
    throw InputError(field, "last row must be 0 0 0 1");
  const Eigen::Matrix3d r = m.topLeftCorner<3, 3>();
  const double orth_error = (r * r.transpose() - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (orth_error > 1e-6 || r.determinant() < 0.0)
    throw InputError(field, "rotation part is not a rotation (orthonormality error " +
                                std::to_string(orth_error) + ")",
                     "give an orthonormal 3x3 block with determinant +1");
}

void validateRigid(const Eigen::Isometry3d& transform, const std::string& field) {
  validateRigid(transform.matrix(), field);
}

Eigen::Isometry3d orthonormalized(const Eigen::Isometry3d& transform) {
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(transform.linear(), Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
  d(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1.0 : 1.0;
  Eigen::Isometry3d out = transform;
  out.linear() = svd.matrixU() * d * svd.matrixV().transpose();
  return out;
}

double rotationAngleBetween(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  const Eigen::Matrix3d relative = a.linear().transpose() * b.linear();
  const double c = std::clamp((relative.trace() - 1.0) * 0.5, -1.0, 1.0);
  return std::acos(c);
}

double translationDistance(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return (a.translation() - b.translation()).norm();
}

Eigen::Isometry3d interpolateRigid(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b,
                                   double s) {
  const Eigen::Quaterniond qa(a.linear()), qb(b.linear());
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.linear() = qa.slerp(s, qb).toRotationMatrix();
  out.translation() = (1.0 - s) * a.translation() + s * b.translation();
  return out;
}

}  // namespace hoi
