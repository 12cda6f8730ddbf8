#pragma once
// The linearised friction cone of paper Sec. 4.2 item 3: four unit edge forces
// x_1..x_4 = normalize(n +- mu t_1), normalize(n +- mu t_2), with t_1, t_2 tangent to n.
// A contact force F = A f, f in R^4, f >= 0, lies inside the cone.
#include <Eigen/Core>

namespace hoi {

using FrictionConeBasis = Eigen::Matrix<double, 3, 4>;

// n must be non-zero (it is normalised). t_1 is chosen deterministically from n.
FrictionConeBasis frictionConeBasis(const Eigen::Vector3d& normal, double friction_mu);

// Margin of a force to the boundary of the exact circular cone of half-angle atan(mu), in
// radians: positive inside, negative outside. Zero force gives +atan(mu).
double frictionConeMargin(const Eigen::Vector3d& force, const Eigen::Vector3d& normal, double friction_mu);

}  // namespace hoi
