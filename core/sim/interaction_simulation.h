#pragma once
// Hand-object interactions simulated by MuJoCo (its C API; the model is assembled as MJCF in
// memory): the ground truth of the independent benchmark (docs/benchmarks.md). Nothing of the
// method's physics is used: the object is a free body whose motion comes from MuJoCo's contacts and
// gravity alone, so it may slip, tilt in the grasp, or fall.
//
// - World frame: that of a horizontal third-person camera (x right, y down, z away from it), as
//   the generated scenarios use; gravity along +y, the table the plane y = table_height_y_m.
// - The hand: an articulated body on the kinematic chain of the project's hand (the 28-DOF theta
//   of hand/hand_model.h, one MuJoCo joint per DOF, driven by position actuators), with its own
//   size and its own geometry: capsules of constant radius along the phalanges, a box palm, a
//   forearm. Its size is drawn per sequence and is not the tracker's default.
// - The task is scripted as actuator targets (approach, close, lift, carry, turn, put down, open,
//   retreat; a push; a drop); what the object does follows from the contacts.
#include <Eigen/Geometry>
#include <array>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "hand/hand_model.h"
#include "object/object_shape.h"
#include "geometry/triangle_mesh.h"
#include "physics/physics_options.h"
#include "sim/object_primitives.h"

