#include "physics/contact_wrench.h"

#include <Eigen/Dense>
#include <cmath>

#include "physics/friction_cone.h"

namespace hoi {

Eigen::VectorXd solveNonNegativeLeastSquares(const Eigen::MatrixXd& a, const Eigen::VectorXd& b, int max_iterations) {
  const int n = static_cast<int>(a.cols());
  Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
  std::vector<bool> passive(n, false);
  const double tolerance = 1e-12 * std::max(1.0, a.cwiseAbs().maxCoeff());
  for (int iteration = 0; iteration < max_iterations; ++iteration) {
    const Eigen::VectorXd w = a.transpose() * (b - a * x);
    int best = -1;
    double best_w = tolerance;
    for (int j = 0; j < n; ++j)
      if (!passive[j] && w[j] > best_w) {
        best_w = w[j];
        best = j;
      }
    if (best < 0) break;
    passive[best] = true;
    for (int inner = 0; inner < 4 * n; ++inner) {
      std::vector<int> p;
      for (int j = 0; j < n; ++j)
        if (passive[j]) p.push_back(j);
      Eigen::MatrixXd ap(a.rows(), p.size());
      for (size_t k = 0; k < p.size(); ++k) ap.col(k) = a.col(p[k]);
      const Eigen::VectorXd z = ap.colPivHouseholderQr().solve(b);
      bool feasible = true;
      for (size_t k = 0; k < p.size(); ++k) feasible = feasible && z[k] > 0.0;
      if (feasible) {
        x.setZero();
        for (size_t k = 0; k < p.size(); ++k) x[p[k]] = z[k];
        break;
      }
      // Step towards z until a variable hits zero, and drop it.
      double alpha = 1.0;
      for (size_t k = 0; k < p.size(); ++k)
        if (z[k] <= 0.0) alpha = std::min(alpha, x[p[k]] / (x[p[k]] - z[k]));
      for (size_t k = 0; k < p.size(); ++k) x[p[k]] += alpha * (z[k] - x[p[k]]);
      for (size_t k = 0; k < p.size(); ++k)
        if (x[p[k]] <= tolerance) {
          x[p[k]] = 0.0;
          passive[p[k]] = false;
        }
    }
  }
  return x;
}

ContactWrenchSolution solveMinimumNormContactForces(const ContactWrenchProblem& problem) {
  const int k = static_cast<int>(problem.points.size());
  ContactWrenchSolution solution;
  solution.forces.assign(k, Eigen::Vector3d::Zero());
  Eigen::Matrix<double, 6, 1> b;
  b << problem.required_force, problem.required_torque;
  auto residuals = [&](const std::vector<Eigen::Vector3d>& forces) {
    Eigen::Vector3d f = Eigen::Vector3d::Zero(), t = Eigen::Vector3d::Zero();
    for (int i = 0; i < k; ++i) {
      f += forces[i];
      t += (problem.points[i] - problem.centre_of_mass).cross(forces[i]);
    }
    solution.force_residual_n = (f - problem.required_force).norm();
    solution.torque_residual_nm = (t - problem.required_torque).norm();
  };
  if (k == 0) {
    residuals(solution.forces);
    solution.within_friction_cones = false;
    return solution;
  }
  // Cone edges: the wrench of edge e of contact i is [x_ie; (p_i - c) x x_ie].
  Eigen::MatrixXd a(6, 4 * k);
  for (int i = 0; i < k; ++i) {
    const FrictionConeBasis basis = frictionConeBasis(problem.normals[i], problem.friction_mu);
    for (int e = 0; e < 4; ++e) {
      a.block<3, 1>(0, 4 * i + e) = basis.col(e);
      a.block<3, 1>(3, 4 * i + e) = (problem.points[i] - problem.centre_of_mass).cross(Eigen::Vector3d(basis.col(e)));
    }
  }
  // 1. A cone-feasible, small solution: NNLS on [s A; I] f = [s b; 0] (s large: the wrench first).
  // 2. Polish on the active edges: the minimum-norm f_P with A_P f_P = b, kept if it stays >= 0.
  // A larger s is tried when the polished wrench is not exact.
  Eigen::VectorXd f;
  for (double s : {1e3, 1e5, 1e7}) {
    Eigen::MatrixXd stacked(6 + 4 * k, 4 * k);
    stacked << s * a, Eigen::MatrixXd::Identity(4 * k, 4 * k);
    Eigen::VectorXd rhs = Eigen::VectorXd::Zero(6 + 4 * k);
    rhs.head<6>() = s * b;
    f = solveNonNegativeLeastSquares(stacked, rhs);
    std::vector<int> active;
    for (int j = 0; j < 4 * k; ++j)
      if (f[j] > 1e-12) active.push_back(j);
    if (!active.empty()) {
      Eigen::MatrixXd ap(6, active.size());
      for (size_t j = 0; j < active.size(); ++j) ap.col(j) = a.col(active[j]);
      const Eigen::VectorXd polished = ap.completeOrthogonalDecomposition().pseudoInverse() * b;
      if ((polished.array() >= 0.0).all() && (ap * polished - b).norm() < 1e-10) {
        f.setZero();
        for (size_t j = 0; j < active.size(); ++j) f[active[j]] = polished[j];
      }
    }
    if ((a * f - b).norm() < 1e-9) break;
  }
  for (int i = 0; i < k; ++i) {
    const FrictionConeBasis basis = frictionConeBasis(problem.normals[i], problem.friction_mu);
    solution.forces[i] = basis * f.segment<4>(4 * i);
  }
  residuals(solution.forces);
  if (solution.force_residual_n > 1e-7 || solution.torque_residual_nm > 1e-8) {
    // 3. No cone-feasible exact solution: minimum-norm 3D forces without cones.
    Eigen::MatrixXd a3(6, 3 * k);
    for (int i = 0; i < k; ++i) {
      a3.block<3, 3>(0, 3 * i) = Eigen::Matrix3d::Identity();
      const Eigen::Vector3d r = problem.points[i] - problem.centre_of_mass;
      Eigen::Matrix3d skew;
      skew << 0, -r.z(), r.y(), r.z(), 0, -r.x(), -r.y(), r.x(), 0;
      a3.block<3, 3>(3, 3 * i) = skew;
    }
    const Eigen::VectorXd forces3 = a3.completeOrthogonalDecomposition().pseudoInverse() * b;
    for (int i = 0; i < k; ++i) solution.forces[i] = forces3.segment<3>(3 * i);
    solution.within_friction_cones = false;
    residuals(solution.forces);
  }
  return solution;
}

}  // namespace hoi
