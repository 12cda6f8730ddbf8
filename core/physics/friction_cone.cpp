#include "physics/friction_cone.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace hoi {

FrictionConeBasis frictionConeBasis(const Eigen::Vector3d& normal, double mu) {
  const Eigen::Vector3d n = normal.normalized();
  const Eigen::Vector3d t1 = n.unitOrthogonal();
  const Eigen::Vector3d t2 = n.cross(t1);
  FrictionConeBasis a;
  a.col(0) = (n + mu * t1).normalized();
  a.col(1) = (n - mu * t1).normalized();
  a.col(2) = (n + mu * t2).normalized();
  a.col(3) = (n - mu * t2).normalized();
  return a;
}

double frictionConeMargin(const Eigen::Vector3d& force, const Eigen::Vector3d& normal, double mu) {
  const double half_angle = std::atan(mu);
  const double magnitude = force.norm();
  if (magnitude < 1e-12) return half_angle;
  const double angle = std::acos(std::clamp(force.dot(normal.normalized()) / magnitude, -1.0, 1.0));
  return half_angle - angle;
}

}  // namespace hoi
