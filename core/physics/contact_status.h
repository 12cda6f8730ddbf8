#pragma once
// Initial contact status (paper Eq. 3) and object dynamics (Sec. 4.2 item 2, Eq. 4).
#include <array>
#include <Eigen/Geometry>

#include "hand/hand_model.h"
#include "object/object_shape.h"
#include "physics/physics_options.h"

namespace hoi {

struct TipContactCandidate {
  Eigen::Vector3d tip_point = Eigen::Vector3d::Zero();       // T: point of the tip sphere nearest the object
  Eigen::Vector3d surface_point = Eigen::Vector3d::Zero();   // p_i: T projected onto the surface
  Eigen::Vector3d push_normal = Eigen::Vector3d::Zero();     // n_i: unit normal at p_i pointing into the object
  double distance_m = 0.0;                                   // d_i >= 0: tip-to-surface distance
};

// T^(r)_i = p_i + d~_i u_i (Eq. 5's tip position, Stage II item 5): the tip moved along the line of its
// projection (Eq. 3) until it is d~_i from the surface. u_i is the unit direction from p_i to T, the
// normal along which T was projected; on a smooth surface it is n_i. At an edge or a corner the normal
// at p_i turns away from the tip, and a tip that keeps its distance (d~ = d, no force) placed along
// n_i would jump sideways by up to 2 d sin(angle/2); along u_i it stays where it is. A tip on or in
// the surface (d_i = 0) goes to p_i.
Eigen::Vector3d refinedTipPosition(const TipContactCandidate& candidate, double distance_after_m);

// Eq. 3: sample the tip sphere's surface, evaluate the object's signed distance (live -> canonical
// through W^-1), take the smallest, project it onto the surface along the normal.
std::array<TipContactCandidate, kFingerCount> computeContactStatus(const HandModel& hand, const PosedHand& posed,
                                                                    const ObjectShape& object,
                                                                    const Eigen::Isometry3d& object_pose,
                                                                    const ContactStatusOptions& options);

struct ObjectDynamics {
  Eigen::Vector3d centre_of_mass = Eigen::Vector3d::Zero();        // c_o^t, camera frame
  Eigen::Vector3d linear_velocity = Eigen::Vector3d::Zero();       // v
  Eigen::Vector3d linear_acceleration = Eigen::Vector3d::Zero();   // dv/dt
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();      // w
  Eigen::Vector3d angular_acceleration = Eigen::Vector3d::Zero();  // dw/dt
  Eigen::Matrix3d inertia_world = Eigen::Matrix3d::Zero();         // R I R^T (Eq. 4 rotated)
  Eigen::Vector3d required_force = Eigen::Vector3d::Zero();        // m dv/dt - m g  (what the contacts supply)
  Eigen::Vector3d required_torque = Eigen::Vector3d::Zero();       // tau = I dw/dt + w x I w (Eq. 8)
};

// Second-order backward differences of W^{t-2}, W^{t-1}, W^t (exact for quadratic motion):
// v = (3c_t - 4c_{t-1} + c_{t-2}) / 2dt, dv/dt = (c_t - 2c_{t-1} + c_{t-2}) / dt^2; w from the
// relative rotations likewise. g = options.gravity_m_s2 along gravity_direction (a unit vector in
// the camera frame). Throws InputError for NaN poses, dt <= 0 or a direction that is not unit.
ObjectDynamics computeObjectDynamics(const Eigen::Isometry3d& w_t2, const Eigen::Isometry3d& w_t1,
                                     const Eigen::Isometry3d& w_t, double dt_s, const MassProperties& mass,
                                     const ObjectDynamicsOptions& options,
                                     const Eigen::Vector3d& gravity_direction = Eigen::Vector3d::UnitY());

}  // namespace hoi