namespace hoi {

// An object of the benchmark. family: box, bar, cylinder, sphere, mug, plate, or mesh (mesh_file).
struct SimObjectSpec {
  std::string family = "box";
  std::vector<ShapePrimitive> primitives;  // the shape (empty for a mesh)
  std::filesystem::path mesh_file;         // family "mesh": a closed PLY/OBJ in metres
  double mass_kg = kPaperObjectMassKg;
  double friction_mu = kPaperFrictionMu;
};
// The families' shapes at a given size scale (1: a hand-sized object): the primitives above.
SimObjectSpec makeSimObject(const std::string& family, double scale, double mass_kg, double friction_mu);

struct SimHandSpec {
  double hand_length_m = 0.18;  // wrist to middle fingertip (HandModel::makeDefaultRightHand)
  double palm_width_m = 0.085;
  double width_scale = 1.0;     // the phalanges' and palm's thickness against the sphere-mesh's
};

// One geom of the simulated hand, in the frame of the hand joint (HandModel::joints) it moves with.
struct SimHandGeom {
  ShapePrimitive shape;
  int joint = 0;
  int finger = -1;        // the finger whose distal phalanx this is, else -1
  bool collides = true;   // false: drawn only (the forearm)
};
// The simulated hand's geometry on `hand`'s chain: a capsule along each phalanx (the radius of its
// sphere-mesh pill's mean times width_scale), a box palm, a sphere at the thumb's base and a
// forearm reaching 0.35 m back from the wrist.
std::vector<SimHandGeom> buildSimHandGeoms(const HandModel& hand, double width_scale);

struct InteractionSpec {
  std::string name;
  SimObjectSpec object;
  SimHandSpec hand;
  std::string task = "pick-place";  // pick-place, push, drop
  int frames = 150;                 // at fps
  double fps = 30.0;
  double table_height_y_m = 0.10;
  Eigen::Vector3d object_position_m = Eigen::Vector3d(0.0, 0.0, 0.50);  // on the table (x, z used)
  double object_yaw_rad = 0.0;  // about the vertical
  double lift_m = 0.10;         // pick-place: how high the object is carried
  double turn_rad = 0.5;        // pick-place: how far it is turned while carried
  unsigned seed = 1;
  void validate() const;  // throws InputError naming the field
};

struct SimulatedFrame {
  int index = 0;
  HandPose theta = HandPose::Zero();  // the simulated joints (not the targets), world frame
  Eigen::Isometry3d object_pose = Eigen::Isometry3d::Identity();  // canonical -> world
  Eigen::Vector3d object_linear_velocity = Eigen::Vector3d::Zero();   // of the centre of mass (m/s)
  Eigen::Vector3d object_angular_velocity = Eigen::Vector3d::Zero();  // world (rad/s)
  Eigen::Vector3d object_linear_acceleration = Eigen::Vector3d::Zero();   // centre of mass, over the frame
  Eigen::Vector3d object_angular_acceleration = Eigen::Vector3d::Zero();
  // Per fingertip (the distal phalanx): touching the object at the frame, where (the mean contact
  // point), along which normal (outward from the object), and MuJoCo's contact force on the object
  // averaged over the frame interval (t - 1/fps, t] (the impulse over the interval / 1/fps).
  std::array<bool, kFingerCount> tip_touching{};
  std::array<Eigen::Vector3d, kFingerCount> tip_contact_point_m, tip_contact_normal, tip_force_n;
  // The rest of the hand (other phalanges, palm) on the object, and the table's push on it, both
  // averaged over the interval as above and taken about the centre of mass.
  Eigen::Vector3d other_hand_force_n = Eigen::Vector3d::Zero(), other_hand_torque_nm = Eigen::Vector3d::Zero();
  Eigen::Vector3d support_force_n = Eigen::Vector3d::Zero(), support_torque_nm = Eigen::Vector3d::Zero();
  Eigen::Vector3d tip_torque_nm = Eigen::Vector3d::Zero();  // the fingertips' forces about the centre of mass
  bool on_support = false;  // touching the table
  bool held = false;        // off the table and touched by the hand
  // World poses of the hand's geoms (SimulatedInteraction::hand_geoms), for rendering.
  std::vector<Eigen::Isometry3d> hand_geom_poses;
};

struct SimulatedInteraction {
  InteractionSpec spec;
  std::string simulator;     // "mujoco 2.2.2"
  HandModel hand;            // the true hand's chain (the size of spec.hand); theta poses it
  std::unique_ptr<ObjectShape> object;  // the true object, canonical frame
  MassProperties mass;       // MuJoCo's (centre of mass and inertia in the canonical frame)
  std::vector<SimHandGeom> hand_geoms;     // the forearm last
  std::array<double, kFingerCount> tip_radius_m{};  // radius of each distal phalanx's capsule
  Eigen::Vector3d gravity = Eigen::Vector3d(0.0, kStandardGravityMS2, 0.0);
  std::vector<SimulatedFrame> frames;
  // The fingertip a person would click: the distal end of the distal phalanx, on its surface.
  std::array<Eigen::Vector3d, kFingerCount> clickedTips(const SimulatedFrame& frame) const;
};

// Runs the simulation. Throws InputError naming the sequence when the spec is bad, the object mesh
// is not closed or has no volume, or the simulation diverges (NaN, or the object leaves the scene).
SimulatedInteraction simulateInteraction(const InteractionSpec& spec);

// Force replay (docs/benchmarks.md): the object alone as a free body in MuJoCo under gravity, from
// `start_pose` and the velocities given, with `forces[k]` (world, N, at points_m[k], world) applied
// over frame interval k. Returns the object pose at the end of each interval.
struct ReplayInterval {
  std::vector<Eigen::Vector3d> points_m, forces_n;
};
std::vector<Eigen::Isometry3d> replayObjectForces(const SimulatedInteraction& sim, const Eigen::Isometry3d& start_pose,
                                                  const Eigen::Vector3d& linear_velocity,
                                                  const Eigen::Vector3d& angular_velocity,
                                                  const std::vector<ReplayInterval>& intervals);

// The simulation displacement of ObMan / ContactOpt: the geoms of `hand` (the estimate's own, e.g.
// the tracker's default; built as buildSimHandGeoms builds the simulated one, width scale 1) frozen
// at `theta`, the object released at `object_pose` at rest beside the table, simulated for
// `seconds`: how far its centre of mass moves (m).
double simulationDisplacementM(const SimulatedInteraction& sim, const HandModel& hand, const HandPose& theta,
                               const Eigen::Isometry3d& object_pose, double seconds = 1.0);

}  // namespace hoi
