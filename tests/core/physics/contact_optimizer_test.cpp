#include "physics/contact_optimizer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "io/error.h"

namespace hoi {
namespace {

// A candidate touching (or `distance` away from) the surface at p, pushing along `push`.
TipContactCandidate candidate(const Eigen::Vector3d& p, const Eigen::Vector3d& push, double distance) {
  TipContactCandidate c;
  c.surface_point = p;
  c.push_normal = push.normalized();
  c.distance_m = distance;
  c.tip_point = p - distance * c.push_normal;
  return c;
}

ObjectDynamics atRest(double mass = 0.2) {
  ObjectDynamics d;
  d.required_force = Eigen::Vector3d(0, -mass * 9.81, 0);  // m a - m g with a = 0, g along +y
  return d;
}

TEST(ContactOptimizer, TwoOppositeTipsHoldAnObjectAtRest) {
  std::array<TipContactCandidate, kFingerCount> c;
  c[0] = candidate({-0.04, 0, 0}, {1, 0, 0}, 0.0);   // thumb on the -x face pushes +x
  c[1] = candidate({0.04, 0, 0}, {-1, 0, 0}, 0.0);   // index on the +x face pushes -x
  for (int f = 2; f < 5; ++f) c[f] = candidate({0.0, -0.06, 0.01 * f}, {0, 1, 0}, 0.05);  // far away
  ContactOptimizerOptions options;
  options.weight_regularization = 1e-4;  // forces as small as the wrench allows
  options.max_iterations = 200;
  const ContactOptimizationResult r = optimizeContacts(c, atRest(), options);
  Eigen::Vector3d total = Eigen::Vector3d::Zero();
  for (const auto& t : r.contacts) total += t.force;
  EXPECT_LT((total + 0.2 * Eigen::Vector3d(0, 9.81, 0)).norm(), 1e-3);  // |sum F + m g|
  for (int f = 0; f < 2; ++f) {
    EXPECT_GE(frictionConeMargin(r.contacts[f].force, c[f].push_normal, options.friction_mu), -1e-9);
    EXPECT_TRUE((r.contacts[f].cone_coefficients.array() >= 0.0).all());
    EXPECT_GT(r.contacts[f].normal_force_n, 0.9);  // squeeze: 0.98 N of weight each needs N >= 0.98 / mu / ...
  }
  for (int f = 2; f < 5; ++f) EXPECT_LT(r.contacts[f].force.norm(), 0.05);
}

TEST(ContactOptimizer, ANeededTipIsPulledIntoContactAndAnUnneededOneStaysAway) {
  std::array<TipContactCandidate, kFingerCount> c;
  // Thumb and index on the line x: they cannot produce a torque about that line.
  c[0] = candidate({-0.04, 0, 0}, {1, 0, 0}, 0.0);
  c[1] = candidate({0.04, 0, 0}, {-1, 0, 0}, 0.0);
  // Middle 8 mm off the front face (z = -0.035), below the axis: it can.
  c[2] = candidate({0.0, 0.02, -0.035}, {0, 0, 1}, 0.008);
  // Ring 30 mm off, pinky 40 mm: not needed.
  c[3] = candidate({0.0, -0.02, 0.035}, {0, 0, -1}, 0.030);
  c[4] = candidate({0.02, -0.035, 0.0}, {0, 1, 0}, 0.040);
  ObjectDynamics d = atRest();
  d.required_torque = Eigen::Vector3d(0.01, 0, 0);  // an angular acceleration about x
  const ContactOptimizationResult r = optimizeContacts(c, d, ContactOptimizerOptions());
  EXPECT_LT(r.contacts[2].distance_after_m, 0.001) << "contact recovered";
  EXPECT_GT(r.contacts[2].normal_force_n, 0.1);
  EXPECT_GT(r.contacts[3].distance_after_m, 0.025) << "unneeded tip stays away";
  EXPECT_GT(r.contacts[4].distance_after_m, 0.035);
  EXPECT_LT(r.residual_torque.norm(), 2e-3);
}

// Only E_tac and E_smo (Eqs. 10-11) depend on d~, and together they are a quadratic in it whose
// minimum lies between 0 and d: no solution may move a tip further from the surface than the
// kinematics put it (with feedback, such a step accumulates frame after frame). Random grasps of a
// box, with the required wrench of a carried object.
TEST(ContactOptimizer, RefinedDistancesNeverExceedTheKinematicOnes) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const ContactOptimizerOptions options;
  int slack = 0;
  for (int trial = 0; trial < 200; ++trial) {
    std::array<TipContactCandidate, kFingerCount> c;
    for (int f = 0; f < kFingerCount; ++f) {
      const int axis = static_cast<int>(3.0 * (0.5 + 0.5 * unit(rng))) % 3;
      Eigen::Vector3d p(0.04 * unit(rng), 0.035 * unit(rng), 0.035 * unit(rng));
      const double side = unit(rng) < 0.0 ? -1.0 : 1.0;
      p[axis] = side * 0.035;
      Eigen::Vector3d push = Eigen::Vector3d::Zero();
      push[axis] = -side;
      c[f] = candidate(p, push, 0.025 * (0.5 + 0.5 * unit(rng)));
    }
    ObjectDynamics d = atRest();
    d.required_force += Eigen::Vector3d(unit(rng), unit(rng), unit(rng));
    d.required_torque = 0.02 * Eigen::Vector3d(unit(rng), unit(rng), unit(rng));
    const ContactOptimizationResult r = optimizeContacts(c, d, options);
    for (int f = 0; f < kFingerCount; ++f) {
      EXPECT_LE(r.contacts[f].distance_after_m, c[f].distance_m + 1e-9) << "trial " << trial << ", tip " << f;
      EXPECT_GE(r.contacts[f].distance_after_m, 0.0);
      // A tip that pushes (almost) nothing keeps (almost) its kinematic distance.
      if (r.contacts[f].cone_coefficients.norm() < 1e-3 &&
          std::abs(r.contacts[f].distance_after_m - c[f].distance_m) > 1e-4)
        ++slack;
    }
  }
  EXPECT_EQ(slack, 0);
}

TEST(ContactOptimizer, DegenerateInputsGiveFiniteOutputOrAClearError) {
  std::array<TipContactCandidate, kFingerCount> far;
  for (int f = 0; f < 5; ++f) far[f] = candidate({0.01 * f, -0.1, 0}, {0, 1, 0}, 0.2);  // nothing near
  ContactOptimizationResult r = optimizeContacts(far, atRest(), ContactOptimizerOptions());
  for (const auto& t : r.contacts) {
    EXPECT_TRUE(t.force.allFinite());
    EXPECT_TRUE(std::isfinite(t.distance_after_m));
  }
  std::array<TipContactCandidate, kFingerCount> collinear;
  for (int f = 0; f < 5; ++f) collinear[f] = candidate({0.01 * f, 0, 0}, {0, 1, 0}, 0.0);  // one line
  r = optimizeContacts(collinear, atRest(), ContactOptimizerOptions());
  for (const auto& t : r.contacts) EXPECT_TRUE(t.force.allFinite() && t.refined_tip.allFinite());
  auto bad = collinear;
  bad[2].surface_point.x() = std::nan("");
  EXPECT_THROW(optimizeContacts(bad, atRest(), ContactOptimizerOptions()), InputError);
}

TEST(FrictionCone, EdgesAreUnitAtTheConeAngle) {
  const Eigen::Vector3d n = Eigen::Vector3d(0.2, -1.0, 0.3).normalized();
  const FrictionConeBasis a = frictionConeBasis(n, 0.7);
  for (int e = 0; e < 4; ++e) {
    EXPECT_NEAR(a.col(e).norm(), 1.0, 1e-12);
    EXPECT_NEAR(std::acos(a.col(e).dot(n)), std::atan(0.7), 1e-12);
    EXPECT_NEAR(frictionConeMargin(a.col(e), n, 0.7), 0.0, 1e-9);
  }
  EXPECT_NEAR(a.col(0).dot(a.col(1)), a.col(2).dot(a.col(3)), 1e-12);
  EXPECT_LT(frictionConeMargin(Eigen::Vector3d(n.unitOrthogonal()), n, 0.7), 0.0);
}

}  // namespace
}  // namespace hoi
