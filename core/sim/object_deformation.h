#pragma once
// The true deformation of the benchmark's soft objects (docs/benchmarks.md, "Deforming objects"):
// a known analytic field applied to the simulated object's rendered mesh, frame by frame. MuJoCo
// moves the object as a rigid body; the field changes only what the camera sees and what
// object_surface_mm scores, never where the simulated fingers touch: it is zero where the grasp
// holds the object and on the table, and sets in as the object is lifted.
//
// - bend: a tall foam bar held near its top whose lower part swings as it is carried: beyond a
//   hinge below the grasp it turns about a line across the bar, by up to `amplitude` rad, to and
//   fro with period wobble_period_s, towards the bar's width (its second-longest extent).
// - dent: a soft bottle held by its neck whose body is pressed in on the side that faced the
//   camera at the first frame: a Gaussian dent of `width_m` that deepens to `amplitude` m.
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "geometry/triangle_mesh.h"

namespace hoi {

struct SimulatedInteraction;

struct ObjectDeformationSpec {
  enum class Kind { kNone, kBend, kDent };
  Kind kind = Kind::kNone;
  double amplitude = 0.0;        // bend: the free ends' largest angle (rad); dent: its largest depth (m)
  double width_m = 0.015;        // bend: the length over which a bend sets in; dent: the Gaussian's sigma
  double wobble_period_s = 1.2;  // bend: the period of the swing
  double lift_ramp_m = 0.03;     // the field grows from nothing to its full size over this lift
  bool active() const { return kind != Kind::kNone; }
};
// "none", "bend", "dent" (the split's listing).
const char* objectDeformationKindName(ObjectDeformationSpec::Kind kind);

// The field of one simulated sequence: where each point of the object's canonical frame is in the
// frame's deformed object, also canonical (the object pose of the frame then places it).
class ObjectDeformationField {
 public:
  // `camera_in_world`: the depth camera's position (the dent faces it at the first frame).
  ObjectDeformationField(const ObjectDeformationSpec& spec, const SimulatedInteraction& sim,
                         const Eigen::Vector3d& camera_in_world);
  bool active() const { return spec_.active(); }
  // The canonical point x displaced by frame `frame`'s field (x itself for a frame out of range).
  Eigen::Vector3d apply(const Eigen::Vector3d& x, int frame) const;
  // Every vertex of `rest` displaced (the faces kept): the rest mesh should be fine enough for the
  // field (subdivideToEdgeLength).
  TriangleMesh deformedMesh(const TriangleMesh& rest, int frame) const;
  // How much of the field the frame has (0 on the table, 1 lifted by lift_ramp_m or more).
  double strength(int frame) const;

 private:
  ObjectDeformationSpec spec_;
  Eigen::Vector3d grasp_centre_ = Eigen::Vector3d::Zero();  // canonical: the mean fingertip contact
  Eigen::Vector3d long_axis_ = Eigen::Vector3d::UnitX();    // the longest extent, towards the free part
  Eigen::Vector3d swing_direction_ = Eigen::Vector3d::UnitY();  // bend: the second-longest extent
  double bend_start_m_ = 0.0;                                // bend: the hinge's distance from the grasp
  Eigen::Vector3d dent_centre_ = Eigen::Vector3d::Zero(), dent_direction_ = Eigen::Vector3d::Zero();
  std::vector<double> strength_;  // per frame
  std::vector<double> swing_;     // per frame, the swing's share of its amplitude (-1..1)
};

// The rest mesh a deforming object is rendered and scored with: the simulated object's mesh with no
// edge longer than 4 mm, so that the field bends it smoothly.
TriangleMesh deformableRestMesh(const TriangleMesh& simulated_mesh);

}  // namespace hoi
