#pragma once
// Minimum-norm contact forces that produce a required wrench on the object (Eqs. 6-8 as hard
// constraints): min sum |f_i|^2 s.t. sum A_i f_i = m (a - g), sum (p_i - c) x A_i f_i = tau,
// f_i >= 0. Used for the ground truth of generated sequences.
#include <Eigen/Core>
#include <vector>

#include "physics/physics_options.h"

namespace hoi {

struct ContactWrenchProblem {
  std::vector<Eigen::Vector3d> points;   // contact points (world)
  std::vector<Eigen::Vector3d> normals;  // unit normals pointing into the object (push direction)
  Eigen::Vector3d centre_of_mass = Eigen::Vector3d::Zero();
  Eigen::Vector3d required_force = Eigen::Vector3d::Zero();   // m (a - g)  (N)
  Eigen::Vector3d required_torque = Eigen::Vector3d::Zero();  // I dw/dt + w x I w  (N m)
  double friction_mu = kPaperFrictionMu;
};

struct ContactWrenchSolution {
  std::vector<Eigen::Vector3d> forces;  // one per contact (N), acting on the object
  double force_residual_n = 0.0;
  double torque_residual_nm = 0.0;
  bool within_friction_cones = true;  // false: no cone-feasible solution, the minimum-norm
                                      // unconstrained forces are returned
};

ContactWrenchSolution solveMinimumNormContactForces(const ContactWrenchProblem& problem);

// Lawson-Hanson non-negative least squares: min |A x - b|, x >= 0.
Eigen::VectorXd solveNonNegativeLeastSquares(const Eigen::MatrixXd& a, const Eigen::VectorXd& b, int max_iterations = 500);

}  // namespace hoi
