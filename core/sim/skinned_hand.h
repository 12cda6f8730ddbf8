#pragma once
// The rendered hand of the independent benchmark (docs/benchmarks.md): a skinned triangle mesh
// driven by the simulated hand's joint angles, so that what the camera sees is neither the
// tracker's sphere-mesh nor the simulator's capsules.
//
// - Skin: one continuous tube per finger from a rounded cap inside the palm to a rounded tip, with
//   an elliptical cross-section (wider across the finger than from nail to pad), a rounded-box palm,
//   a thenar bulge and a tapering, flattened forearm, built around the simulated hand's geoms
//   (sim/interaction_simulation.h) at theta = 0, so that the simulated contacts happen on it.
// - Skinning: linear blend skinning over the hand's joint frames, v' = sum_j w_j T_j(theta)
//   T_j(0)^-1 v, with the weights blended across each joint over about a radius, so that knuckles
//   bend smoothly and thin a little on the inside of a bend as real skinned meshes do.
#include <Eigen/Geometry>
#include <cstdint>
#include <utility>
#include <vector>

#include "hand/hand_model.h"
#include "geometry/triangle_mesh.h"
#include "sim/interaction_simulation.h"

namespace hoi {

struct SkinnedHandOptions {
  // Cross-section of fingers and forearm: semi-axes r (1 + flatness) across, r (1 - flatness)
  // from the back of the hand to the palm.
  double finger_flatness = 0.12;
  double forearm_flatness = 0.15;
  double forearm_taper = 0.25;    // the forearm's radius grows by this share towards the elbow
  double joint_blend_radii = 1.0;  // the skinning weights blend over this many radii either side of a joint
  int ring_segments = 16;          // vertices around a finger
  double ring_spacing_m = 0.0025;  // between rings along a finger
  void validate() const;           // throws InputError naming the field
};

struct SkinnedHand {
  enum class Part : uint8_t { kFinger, kPalm, kThenar, kForearm };
  TriangleMesh rest_mesh;  // at theta = 0, in the frame of the hand's chain at theta = 0
  std::vector<std::vector<std::pair<int, double>>> weights;  // per vertex: (joint, weight), sum 1
  std::vector<Part> parts;                                    // per vertex
  std::vector<Eigen::Isometry3d> rest_joint_frames;           // HandModel::pose(0).joint_frames
  // The skin at `posed` (HandModel::pose of the chain the skin was built on).
  TriangleMesh posed(const PosedHand& posed) const;
};

// Builds the skin around `geoms` (buildSimHandGeoms on `hand`): fingers from their capsules, the
// palm from its box, the thenar from its sphere, the forearm from the drawn-only capsule.
SkinnedHand buildSkinnedHand(const HandModel& hand, const std::vector<SimHandGeom>& geoms,
                             const SkinnedHandOptions& options = {});

}  // namespace hoi
