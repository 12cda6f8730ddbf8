#pragma once
// What the 3D view draws of a frame's physics, in two pure steps with no VTK:
//   physicsOverlayOf(frame result)          -> PhysicsOverlay (per contact: p_i, n_i, forces, d_i, C_i)
//   physicsGeometry(overlay, layers, scale) -> coloured segments, points and labels
// PointCloudView's physics layer only turns the geometry into VTK.
#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "physics/physics_options.h"

namespace hoi {

struct FrameResult;

// What the physics computed for one frame, as the 3D view draws it (world = depth-camera frame).
struct ContactOverlay {
  int finger = 0;
  bool candidate = false;                                    // took part in Eqs. 5-11
  Eigen::Vector3d surface_point = Eigen::Vector3d::Zero();   // p_i
  Eigen::Vector3d outward_normal = Eigen::Vector3d::Zero();  // -n_i
  Eigen::Vector3d tip_before = Eigen::Vector3d::Zero();      // kinematic candidate tip T (distance d_i)
  Eigen::Vector3d tip_after = Eigen::Vector3d::Zero();       // final tip after IK
  Eigen::Vector3d force_n = Eigen::Vector3d::Zero();         // on the object
  double normal_force_n = 0.0;
  double cone_margin = 0.0;                                  // > 0 inside the cone (frictionConeMargin)
  double distance_before_m = 0.0, distance_after_m = 0.0, final_distance_m = 0.0;
  double confidence = 0.0;
  std::string slide_branch;
};
struct PhysicsOverlay {
  std::vector<ContactOverlay> contacts;
  // The table's support contacts (finger -1, candidate true): cones and forces like a tip's, in the
  // table's colour, with no label.
  std::vector<ContactOverlay> supports;
  double friction_mu = kPaperFrictionMu;
  bool has_dynamics = false;
  Eigen::Vector3d centre_of_mass = Eigen::Vector3d::Zero();
  Eigen::Vector3d gravity_force_n = Eigen::Vector3d::Zero();  // m_o g
  Eigen::Vector3d residual_force_n = Eigen::Vector3d::Zero();
  Eigen::Vector3d residual_torque_nm = Eigen::Vector3d::Zero();
  // Optional ghost: contact points and forces of the previous frames, drawn faded.
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> ghost_forces;
};
// Layers of the physics overlay; each can be hidden, as can each fingertip.
struct PhysicsLayers {
  bool cones = true, forces = true, distances = true, labels = true, dynamics = true, ghost = false;
  std::array<bool, 5> fingers{true, true, true, true, true};
};

// What physicsOverlayOf needs besides the frame: the parameters the frame was solved with, the
// object's dynamics (Eq. 4) where a model is shown, and the frames whose forces form the ghost.
struct PhysicsOverlayInputs {
  double friction_mu = kPaperFrictionMu;
  double max_candidate_distance_m = 0.0;  // a tip within it took part in Eqs. 5-11
  bool has_object_model = false;
  Eigen::Vector3d centre_of_mass_object = Eigen::Vector3d::Zero();  // c_o in the object's frame
  double object_mass_kg = kPaperObjectMassKg;
  double gravity_m_s2 = kStandardGravityMS2;
  std::vector<const FrameResult*> ghosts;  // earlier frames, or the result before a parameter change
};
PhysicsOverlay physicsOverlayOf(const FrameResult& result, const PhysicsOverlayInputs& inputs);

struct ColouredSegment {
  Eigen::Vector3d from = Eigen::Vector3d::Zero(), to = Eigen::Vector3d::Zero();
  std::array<double, 4> rgba{};
};
struct ColouredPoint {
  Eigen::Vector3d at = Eigen::Vector3d::Zero();
  std::array<double, 3> rgb{};
};
struct AnchoredLabel {
  int finger = 0;
  std::string text;  // "<slide branch> F_N .. N  d .. -> .. mm  C .."
  Eigen::Vector3d anchor = Eigen::Vector3d::Zero();
  std::array<double, 3> rgb{};
};
struct PhysicsGeometry {
  std::vector<ColouredSegment> segments;  // cones, forces, distances, ghost, dynamics
  std::vector<ColouredPoint> points;      // arrow heads, kinematic tips, the centre of mass
  std::vector<AnchoredLabel> labels;      // one per shown candidate tip
};
// The friction cones (four edges and a rim, apex at p_i, radius mu x 15 mm at 15 mm along the
// outward normal), forces scaled by `metres_per_newton` and coloured by their cone margin (green
// inside, red on the boundary), distances before (grey) and after (white), the centre of mass with
// gravity (yellow), residual force (magenta) and torque (cyan, 10x), the ghost faded. Hidden layers
// and fingers give nothing.
PhysicsGeometry physicsGeometry(const PhysicsOverlay& overlay, const PhysicsLayers& layers, double metres_per_newton);

}  // namespace hoi
