#include "sim/benchmark_evaluation.h"

#include <gtest/gtest.h>

#include <cmath>

#include "synth/sr300_cameras.h"

namespace hoi {
namespace {

// Three frames whose every figure is known by hand: each tip 5 px and 3 mm off, two held frames,
// contacts and forces set one by one.
TEST(BenchmarkEvaluation, FiguresOfAHandComputedExample) {
  const HandModel hand = HandModel::makeDefaultRightHand();
  const RgbdCameraRig cameras = sr300CameraRig();
  SimulatedInteraction sim;
  sim.spec.name = "example";
  sim.spec.object = makeSimObject("box", 1.0, 0.2, 0.7);
  sim.object = makePrimitiveUnionShape(sim.spec.object.primitives, "box");
  sim.mass.mass_kg = 0.2;
  const Eigen::Isometry3d object_pose(Eigen::Translation3d(0.3, 0.05, 0.6));  // away from the hand

  const HandPose theta = hand.restPose();
  const auto clicked = clickedTipsOfSphereMesh(hand, theta);
  GroundTruth truth;
  truth.sequence = "example";
  std::vector<FrameResult> run;
  for (int i = 0; i < 3; ++i) {
    GroundTruthFrame gt;
    gt.index = i;
    gt.object_pose = object_pose.matrix();
    gt.held = i > 0;
    FrameResult r;
    r.index = i;
    r.theta = theta;
    for (int f = 0; f < kFingerCount; ++f) {
      gt.tips_m[f] = clicked[f] + Eigen::Vector3d(0.003, 0, 0);
      gt.tips_px[f] = cameras.projectToColor(clicked[f]) + Eigen::Vector2d(3, 4);
      gt.tips_visible[f] = f < 2;
    }
    if (i == 1) {
      for (int f : {0, 1, 2}) gt.contacts[f].in_contact = true;
      gt.contacts[0].force = Eigen::Vector3d(0, 0, 1.0);
      r.tips[0].in_contact = r.tips[1].in_contact = true;
      r.tips[0].optimized.force = Eigen::Vector3d(0, 0, 0.5);
    }
    if (i == 2) {
      gt.contacts[0].in_contact = true;
      r.tips[0].in_contact = true;
    }
    truth.frames.push_back(gt);
    run.push_back(r);
  }
  BenchmarkEvaluationOptions options;
  options.sample_every_frames = 1000;  // frame 0 only, which is not held: no MuJoCo run
  const BenchmarkMetrics m = evaluateBenchmarkRun(run, truth, sim, Eigen::Isometry3d::Identity(), hand, cameras, options);
  EXPECT_EQ(m.frames, 3);
  EXPECT_EQ(m.held_frames, 2);
  EXPECT_NEAR(m.tip_px, 5.0, 1e-9);
  EXPECT_NEAR(m.tip_px_visible, 5.0, 1e-9);
  EXPECT_NEAR(m.tip_px_hidden, 5.0, 1e-9);
  EXPECT_NEAR(m.tip_mm, 3.0, 1e-9);
  EXPECT_EQ(m.tips_visible, 6);
  EXPECT_EQ(m.tips_hidden, 9);
  EXPECT_NEAR(m.pck_auc, 46.0 / 51.0, 1e-12);  // every tip within tau from tau = 5 on
  EXPECT_NEAR(m.implausible_paper, 0.5, 1e-12);  // frame 2 has one contact
  EXPECT_NEAR(m.implausible_true, 1.0, 1e-12);   // the hand is far from the true contacts
  EXPECT_NEAR(m.contact_precision, 1.0, 1e-12);  // 3 true positives, no false one
  EXPECT_NEAR(m.contact_recall, 0.75, 1e-12);    // the middle finger of frame 1 is missed
  EXPECT_NEAR(m.contact_f1, 6.0 / 7.0, 1e-12);
  EXPECT_NEAR(m.force_error_n, 0.5 / 10.0, 1e-12);  // one tip 0.5 N off among 2 x 5 held tip-frames
  EXPECT_NEAR(m.penetration_true_mm, 0.0, 1e-12);
  EXPECT_NEAR(m.intersection_cm3, 0.0, 1e-12);
  EXPECT_FALSE(std::isfinite(m.sim_displacement_mm));  // no held frame sampled
  EXPECT_EQ(m.replay_windows, 0);

  // The split's mean weighs each sequence the same and skips the undefined.
  BenchmarkMetrics other = m;
  other.tip_px = 15.0;
  other.sim_displacement_mm = 4.0;
  const BenchmarkMetrics mean = averageBenchmarkMetrics({m, other});
  EXPECT_NEAR(mean.tip_px, 10.0, 1e-9);
  EXPECT_NEAR(mean.sim_displacement_mm, 4.0, 1e-12);
  EXPECT_EQ(mean.frames, 6);
}

TEST(BenchmarkEvaluation, TheClickedTipIsTheFingertipSpheresFarEnd) {
  const HandModel hand = HandModel::makeDefaultRightHand();
  const HandPose theta = hand.restPose();
  const PosedHand posed = hand.pose(theta);
  const auto clicked = clickedTipsOfSphereMesh(hand, theta);
  for (int f = 0; f < kFingerCount; ++f) {
    const int s = hand.fingertipSphere(f);
    EXPECT_NEAR((clicked[f] - posed.centres[s]).norm(), hand.spheres()[s].radius, 1e-12);
    // Farther along the finger than the sphere's centre: from the distal joint, by the radius.
    const Eigen::Vector3d joint = posed.joint_frames[hand.fingertipJoint(f)].translation();
    EXPECT_NEAR((clicked[f] - joint).norm() - (posed.centres[s] - joint).norm(), hand.spheres()[s].radius, 1e-9);
  }
}

// object_surface_mm's distance: the true live surface is the rest mesh through the sequence's field.
TEST(BenchmarkEvaluation, TheTrueLiveSurfaceIsTheDeformedOne) {
  BenchmarkSequenceSpec spec;
  spec.name = "bent";
  spec.camera = "third-person";
  spec.deformation.kind = ObjectDeformationSpec::Kind::kBend;
  spec.deformation.amplitude = 0.3;
  SimulatedInteraction sim;
  sim.spec.fps = 30.0;
  sim.spec.object = makeSimObject("bar", 1.0, 0.1, 0.5);
  sim.object = makePrimitiveUnionShape(sim.spec.object.primitives, "bar");
  for (int k = 0; k < 6; ++k) {
    SimulatedFrame f;
    f.index = k;
    f.object_pose = Eigen::Isometry3d(Eigen::Translation3d(0.0, 0.07 - 0.01 * k, 0.5));
    f.tip_touching[0] = f.tip_touching[1] = true;
    f.tip_contact_point_m[0] = f.object_pose * Eigen::Vector3d(0.0, -0.054, -0.02);
    f.tip_contact_point_m[1] = f.object_pose * Eigen::Vector3d(0.0, -0.054, 0.02);
    sim.frames.push_back(f);
  }
  const Eigen::Isometry3d world_from_camera = Eigen::Isometry3d::Identity();
  const TrueObjectSurface surface(spec, sim, world_from_camera);
  const TriangleMesh rest = deformableRestMesh(sim.object->mesh());
  const ObjectDeformationField field = benchmarkDeformation(spec, sim);
  const int k = 5;
  const auto posed = [&](const TriangleMesh& m) { return TrueObjectSurface::livePoints(m, {}, sim.frames[k].object_pose); };
  EXPECT_LT(surface.meanDistanceM(k, posed(field.deformedMesh(rest, k))), 1e-6);
  const double rigid = surface.meanDistanceM(k, posed(rest));
  EXPECT_GT(rigid, 0.002) << "a rigid model misses the swinging part";
  // On the table the rest surface is the true one; without points or frame there is no figure.
  EXPECT_LT(surface.meanDistanceM(0, TrueObjectSurface::livePoints(rest, {}, sim.frames[0].object_pose)), 1e-6);
  EXPECT_TRUE(std::isnan(surface.meanDistanceM(k, {})));
  EXPECT_TRUE(std::isnan(surface.meanDistanceM(99, posed(rest))));
  // livePoints keeps the seen vertices only, at most `count` of them.
  std::vector<bool> seen(rest.vertices.size(), false);
  seen[3] = seen[7] = true;
  const auto kept = TrueObjectSurface::livePoints(rest, seen, Eigen::Isometry3d::Identity());
  ASSERT_EQ(kept.size(), 2u);
  EXPECT_EQ(kept[1], rest.vertices[7]);
  EXPECT_LE(TrueObjectSurface::livePoints(rest, {}, Eigen::Isometry3d::Identity(), 100).size(), 200u);
}

}  // namespace
}  // namespace hoi
