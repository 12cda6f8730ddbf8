#include "physics/nonnegative_quadratic.h"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <random>

#include "base/error.h"

namespace hoi {
namespace {

// The minimiser of 1/2 x^T H x - c^T x over x >= 0 satisfies the KKT conditions: x >= 0, the gradient
// H x - c >= 0 everywhere and = 0 where x > 0. Random positive definite problems of the contact
// optimiser's size (20 cone coefficients), some coordinates held at 0.
TEST(NonNegativeQuadratic, RandomProblemsEndOnTheirKktPoint) {
  std::mt19937 rng(11);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    const int n = 20;
    const Eigen::MatrixXd A = Eigen::MatrixXd::NullaryExpr(6 + trial % 20, n, [&] { return normal(rng); });
    const Eigen::MatrixXd H = A.transpose() * A + 0.05 * Eigen::MatrixXd::Identity(n, n);
    const Eigen::VectorXd c = Eigen::VectorXd::NullaryExpr(n, [&] { return normal(rng); });
    std::vector<bool> free(n, true);
    for (int j = 0; j < n; ++j) free[j] = (j + trial) % 7 != 0;
    const Eigen::VectorXd x = minimizeNonNegativeQuadratic(H, c, free);
    const Eigen::VectorXd gradient = H * x - c;
    for (int j = 0; j < n; ++j) {
      EXPECT_GE(x[j], 0.0);
      if (!free[j]) {
        EXPECT_EQ(x[j], 0.0);
        continue;
      }
      EXPECT_GE(gradient[j], -1e-9) << "trial " << trial << ", coordinate " << j;
      if (x[j] > 1e-9) {
        EXPECT_NEAR(gradient[j], 0.0, 1e-9) << "trial " << trial << ", coordinate " << j;
      }
    }
  }
}

TEST(NonNegativeQuadratic, AnInteriorMinimumIsTheUnconstrainedOneAndABoundOneLiesOnTheBound) {
  const Eigen::Matrix2d H = (Eigen::Matrix2d() << 2, 1, 1, 3).finished();
  const Eigen::VectorXd x = minimizeNonNegativeQuadratic(H, Eigen::Vector2d(3, 4), {true, true});
  EXPECT_TRUE(x.isApprox(H.ldlt().solve(Eigen::Vector2d(3, 4)), 1e-12));
  // c = (3, -4): the unconstrained minimiser has x_1 < 0; on x_1 = 0 the minimum is x_0 = 3 / 2.
  const Eigen::VectorXd y = minimizeNonNegativeQuadratic(H, Eigen::Vector2d(3, -4), {true, true});
  EXPECT_NEAR(y[0], 1.5, 1e-12);
  EXPECT_EQ(y[1], 0.0);
}

TEST(NonNegativeQuadratic, TooManyUnknownsOrMismatchedSizesAreAClearError) {
  const int n = kMaxNonNegativeUnknowns + 1;
  EXPECT_THROW(minimizeNonNegativeQuadratic(Eigen::MatrixXd::Identity(n, n), Eigen::VectorXd::Ones(n),
                                            std::vector<bool>(n, true)),
               InputError);
  EXPECT_THROW(minimizeNonNegativeQuadratic(Eigen::MatrixXd::Identity(3, 3), Eigen::VectorXd::Ones(2), {true, true}),
               InputError);
}

}  // namespace
}  // namespace hoi
