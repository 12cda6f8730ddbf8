#include "sim/interaction_simulation.h"

#include <gtest/gtest.h>

#include "base/error.h"
#include "physics/contact_wrench.h"

namespace hoi {
namespace {

InteractionSpec pinchLift() {
  InteractionSpec spec;
  spec.name = "pinch-box";
  spec.object = makeSimObject("box", 1.0, 0.2, 0.8);
  spec.task = "pick-place";
  spec.frames = 120;
  spec.turn_rad = 0.0;
  return spec;
}

const SimulatedInteraction& simulatedPinch() {
  static const SimulatedInteraction sim = simulateInteraction(pinchLift());
  return sim;
}

TEST(InteractionSimulation, APinchLiftsTheBoxAndItsTipForcesBalanceGravity) {
  const SimulatedInteraction& sim = simulatedPinch();
  ASSERT_EQ(sim.frames.size(), 120u);
  EXPECT_EQ(sim.simulator.rfind("mujoco ", 0), 0u);
  const double rest_y = sim.frames.front().object_pose.translation().y();
  double highest = 0.0;
  int held = 0, balanced = 0;
  for (const SimulatedFrame& frame : sim.frames) {
    highest = std::max(highest, rest_y - frame.object_pose.translation().y());
    // Held over the whole interval the forces are averaged on (the table pushed on none of it).
    if (!frame.held || frame.support_force_n.norm() > 0.0) continue;
    ++held;
    // Only the fingertips carry it: the net of their forces (the wrench code's Eq. 6 residual
    // with the recorded forces) against m (a - g).
    ContactWrenchProblem problem;
    problem.required_force = sim.mass.mass_kg * (frame.object_linear_acceleration - sim.gravity);
    Eigen::Vector3d net = Eigen::Vector3d::Zero();
    for (int f = 0; f < kFingerCount; ++f) net += frame.tip_force_n[f];
    net += frame.other_hand_force_n;
    const double error = (net - problem.required_force).norm() / problem.required_force.norm();
    if (error < 0.02) ++balanced;
  }
  EXPECT_GT(highest, 0.08) << "the box is carried up";
  EXPECT_GT(held, 40);
  EXPECT_EQ(balanced, held);
}

TEST(InteractionSimulation, FingertipsTouchOnlyWhileTheHandCloses) {
  const SimulatedInteraction& sim = simulatedPinch();
  EXPECT_FALSE(sim.frames.front().tip_touching[0]);
  int thumb = 0, index = 0;
  for (const SimulatedFrame& frame : sim.frames) {
    thumb += frame.tip_touching[0];
    index += frame.tip_touching[1];
  }
  EXPECT_GT(thumb, 40);
  EXPECT_GT(index, 40);
  EXPECT_FALSE(sim.frames.back().held);
}

TEST(InteractionSimulation, ReplayingTheSimulatorsOwnForcesDriftsLessThanAMillimetre) {
  const SimulatedInteraction& sim = simulatedPinch();
  // Ten frames in the middle of the carry.
  std::vector<int> held;
  for (const SimulatedFrame& f : sim.frames)
    if (f.held) held.push_back(f.index);
  ASSERT_GT(held.size(), 30u);
  const int start = held[held.size() / 2 - 5];
  ASSERT_TRUE(sim.frames[start + 10].held);
  std::vector<ReplayInterval> intervals;
  for (int k = 1; k <= 10; ++k) {
    const SimulatedFrame& f = sim.frames[start + k];
    ReplayInterval interval;
    for (int tip = 0; tip < kFingerCount; ++tip) {
      if (f.tip_force_n[tip].norm() == 0.0) continue;
      interval.points_m.push_back(f.tip_contact_point_m[tip]);
      interval.forces_n.push_back(f.tip_force_n[tip]);
    }
    interval.points_m.push_back(f.object_pose * sim.mass.centre_of_mass);
    interval.forces_n.push_back(f.other_hand_force_n + f.support_force_n);
    intervals.push_back(interval);
  }
  const SimulatedFrame& s = sim.frames[start];
  const auto poses = replayObjectForces(sim, s.object_pose, s.object_linear_velocity, s.object_angular_velocity, intervals);
  ASSERT_EQ(poses.size(), 10u);
  const Eigen::Vector3d replayed = poses.back() * sim.mass.centre_of_mass;
  const Eigen::Vector3d truth = sim.frames[start + 10].object_pose * sim.mass.centre_of_mass;
  EXPECT_LT((replayed - truth).norm(), 0.001);
  // Without the hand's forces the box falls: the replay measures something.
  for (auto& interval : intervals) interval.forces_n.assign(interval.forces_n.size(), Eigen::Vector3d::Zero());
  const auto falling = replayObjectForces(sim, s.object_pose, s.object_linear_velocity, s.object_angular_velocity, intervals);
  EXPECT_GT((falling.back() * sim.mass.centre_of_mass - truth).norm(), 0.05);
}

TEST(InteractionSimulation, SimulatedJointsMatchTheHandModelsKinematics) {
  const SimulatedInteraction& sim = simulatedPinch();
  const SimulatedFrame& frame = sim.frames[60];
  const PosedHand posed = sim.hand.pose(frame.theta);
  for (size_t g = 0; g < sim.hand_geoms.size(); ++g) {
    const Eigen::Isometry3d expected = posed.joint_frames[sim.hand_geoms[g].joint] * sim.hand_geoms[g].shape.pose;
    EXPECT_LT((expected.translation() - frame.hand_geom_poses[g].translation()).norm(), 1e-6) << "geom " << g;
  }
}

TEST(InteractionSimulation, BadSpecsAreRefusedByName) {
  InteractionSpec spec = pinchLift();
  spec.object.mass_kg = -1.0;
  EXPECT_THROW(simulateInteraction(spec), InputError);
  spec = pinchLift();
  spec.task = "juggle";
  EXPECT_THROW(simulateInteraction(spec), InputError);
  EXPECT_THROW(makeSimObject("teapot", 1.0, 0.2, 0.5), InputError);
}

}  // namespace
}  // namespace hoi
