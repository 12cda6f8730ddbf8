#include "physics/nonnegative_quadratic.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <string>

#include "base/error.h"

namespace hoi {
namespace {

// Fixed storage: no heap allocation in the contact optimiser's inner loop.
using SmallMatrix =
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxNonNegativeUnknowns, kMaxNonNegativeUnknowns>;
using SmallVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxNonNegativeUnknowns, 1>;

// The unconstrained minimiser on the passive set P, the others at 0: H_PP s_P = c_P.
SmallVector solveOnPassiveSet(const Eigen::Ref<const Eigen::MatrixXd>& H, const Eigen::Ref<const Eigen::VectorXd>& c,
                              const int* passive, int count) {
  SmallMatrix Hp(count, count);
  SmallVector cp(count);
  for (int a = 0; a < count; ++a) {
    cp[a] = c[passive[a]];
    for (int b = 0; b < count; ++b) Hp(a, b) = H(passive[a], passive[b]);
  }
  const SmallVector sp = Hp.ldlt().solve(cp);
  SmallVector s = SmallVector::Zero(H.rows());
  for (int a = 0; a < count; ++a) s[passive[a]] = sp[a];
  return s;
}

}  // namespace

Eigen::VectorXd minimizeNonNegativeQuadratic(const Eigen::Ref<const Eigen::MatrixXd>& H,
                                             const Eigen::Ref<const Eigen::VectorXd>& c, const std::vector<bool>& free) {
  const int n = static_cast<int>(c.size());
  if (n > kMaxNonNegativeUnknowns || H.rows() != n || H.cols() != n || static_cast<int>(free.size()) != n)
    throw InputError("non-negative quadratic", "has " + std::to_string(n) + " unknowns or mismatched sizes",
                     "pass at most " + std::to_string(kMaxNonNegativeUnknowns) + " unknowns, H n x n, free of size n");
  const double tolerance = 1e-12 * std::max(1.0, c.cwiseAbs().maxCoeff());
  SmallVector x = SmallVector::Zero(n);
  bool in_passive[kMaxNonNegativeUnknowns] = {};
  int passive[kMaxNonNegativeUnknowns];
  // Each outer step frees the held coordinate whose gradient most wants it to grow; the inner loop
  // walks towards the passive set's minimiser, dropping coordinates that reach 0 on the way, until
  // that minimiser is positive.
  for (int outer = 0; outer < 3 * n; ++outer) {
    const SmallVector descent = c - H * x;  // minus the gradient
    int entering = -1;
    double steepest = tolerance;
    for (int j = 0; j < n; ++j)
      if (free[j] && !in_passive[j] && descent[j] > steepest) {
        steepest = descent[j];
        entering = j;
      }
    if (entering < 0) break;  // KKT: every held coordinate's gradient is >= 0
    in_passive[entering] = true;
    for (int inner = 0; inner < 3 * n; ++inner) {
      int count = 0;
      for (int j = 0; j < n; ++j)
        if (in_passive[j]) passive[count++] = j;
      const SmallVector s = solveOnPassiveSet(H, c, passive, count);
      double step = 1.0;
      for (int a = 0; a < count; ++a) {
        const int j = passive[a];
        if (s[j] <= 0.0) step = std::min(step, x[j] > s[j] ? x[j] / (x[j] - s[j]) : 0.0);
      }
      if (step >= 1.0) {
        x = s;
        break;
      }
      x += step * (s - x);
      for (int a = 0; a < count; ++a)
        if (x[passive[a]] <= tolerance) {
          x[passive[a]] = 0.0;
          in_passive[passive[a]] = false;
        }
    }
  }
  return x.cwiseMax(0.0);
}

}  // namespace hoi
