// widgets/physics_overlay.h: from a frame's results to what the 3D view draws, without VTK.
#include <gtest/gtest.h>

#include "pipeline/frame_result.h"
#include "widgets/finger_palette.h"
#include "widgets/physics_overlay.h"

namespace hoi {
namespace {

// A frame where the index finger pushes 2 N along +z onto a point of the object, the table holds it
// with one support contact, and the rest of the fingers are far.
FrameResult indexPushFrame() {
  FrameResult r;
  r.index = 7;
  r.physics_active = true;
  r.gravity_direction = Eigen::Vector3d(0, 1, 0);
  r.object_pose.translation() = Eigen::Vector3d(0, 0, 0.5);
  for (TipResult& t : r.tips) t.candidate.distance_m = 0.1;
  TipResult& index = r.tips[1];
  index.candidate.distance_m = 0.004;
  index.candidate.surface_point = Eigen::Vector3d(0.01, 0.0, 0.5);
  index.candidate.push_normal = Eigen::Vector3d(0, 0, 1);
  index.candidate.tip_point = Eigen::Vector3d(0.01, 0.0, 0.496);
  index.final_tip = Eigen::Vector3d(0.01, 0.0, 0.4995);
  index.optimized.force = Eigen::Vector3d(0, 0, 2.0);
  index.optimized.normal_force_n = 2.0;
  index.confidence.confidence = 0.8;
  index.slide.branch = SlideBranch::kPrevented;
  SupportResult support;
  support.contact.point_m = Eigen::Vector3d(0, 0.05, 0.5);
  support.contact.push_normal = Eigen::Vector3d(0, -1, 0);
  support.optimized.force = Eigen::Vector3d(0, -1.0, 0);
  support.optimized.normal_force_n = 1.0;
  r.supports.push_back(support);
  r.residual_force_n = Eigen::Vector3d(0.1, 0, 0);
  return r;
}

PhysicsOverlayInputs inputsWithModel() {
  PhysicsOverlayInputs in;
  in.friction_mu = 0.5;
  in.max_candidate_distance_m = 0.01;
  in.has_object_model = true;
  in.centre_of_mass_object = Eigen::Vector3d(0, 0.02, 0);
  in.object_mass_kg = 0.3;
  in.gravity_m_s2 = 9.8;
  return in;
}

TEST(PhysicsOverlay, OnlyTipsWithinTheCandidateDistanceTakePartAndTheDynamicsFollowThePose) {
  const PhysicsOverlay overlay = physicsOverlayOf(indexPushFrame(), inputsWithModel());
  ASSERT_EQ(overlay.contacts.size(), 5u);
  for (const ContactOverlay& c : overlay.contacts) EXPECT_EQ(c.candidate, c.finger == 1) << c.finger;
  const ContactOverlay& index = overlay.contacts[1];
  EXPECT_TRUE(index.outward_normal.isApprox(Eigen::Vector3d(0, 0, -1)));  // -n_i: the pusher's side
  EXPECT_GT(index.cone_margin, 0.0);                                       // along the normal: inside the cone
  EXPECT_EQ(index.slide_branch, "prevented");
  ASSERT_EQ(overlay.supports.size(), 1u);
  EXPECT_EQ(overlay.supports[0].finger, -1);
  EXPECT_TRUE(overlay.has_dynamics);
  EXPECT_TRUE(overlay.centre_of_mass.isApprox(Eigen::Vector3d(0, 0.02, 0.5)));
  EXPECT_TRUE(overlay.gravity_force_n.isApprox(Eigen::Vector3d(0, 0.3 * 9.8, 0)));  // m_o g along the run's gravity
}

TEST(PhysicsOverlay, NoDynamicsWithoutAModelOrWhenThePhysicsIsOffAndGhostsKeepTheirForces) {
  PhysicsOverlayInputs in = inputsWithModel();
  in.has_object_model = false;
  EXPECT_FALSE(physicsOverlayOf(indexPushFrame(), in).has_dynamics);
  FrameResult off = indexPushFrame();
  off.physics_active = false;
  const PhysicsOverlay idle = physicsOverlayOf(off, inputsWithModel());
  EXPECT_FALSE(idle.has_dynamics);
  for (const ContactOverlay& c : idle.contacts) EXPECT_FALSE(c.candidate);
  const FrameResult earlier = indexPushFrame();
  in.ghosts = {&earlier, nullptr};
  const PhysicsOverlay ghosted = physicsOverlayOf(indexPushFrame(), in);
  ASSERT_EQ(ghosted.ghost_forces.size(), 1u);  // the index finger's; a missing frame gives none
  EXPECT_TRUE(ghosted.ghost_forces[0].second.isApprox(Eigen::Vector3d(0, 0, 2.0)));
}

TEST(PhysicsGeometry, ConesForcesDistancesAndLabelsPerLayer) {
  const PhysicsOverlay overlay = physicsOverlayOf(indexPushFrame(), inputsWithModel());
  PhysicsLayers layers;
  const PhysicsGeometry all = physicsGeometry(overlay, layers, 0.01);
  // Index: 8 cone segments + 1 force + 2 distances; the four far tips: 2 distances each; the
  // support: 8 + 1; dynamics: gravity + residual force (no torque).
  EXPECT_EQ(all.segments.size(), 8u + 1 + 2 + 4 * 2 + 9 + 2);
  ASSERT_EQ(all.labels.size(), 1u);
  EXPECT_EQ(all.labels[0].finger, 1);
  EXPECT_EQ(all.labels[0].text, "prevented F_N 2.00 N  d 4.0 -> 0.0 mm  C 0.80");
  EXPECT_EQ(all.labels[0].rgb, fingerRgb(1));
  // The force arrow ends at p_i and is 0.01 m/N long.
  bool found_force = false;
  for (const ColouredSegment& s : all.segments)
    if (s.to.isApprox(Eigen::Vector3d(0.01, 0.0, 0.5)) && (s.to - s.from).norm() > 0.0199 && (s.to - s.from).norm() < 0.0201)
      found_force = true;
  EXPECT_TRUE(found_force);

  layers.cones = layers.distances = layers.dynamics = layers.labels = false;
  const PhysicsGeometry forces_only = physicsGeometry(overlay, layers, 0.01);
  EXPECT_EQ(forces_only.segments.size(), 2u);  // the index finger's force and the support's
  EXPECT_TRUE(forces_only.labels.empty());
  layers = PhysicsLayers();
  layers.fingers[1] = false;
  const PhysicsGeometry without_index = physicsGeometry(overlay, layers, 0.01);
  EXPECT_TRUE(without_index.labels.empty());
  EXPECT_EQ(without_index.segments.size(), 4u * 2 + 9 + 2);
}

TEST(FingerPalette, OneColourPerFingerWrappingAndTheSameInQtAndVtk) {
  for (int f = 0; f < 5; ++f)
    for (int g = f + 1; g < 5; ++g) EXPECT_NE(fingerColour(f), fingerColour(g));
  EXPECT_EQ(fingerColour(7), fingerColour(2));
  EXPECT_EQ(fingerColour(-1), fingerColour(4));
  const std::array<double, 3> rgb = fingerRgb(3);
  EXPECT_NEAR(fingerColour(3).redF(), rgb[0], 1e-3);
  EXPECT_NEAR(fingerColour(3).blueF(), rgb[2], 1e-3);
}

}  // namespace
}  // namespace hoi
