#pragma once
// Contact status optimisation (paper Eqs. 5-11): over the cone coefficients f_i >= 0 and the
// distances d~_i >= 0 of the five fingertips, minimise
//   w_f |sum A_i f_i + m g - m dv/dt|^2 + w_m |sum (p_i - c) x A_i f_i - tau|^2
//   + w_reg sum |f_i|^2 + w_tac sum |d~_i f_i|^2 + w_smo sum (d~_i - d_i)^2
// with each d~_i at its exact minimum for the f_i (a closed form in [0, d_i]), so over the f_i alone.
// By default as the paper: Levenberg-Marquardt (Ceres, analytic derivatives, bounds f >= 0) from
// the kinematic state f = 0, d~ = d; then alternations of the exact d~ and the exact forces
// (physics/nonnegative_quadratic.h) until the energy settles. With contact_set_search: first the
// best set of tips in contact, each set's forces the exact minimiser over f >= 0, then the
// alternations, then Levenberg-Marquardt only where they did not settle. docs/method.md
// ("Solving Eq. 5") compares the two.
#include <array>
#include <vector>

#include "hand/hand_model.h"
#include "physics/contact_status.h"
#include "physics/friction_cone.h"

namespace hoi {

struct ContactEnergies {
  double force = 0.0, torque = 0.0, regularization = 0.0, tactile = 0.0, smooth = 0.0;
  double total() const { return force + torque + regularization + tactile + smooth; }
};

struct OptimizedContact {
  Eigen::Vector4d cone_coefficients = Eigen::Vector4d::Zero();  // f_i
  Eigen::Vector3d force = Eigen::Vector3d::Zero();              // F_i = A_i f_i (N, on the object)
  double normal_force_n = 0.0;                                  // F_N,i = n_i^T A_i f_i
  double distance_before_m = 0.0;                               // d_i
  double distance_after_m = 0.0;                                // d~_i
  Eigen::Vector3d refined_tip = Eigen::Vector3d::Zero();        // T^(r)_i = p_i + d~_i u_i (refinedTipPosition)
  FrictionConeBasis cone = FrictionConeBasis::Zero();
};

// A contact of the object with what it rests on (the table, ObjectDynamicsOptions::support_contacts):
// it enters Eqs. 6-8 like a fingertip, pushes along push_normal inside its friction cone (mu of the
// options) and never pulls; it does not move, so E_tac and E_smo (Eqs. 10-11) are 0 for it and
// E_reg (Eq. 9) weighs its force like a tip's.
struct SupportContact {
  Eigen::Vector3d point_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d push_normal = -Eigen::Vector3d::UnitY();  // into the object: up, against gravity
};
constexpr int kMaxSupportContacts = 4;

struct ContactOptimizationResult {
  std::array<OptimizedContact, kFingerCount> contacts;
  std::vector<OptimizedContact> supports;  // one per SupportContact given (refined_tip: its point)
  ContactEnergies energies;  // at the solution, weighted
  Eigen::Vector3d residual_force = Eigen::Vector3d::Zero();   // sum F - (m a - m g)
  Eigen::Vector3d residual_torque = Eigen::Vector3d::Zero();  // sum (p - c) x F - tau
  int alternations = 0;  // of the exact d~ and the exact forces
  int iterations = 0;    // of Levenberg-Marquardt (0: the alternations settled)
};

// left_out (may be null): tips held out of contact, f_i = 0 and d~_i = d_i, as those beyond
// max_candidate_distance_m are. supports: at most kMaxSupportContacts, else an InputError.
ContactOptimizationResult optimizeContacts(const std::array<TipContactCandidate, kFingerCount>& candidates,
                                           const ObjectDynamics& dynamics, const ContactOptimizerOptions& options,
                                           const std::array<bool, kFingerCount>* left_out = nullptr,
                                           const std::vector<SupportContact>& supports = {});

// Why each tip is in contact or not (the workbench's inspector): Eq. 5's terms at the solution, and
// solved again with that tip left out. A tip the solution needs costs energy when left out; one it
// does not need changes nothing.
struct TipChoice {
  ContactEnergies with_tip;     // the solution (every tip free to take part)
  ContactEnergies without_tip;  // the same problem with this tip left out
  double cost() const { return without_tip.total() - with_tip.total(); }  // what leaving it out costs
};
std::array<TipChoice, kFingerCount> explainContactChoice(const std::array<TipContactCandidate, kFingerCount>& candidates,
                                                         const ObjectDynamics& dynamics, const ContactOptimizerOptions& options,
                                                         const std::vector<SupportContact>& supports = {});

}  // namespace hoi
