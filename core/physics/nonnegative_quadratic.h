#pragma once
// Exact minimiser of a convex quadratic over x >= 0, by Lawson and Hanson's active set on the normal
// equations (as in Bro and de Jong's fast NNLS): minimise 1/2 x^T H x - c^T x subject to x >= 0, the
// coordinates where `free` is false held at 0. H must be symmetric positive definite on the free
// coordinates. The contact optimiser (Eqs. 5-11) solves its force subproblems with it.
#include <Eigen/Core>
#include <vector>

namespace hoi {

// The contact optimiser's most: four cone coefficients for each of five tips and four supports.
constexpr int kMaxNonNegativeUnknowns = 36;

// At most kMaxNonNegativeUnknowns unknowns, else an InputError.
Eigen::VectorXd minimizeNonNegativeQuadratic(const Eigen::Ref<const Eigen::MatrixXd>& H,
                                             const Eigen::Ref<const Eigen::VectorXd>& c, const std::vector<bool>& free);

}  // namespace hoi
