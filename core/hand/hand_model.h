#pragma once
// Sphere-mesh hand (Tkach et al. 2016) on a kinematic chain with the 28-DOF theta:
//   0-2 wrist translation (m), 3-5 wrist rotation (rad, about x then y then z), 6 wrist abduction,
//   7 wrist flexion, then for thumb, index, middle, ring, pinky: abduction, flexion 1, 2, 3.
// Spheres are attached to joint frames; blocks are two-sphere pills or three-sphere wedges.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <filesystem>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

namespace hoi {

inline constexpr int kHandDofCount = 28;
inline constexpr int kFingerCount = 5;
using HandPose = Eigen::Matrix<double, kHandDofCount, 1>;  // theta

// Fingertip names in the project's order.
const std::array<std::string, kFingerCount>& fingerNames();
// theta index of finger f's first DOF (abduction); flexions follow.
inline constexpr int fingerDofBase(int finger) { return 8 + 4 * finger; }
// The finger (0 thumb .. 4 pinky) whose joint theta index `dof` is, -1 for the wrist's DOFs.
inline constexpr int fingerOfDof(int dof) { return dof >= fingerDofBase(0) ? (dof - fingerDofBase(0)) / 4 : -1; }

struct HandJoint {
  enum class Type { kRotation, kTranslation };
  std::string name;
  int parent = -1;                                            // joint index, -1 for the root
  Eigen::Isometry3d offset = Eigen::Isometry3d::Identity();   // parent frame -> this joint at theta = 0
  Type type = Type::kRotation;
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();            // in this joint's frame
  int dof = 0;                                                // theta index driving it
};

struct HandSphere {
  int joint = 0;                                  // frame it moves with
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  // in that frame (m)
  double radius = 0.0;                            // m
};

// A pill (two spheres, third = -1) or a wedge (three spheres): the convex hull of its spheres.
struct HandBlock {
  std::array<int, 3> spheres = {-1, -1, -1};
  bool isWedge() const { return spheres[2] >= 0; }
};

struct HandPoseLimits {
  HandPose lower;
  HandPose upper;
  HandPose clamp(const HandPose& theta) const { return theta.cwiseMax(lower).cwiseMin(upper); }
  bool contains(const HandPose& theta, double tolerance = 1e-9) const;
};

// The sphere positions of a posed hand, and the joint frames that produced them.
struct PosedHand {
  std::vector<Eigen::Isometry3d> joint_frames;  // world from joint
  std::vector<Eigen::Vector3d> centres;         // world sphere centres
};

struct HandSurfaceQuery {
  double signed_distance = 0.0;  // < 0 inside the hand
  Eigen::Vector3d closest_point = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  // outward at the closest point
  int block = -1;
};

// The unit normal n of the plane tangent to three spheres on the side `side` (+1/-1 along the
// normal of the centres' plane): n . (c_i - c_0) = r_0 - r_i. False when none exists (degenerate).
bool wedgeTangentNormal(const Eigen::Vector3d c[3], const double r[3], double side, Eigen::Vector3d* normal);

// The wrist (root) transform theta[0..5] encodes: translation, then rotations about x, y, z.
Eigen::Isometry3d wristFromTheta(const HandPose& theta);
// Writes a wrist transform into theta[0..5], the Euler solution nearest `previous` (unwrapped).
void setWristInTheta(HandPose& theta, const Eigen::Isometry3d& wrist, const HandPose& previous);

class HandModel {
 public:
  // The project's own right hand, parametric in hand length (wrist to middle fingertip) and palm
  // width (across the index-to-pinky knuckles), both in metres.
  static HandModel makeDefaultRightHand(double hand_length_m = 0.18, double palm_width_m = 0.085);

  const std::vector<HandJoint>& joints() const { return joints_; }
  const std::vector<HandSphere>& spheres() const { return spheres_; }
  const std::vector<HandBlock>& blocks() const { return blocks_; }
  const HandPoseLimits& limits() const { return limits_; }
  double handLengthM() const { return hand_length_m_; }
  double palmWidthM() const { return palm_width_m_; }
  // Sphere index of fingertip f (0 thumb .. 4 pinky) and the joint its distal bone moves with.
  int fingertipSphere(int finger) const { return fingertip_spheres_[finger]; }
  int fingertipJoint(int finger) const { return spheres_[fingertip_spheres_[finger]].joint; }
  // The joint whose frame is the forearm's: the last one the wrist DOFs 0-5 drive (before the
  // wrist's abduction and flexion). Its +y points along the forearm towards the fingers.
  int forearmJoint() const;
  // The forearm near the wrist as a capsule of this radius along forearmJoint's -y (the tracker's
  // arm term; the sphere-mesh itself ends at the wrist). hand.json's optional "forearm_radius_m",
  // else 0.3 of the palm width (a wrist of 16-17 cm girth on a palm of 8.5 cm).
  double forearmRadiusM() const { return forearm_radius_m_ > 0.0 ? forearm_radius_m_ : 0.3 * palm_width_m_; }
  void setForearmRadiusM(double radius_m) { forearm_radius_m_ = radius_m; }

  // The same hand scaled (hand calibration, tracking/hand_calibration.h): every joint offset and
  // sphere centre by length_scale along its frame's y (along the fingers) and by width_scale across
  // (x) and through (z), the radii and the forearm by width_scale. Throws InputError outside (0.5, 2).
  HandModel scaled(double length_scale, double width_scale) const;

  // Forward kinematics. Throws InputError naming "theta[i]" when theta holds NaN or infinity.
  PosedHand pose(const HandPose& theta) const;
  // d(point)/d(theta) of a point fixed in joint `joint`'s frame, given at its world position.
  Eigen::Matrix<double, 3, kHandDofCount> pointJacobian(const PosedHand& posed, int joint,
                                                        const Eigen::Vector3d& world_point) const;

  // Signed distance, closest point and normal of the hand surface (union of blocks) at `point`.
  HandSurfaceQuery querySurface(const PosedHand& posed, const Eigen::Vector3d& point) const;
  // Signed distance from a point to one block's surface (exact for pills, see .cpp for wedges).
  double blockSignedDistance(const PosedHand& posed, int block, const Eigen::Vector3d& point,
                             Eigen::Vector3d* closest = nullptr) const;

  // `count` points spread evenly (Fibonacci) over fingertip f's sphere, in world coordinates.
  std::vector<Eigen::Vector3d> sampleFingertipSurface(const PosedHand& posed, int finger,
                                                      int count) const;
  // A natural open pose facing the camera, about 0.45 m away.
  HandPose restPose() const;

  // JSON: joints, spheres, blocks, limits, the two size parameters. fromJson validates indices.
  nlohmann::json toJson() const;
  static HandModel fromJson(const nlohmann::json& json, const std::string& source);
  void save(const std::filesystem::path& path) const;
  static HandModel load(const std::filesystem::path& path);

 private:
  void validate(const std::string& source) const;

  std::vector<HandJoint> joints_;
  std::vector<HandSphere> spheres_;
  std::vector<HandBlock> blocks_;
  HandPoseLimits limits_;
  std::array<int, kFingerCount> fingertip_spheres_{};
  double hand_length_m_ = 0.0;
  double palm_width_m_ = 0.0;
  double forearm_radius_m_ = 0.0;  // 0: the default of forearmRadiusM()
};

}  // namespace hoi
