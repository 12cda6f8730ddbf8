#pragma once
// Rigid transforms (rotation + translation) as Eigen::Isometry3d, with checks and conversions.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>

namespace hoi {

// Builds a rigid transform from an axis-angle vector (radians, |r| = angle) and a translation.
Eigen::Isometry3d rigidFromAxisAngle(const Eigen::Vector3d& axis_angle,
                                     const Eigen::Vector3d& translation);

// Axis-angle vector of the rotation part (|r| in [0, pi]).
Eigen::Vector3d axisAngleOf(const Eigen::Isometry3d& transform);

// Throws InputError naming `field` unless the matrix is finite, its rotation orthonormal with
// determinant +1 (to 1e-6) and its last row (0 0 0 1).
void validateRigid(const Eigen::Matrix4d& matrix, const std::string& field);
void validateRigid(const Eigen::Isometry3d& transform, const std::string& field);

// Re-orthonormalises the rotation part (SVD projection onto SO(3)).
Eigen::Isometry3d orthonormalized(const Eigen::Isometry3d& transform);

// Rotation angle (radians) and translation distance between two transforms.
double rotationAngleBetween(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b);
double translationDistance(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b);

// Interpolates rotation by slerp and translation linearly, s in [0, 1].
Eigen::Isometry3d interpolateRigid(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b,
                                   double s);

}  // namespace hoi
