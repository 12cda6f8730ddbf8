#include "physics/contact_optimizer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "base/error.h"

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

// Five tips on random faces of a box (half extents 40 x 35 x 35 mm), each 6-25 mm off the surface.
std::array<TipContactCandidate, kFingerCount> randomBoxGrasp(std::mt19937& rng) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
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
  return c;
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

// A tip the solution does not need keeps its distance, and so its place: its T^(r) is its kinematic
// tip point even where the normal at its projection does not point at it (an edge or a corner of the
// fused model, or a coarse distance field far from the surface).
TEST(ContactOptimizer, AnUnneededTipIsLeftWhereTheKinematicsPutIt) {
  std::array<TipContactCandidate, kFingerCount> c;
  c[0] = candidate({-0.04, 0, 0}, {1, 0, 0}, 0.0);
  c[1] = candidate({0.04, 0, 0}, {-1, 0, 0}, 0.0);
  for (int f = 2; f < 5; ++f) {
    c[f] = candidate({0.0, -0.035, 0.01 * f}, {0, 1, 0}, 0.03);
    c[f].tip_point = c[f].surface_point + 0.03 * Eigen::Vector3d(0.6, -0.8, 0.0);  // beside the normal
  }
  const ContactOptimizationResult r = optimizeContacts(c, atRest(), ContactOptimizerOptions());
  for (int f = 2; f < 5; ++f) {
    ASSERT_LT(r.contacts[f].force.norm(), 1e-9) << fingerNames()[f];
    EXPECT_LT((r.contacts[f].refined_tip - c[f].tip_point).norm(), 1e-9) << fingerNames()[f];
  }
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
    const std::array<TipContactCandidate, kFingerCount> c = randomBoxGrasp(rng);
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

// Box (half extents 40 x 35 x 35 mm) carried upwards: the thumb on the front face, the ring finger
// on the back face, the pinky low on the back, the index finger 10 mm and the middle finger 26 mm
// behind the back face (hidden fingers a tracker left off the box). movebox, perturbed-gt, frame 260,
// in the box's frame.
std::array<TipContactCandidate, kFingerCount> carriedBoxGrasp() {
  std::array<TipContactCandidate, kFingerCount> c;
  c[0] = candidate({-0.012, -0.005, -0.035}, {0, 0, 1}, 0.0025);
  c[1] = candidate({-0.024, -0.004, 0.035}, {0, 0, -1}, 0.010);
  c[2] = candidate({-0.004, -0.004, 0.035}, {0, 0, -1}, 0.026);
  c[3] = candidate({0.016, -0.004, 0.035}, {0, 0, -1}, 0.0008);
  c[4] = candidate({0.030, -0.022, 0.035}, {0, 0, -1}, 0.0001);
  return c;
}

// Eq. 5 for given cone coefficients, each d~ at its minimum: what the optimiser minimises.
double equationFiveEnergy(const std::array<TipContactCandidate, kFingerCount>& c, const ObjectDynamics& dynamics,
                          const ContactOptimizerOptions& o, const std::array<Eigen::Vector4d, kFingerCount>& f) {
  Eigen::Vector3d force = -dynamics.required_force, torque = -dynamics.required_torque;
  double energy = 0.0;
  for (int i = 0; i < kFingerCount; ++i) {
    const Eigen::Vector3d F = frictionConeBasis(c[i].push_normal, o.friction_mu) * f[i];
    force += F;
    torque += (c[i].surface_point - dynamics.centre_of_mass).cross(F);
    const double d = c[i].distance_m / o.distance_unit_m, s = f[i].squaredNorm();
    const double d_tilde = o.weight_smooth * d / (o.weight_smooth + o.weight_tactile * s);
    energy += o.weight_regularization * s + o.weight_tactile * d_tilde * d_tilde * s +
              o.weight_smooth * (d_tilde - d) * (d_tilde - d);
  }
  return energy + o.weight_force * force.squaredNorm() + o.weight_torque * torque.squaredNorm();
}

// Eq. 5 is not convex: a tip comes into contact or pushes nothing. Thumb and ring finger alone cannot
// hold the carried box: the index finger, 10 mm off, has to come in, and the middle finger, 26 mm
// off, is not needed. The LM over f and d~ started from the kinematic distances had stopped with the
// index finger out and 0.56 N of the weight unexplained (on movebox, perturbed-gt, full: a median of
// 0.34 N over the held frames).
TEST(ContactOptimizer, ANeededTipComesInEvenFromFarAndTheForcesBalance) {
  ObjectDynamics lifted = atRest();
  lifted.required_force.y() -= 0.2 * 0.5;  // accelerating upwards at 0.5 m/s^2
  const ContactOptimizationResult r = optimizeContacts(carriedBoxGrasp(), lifted, ContactOptimizerOptions());
  EXPECT_LT(r.residual_force.norm(), 0.05);
  EXPECT_LT(r.contacts[1].distance_after_m, 0.001) << "the index finger comes in";
  EXPECT_GT(r.contacts[1].normal_force_n, 0.1);
  EXPECT_GT(r.contacts[2].distance_after_m, 0.02) << "the middle finger is not needed";
}

// The same grasp on a box resting on the table: with the table's support contacts at the bottom
// corners, the table takes the weight and no tip is pulled in; the supports push, never pull.
TEST(ContactOptimizer, TheTableTakesTheWeightOfARestingObject) {
  std::vector<SupportContact> table;
  for (double x : {-0.04, 0.04})
    for (double z : {-0.035, 0.035}) table.push_back(SupportContact{{x, 0.035, z}, {0, -1, 0}});
  for (bool search : {false, true}) {
    ContactOptimizerOptions options;
    options.contact_set_search = search;
    const ContactOptimizationResult r = optimizeContacts(carriedBoxGrasp(), atRest(), options, nullptr, table);
    ASSERT_EQ(r.supports.size(), 4u);
    double table_push = 0.0;
    for (const OptimizedContact& s : r.supports) {
      EXPECT_TRUE((s.cone_coefficients.array() >= 0.0).all());
      EXPECT_GE(s.normal_force_n, -1e-9) << "a support never pulls";
      table_push += s.normal_force_n;
    }
    EXPECT_LT(r.residual_force.norm(), 0.05) << "search " << search;
    EXPECT_GT(table_push, 0.9 * 0.2 * 9.81);
    EXPECT_GT(r.contacts[1].distance_after_m, 0.009) << "the index finger stays where it is, search " << search;
    EXPECT_GT(r.contacts[2].distance_after_m, 0.025);
    // Without the table the same wrench pulls the index finger in (the test above).
    EXPECT_LT(optimizeContacts(carriedBoxGrasp(), atRest(), options).contacts[1].distance_after_m, 0.001);
  }
  // Lifted off the table (the weight and an upward acceleration) the supports cannot pull it up.
  ObjectDynamics lifted = atRest();
  lifted.required_force.y() = +0.5;  // pulled down harder than gravity: only a pull from above explains it
  const ContactOptimizationResult pulled = optimizeContacts(carriedBoxGrasp(), lifted, ContactOptimizerOptions(), nullptr, table);
  double pushed = 0.0;
  for (const OptimizedContact& s : pulled.supports) {
    EXPECT_GE(s.normal_force_n, -1e-9);
    pushed += s.normal_force_n;
  }
  EXPECT_LT(pushed, 0.05) << "the table pushed against the pull it cannot give";
  table.push_back(table.front());
  EXPECT_THROW(optimizeContacts(carriedBoxGrasp(), atRest(), ContactOptimizerOptions(), nullptr, table), InputError);
}

// The inspector's "why": leaving out the index finger, which the carried box needs, costs energy
// (the wrench goes unexplained); leaving out the middle finger, 26 mm off and pushing nothing,
// costs nothing.
TEST(ContactOptimizer, LeavingOutANeededTipCostsEnergyAndAnUnneededOneNothing) {
  ObjectDynamics lifted = atRest();
  lifted.required_force.y() -= 0.2 * 0.5;
  const ContactOptimizerOptions options;
  const auto choices = explainContactChoice(carriedBoxGrasp(), lifted, options);
  const ContactOptimizationResult solution = optimizeContacts(carriedBoxGrasp(), lifted, options);
  for (const TipChoice& choice : choices) EXPECT_NEAR(choice.with_tip.total(), solution.energies.total(), 1e-12);
  EXPECT_GT(choices[1].cost(), 0.1 * solution.energies.total() + 1e-3) << "the index finger is needed";
  EXPECT_GT(choices[1].without_tip.force + choices[1].without_tip.torque, solution.energies.force + solution.energies.torque);
  EXPECT_LT(std::abs(choices[2].cost()), 1e-3 * choices[1].cost()) << "the middle finger is not";
  // Left out, a tip pushes nothing and keeps its distance.
  std::array<bool, kFingerCount> left_out{};
  left_out[1] = true;
  const ContactOptimizationResult without = optimizeContacts(carriedBoxGrasp(), lifted, options, &left_out);
  EXPECT_EQ(without.contacts[1].force.norm(), 0.0);
  EXPECT_DOUBLE_EQ(without.contacts[1].distance_after_m, without.contacts[1].distance_before_m);
}

// The solution is a minimum of Eq. 5: no cone coefficient moved by +-1e-4 (within f >= 0) lowers the
// energy, and the energy reported is Eq. 5's. Random grasps of a box, with a carried object's wrench.
// After the contact set search the alternations end on a minimum to 1e-9 of the energy. The
// paper's Levenberg-Marquardt from the kinematic state (the default), and the search with one
// alternation and Levenberg-Marquardt to finish, end on a minimum to the solver's function
// tolerance (a move of 1e-4 then lowers the energy by up to 1e-5 of itself).
TEST(ContactOptimizer, TheSolutionIsAMinimumOfEquationFive) {
  ContactOptimizerOptions searched;
  searched.contact_set_search = true;
  ContactOptimizerOptions finished_by_lm = searched;
  finished_by_lm.max_alternations = 1;
  finished_by_lm.max_iterations = 200;
  for (const ContactOptimizerOptions& options : {ContactOptimizerOptions(), searched, finished_by_lm}) {
    const double tolerance = options.contact_set_search && options.max_alternations > 1 ? 1e-9 : 2e-5;
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    int not_minimal = 0;
    for (int trial = 0; trial < 100; ++trial) {
      const std::array<TipContactCandidate, kFingerCount> c = randomBoxGrasp(rng);
      ObjectDynamics d = atRest();
      d.required_force += 0.5 * Eigen::Vector3d(unit(rng), unit(rng), unit(rng));
      d.required_torque = 0.01 * Eigen::Vector3d(unit(rng), unit(rng), unit(rng));
      const ContactOptimizationResult r = optimizeContacts(c, d, options);
      std::array<Eigen::Vector4d, kFingerCount> f;
      for (int i = 0; i < kFingerCount; ++i) f[i] = r.contacts[i].cone_coefficients;
      const double energy = equationFiveEnergy(c, d, options, f);
      EXPECT_NEAR(energy, r.energies.total(), 1e-9 * (1.0 + energy)) << "trial " << trial;
      for (int i = 0; i < kFingerCount; ++i)
        for (int e = 0; e < 4; ++e)
          for (double delta : {-1e-4, 1e-4}) {
            auto moved = f;
            moved[i][e] = std::max(0.0, moved[i][e] + delta);
            if (equationFiveEnergy(c, d, options, moved) < energy - tolerance * (1.0 + energy)) ++not_minimal;
          }
    }
    EXPECT_EQ(not_minimal, 0) << options.max_alternations << " alternations, search " << options.contact_set_search;
  }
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
