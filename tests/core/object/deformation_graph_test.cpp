// object/deformation_graph.h: the embedded deformation graph of the object's motion field and its
// Gauss-Newton solve against a frame's object points.
#include <gtest/gtest.h>

#include <cmath>

#include "base/error.h"
#include "base/state_stream.h"
#include "object/deformation_graph.h"

namespace hoi {
namespace {

// A plate 8 x 4 cm in the canonical x-y plane facing -z (the camera), points 2 mm apart.
void plate(std::vector<Eigen::Vector3d>* points, std::vector<Eigen::Vector3d>* normals, double step_m = 0.002) {
  for (double x = -0.04; x <= 0.04 + 1e-9; x += step_m)
    for (double y = -0.02; y <= 0.02 + 1e-9; y += step_m) {
      points->push_back({x, y, 0.0});
      normals->push_back({0.0, 0.0, -1.0});
    }
}

// The plate bent towards the camera: z = -k x^2 (k = 8 /m: 12.8 mm at the ends).
Eigen::Vector3d bent(const Eigen::Vector3d& p, double k = 8.0) { return {p.x(), p.y(), -k * p.x() * p.x()}; }

// The object 40 cm in front of the camera.
Eigen::Isometry3d inFront() {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = Eigen::Vector3d(0.0, 0.0, 0.4);
  return pose;
}

NonRigidInput inputFor(const std::vector<Eigen::Vector3d>& points, const std::vector<Eigen::Vector3d>& normals,
                       const std::vector<Eigen::Vector3d>& live_canonical) {
  NonRigidInput input;
  input.model_points = points;
  input.model_normals = normals;
  input.camera_from_object = inFront();
  for (const Eigen::Vector3d& p : live_canonical) input.live_points.push_back((inFront() * p).cast<float>());
  return input;
}

TEST(DeformationGraph, NodesCoverTheSurfaceAtTheirSpacingAndBlendToOneOnIt) {
  std::vector<Eigen::Vector3d> points, normals;
  plate(&points, &normals);
  NonRigidOptions options;
  const DeformationGraph graph(points, options);
  // 8 x 4 cm at 12 mm: some 7 x 4 nodes, none nearer each other than the spacing.
  EXPECT_GE(graph.nodeCount(), 20);
  EXPECT_LE(graph.nodeCount(), 60);
  for (const DeformationNode& a : graph.nodes())
    for (const DeformationNode& b : graph.nodes())
      if (&a != &b) {
        EXPECT_GE((a.position - b.position).norm(), options.node_spacing_m - 1e-12);
      }
  for (const Eigen::Vector3d& p : points) {
    const NodeBlend b = graph.blend(p);
    ASSERT_GT(b.count, 0);
    EXPECT_LE(b.count, options.node_neighbours);
    double sum = 0.0;
    for (int i = 0; i < b.count; ++i) sum += b.weight[i];
    EXPECT_NEAR(sum, 1.0, 1e-12);
  }
  // Far from the graph no node blends, and the warp is the identity.
  EXPECT_EQ(graph.blend(Eigen::Vector3d(0.0, 0.0, 0.2)).count, 0);
}

TEST(DeformationGraph, ATranslationOfEveryNodeMovesTheSurfaceByItAndFadesAwayFromIt) {
  std::vector<Eigen::Vector3d> points, normals;
  plate(&points, &normals);
  DeformationGraph graph(points, NonRigidOptions{});
  for (DeformationNode& g : graph.mutableNodes()) g.translation = Eigen::Vector3d(0.0, 0.0, 0.003);
  for (const Eigen::Vector3d& p : points) EXPECT_NEAR((graph.warp(p) - p - Eigen::Vector3d(0, 0, 0.003)).norm(), 0.0, 1e-12);
  // 2.5 spacings off the plate the deformation has faded out completely; 1.5 spacings off, partly.
  const Eigen::Vector3d far(0.0, 0.0, 0.03), near(0.0, 0.0, 0.018);
  EXPECT_EQ(graph.warp(far), far);
  const double moved = (graph.warp(near) - near).z();
  EXPECT_GT(moved, 0.0);
  EXPECT_LT(moved, 0.003);
}

// The mean and the largest distance (along z, m) of the warped plate to the bent one.
std::pair<double, double> distanceToBent(const DeformationGraph& graph, const std::vector<Eigen::Vector3d>& points) {
  double worst = 0.0, sum = 0.0;
  for (const Eigen::Vector3d& p : points) {
    const Eigen::Vector3d w = graph.warp(p);
    const double e = std::abs(w.z() - bent(w).z());
    worst = std::max(worst, e);
    sum += e;
  }
  return {sum / points.size(), worst};
}

TEST(DeformationGraph, TheSolveFollowsABentPlate) {
  std::vector<Eigen::Vector3d> points, normals;
  plate(&points, &normals);
  std::vector<Eigen::Vector3d> live;
  std::vector<Eigen::Vector3d> dense, dense_normals;
  plate(&dense, &dense_normals, 0.001);
  for (const Eigen::Vector3d& p : dense) live.push_back(bent(p));
  const NonRigidInput input = inputFor(points, normals, live);
  const auto [mean_before, worst_before] = distanceToBent(DeformationGraph(points, NonRigidOptions{}), points);
  EXPECT_GT(mean_before, 0.004);
  EXPECT_GT(worst_before, 0.012);
  // Without E_rest the bend is taken up whole, frame after frame (each starts from the last one's D).
  NonRigidOptions free;
  free.max_iterations = 10;
  free.max_correspondence_m = 0.02;
  free.rest_weight = 0.0;
  DeformationGraph graph(points, free);
  NonRigidResult result;
  for (int frame = 0; frame < 3; ++frame) result = solveDeformation(graph, input, free);
  EXPECT_LT(result.energy_after, result.energy_before + 1e-15);
  const auto [mean_free, worst_free] = distanceToBent(graph, points);
  EXPECT_LT(mean_free, 0.0005);
  EXPECT_LT(worst_free, 0.002);
  EXPECT_GT(result.max_node_displacement_mm, 8.0);
  // With the default E_rest, most of it: the pull towards rest costs the plate's ends a few mm.
  NonRigidOptions held = free;
  held.rest_weight = NonRigidOptions{}.rest_weight;
  DeformationGraph rested(points, held);
  for (int frame = 0; frame < 3; ++frame) solveDeformation(rested, input, held);
  const auto [mean_held, worst_held] = distanceToBent(rested, points);
  EXPECT_LT(mean_held, 0.2 * mean_before);
  EXPECT_LT(worst_held, 0.5 * worst_before);
}

TEST(DeformationGraph, RigidityCarriesWhatNoPointSeesAlongWithWhatTheySee) {
  std::vector<Eigen::Vector3d> points, normals;
  plate(&points, &normals);
  // The live plate is only its half x < 0, moved 4 mm towards the camera; the other half unseen.
  std::vector<Eigen::Vector3d> live;
  for (const Eigen::Vector3d& p : points)
    if (p.x() < 0.0) live.push_back(p - Eigen::Vector3d(0, 0, 0.004));
  NonRigidOptions options;
  options.max_iterations = 10;
  options.rest_weight = 0.0;  // what E_rigid alone does
  DeformationGraph graph(points, options);
  const NonRigidInput input = inputFor(points, normals, live);
  for (int frame = 0; frame < 3; ++frame) solveDeformation(graph, input, options);
  for (const Eigen::Vector3d& p : points) {
    const double dz = graph.warp(p).z() - p.z();
    if (p.x() < -0.01) {
      EXPECT_NEAR(dz, -0.004, 0.0005) << p.transpose();
    } else if (p.x() > 0.01) {  // the unseen half goes with the seen one, as a rigid plate would
      EXPECT_NEAR(dz, -0.004, 0.0015) << p.transpose();
    }
  }
}

TEST(DeformationGraph, DataThatMatchesTheModelLeavesItAlone) {
  std::vector<Eigen::Vector3d> points, normals;
  plate(&points, &normals);
  NonRigidOptions options;
  DeformationGraph graph(points, options);
  const NonRigidResult result = solveDeformation(graph, inputFor(points, normals, points), options);
  EXPECT_GT(result.correspondences, 100);
  EXPECT_LT(result.max_node_displacement_mm, 1e-3);
  EXPECT_LT(result.data_rms_mm, 1e-6);
}

TEST(DeformationGraph, AHandSpherePushesTheSurfaceOutOfItself) {
  std::vector<Eigen::Vector3d> points, normals;
  plate(&points, &normals);
  NonRigidOptions options;
  options.max_iterations = 10;
  options.data_weight = 0.0;
  DeformationGraph graph(points, options);
  NonRigidInput input = inputFor(points, normals, {});
  // A fingertip pressed 4 mm into the plate's centre from the camera's side.
  input.hand_spheres.push_back({inFront() * Eigen::Vector3d(0.0, 0.0, -0.006), 0.01});
  const NonRigidResult before = solveDeformation(graph, input, options);
  EXPECT_GT(before.energy_before, 0.0);
  EXPECT_LT(before.energy_after, 0.2 * before.energy_before);
  double deepest = 0.0;
  for (const Eigen::Vector3d& p : points) {
    const double inside = 0.01 - (inFront() * graph.warp(p) - input.hand_spheres[0].centre_camera).norm();
    deepest = std::max(deepest, inside);
  }
  EXPECT_LT(deepest, 0.0015) << "the deepest sample inside the sphere, m (4 mm before)";
  // It is dented away from the camera (+z), not thrown off.
  EXPECT_GT(graph.warp(Eigen::Vector3d::Zero()).z(), 0.002);
  EXPECT_LT(graph.maxNodeDisplacementM(), 0.01);
}

TEST(DeformationGraph, ItsRigidPartGoesToTheRigidMotionAndTheFieldStaysTheSame) {
  std::vector<Eigen::Vector3d> points, normals;
  plate(&points, &normals);
  DeformationGraph graph(points, NonRigidOptions{});
  // A turn of 0.1 rad about y and a 5 mm shift, with the plate's middle dented 2 mm on top.
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitY()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(0.005, 0.0, 0.0);
  for (DeformationNode& g : graph.mutableNodes()) {
    const double dent = 0.002 * std::exp(-g.position.squaredNorm() / (2 * 0.015 * 0.015));
    g.rotation = T.linear();
    g.translation = T * (g.position + Eigen::Vector3d(0, 0, dent)) - g.position;
  }
  std::vector<Eigen::Vector3d> before;
  for (const Eigen::Vector3d& p : points) before.push_back(graph.warp(p));
  const Eigen::Isometry3d found = graph.removeRigidPart();
  EXPECT_LT((found.linear() - T.linear()).norm(), 0.01);
  EXPECT_LT((found.translation() - T.translation()).norm(), 0.001);
  // T D is the field it was; D itself is the dent (some 2 mm at most) and no longer the turn.
  double worst = 0.0;
  for (size_t i = 0; i < points.size(); ++i) worst = std::max(worst, (found * graph.warp(points[i]) - before[i]).norm());
  EXPECT_LT(worst, 1e-9);
  EXPECT_LT(graph.maxNodeDisplacementM(), 0.0025);
}

TEST(DeformationGraph, TheMotionSinceAnEarlierStateIsHowTheSurfaceMoved) {
  std::vector<Eigen::Vector3d> points, normals;
  plate(&points, &normals);
  DeformationGraph graph(points, NonRigidOptions{});
  for (DeformationNode& g : graph.mutableNodes()) g.translation = Eigen::Vector3d(0.0, 0.0, 0.002);
  const std::vector<DeformationNode> before = graph.nodes();
  for (DeformationNode& g : graph.mutableNodes()) g.translation = Eigen::Vector3d(0.001, 0.0, 0.005);
  const Eigen::Vector3d y(0.01, 0.005, 0.002);
  EXPECT_LT((graph.motionSince(before, y) - Eigen::Vector3d(0.001, 0.0, 0.003)).norm(), 1e-12);
  EXPECT_EQ(graph.motionSince(graph.nodes(), y), Eigen::Vector3d::Zero());
}

TEST(DeformationGraph, ExtendAddsNodesOnlyWhereTheModelGrew) {
  std::vector<Eigen::Vector3d> points, normals;
  plate(&points, &normals);
  DeformationGraph graph(points, NonRigidOptions{});
  const int before = graph.nodeCount();
  EXPECT_EQ(graph.extend(points), 0);
  std::vector<Eigen::Vector3d> grown = points;
  for (const Eigen::Vector3d& p : points) grown.push_back(p + Eigen::Vector3d(0.1, 0.0, 0.0));
  EXPECT_EQ(graph.extend(grown), before);
}

TEST(DeformationGraph, NodesAddedBesideTheGraphContinueItsDeformation) {
  std::vector<Eigen::Vector3d> points, normals;
  plate(&points, &normals);
  DeformationGraph graph(points, NonRigidOptions{});
  const Eigen::Matrix3d turn = Eigen::AngleAxisd(0.05, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  for (DeformationNode& g : graph.mutableNodes()) g.rotation = turn, g.translation = Eigen::Vector3d(0.0, 0.0, 0.002);
  const int before = graph.nodeCount();
  // The plate grows 1.5 cm along +x: the new nodes lie within the old ones' reach.
  std::vector<Eigen::Vector3d> grown = points;
  for (double y = -0.02; y <= 0.02 + 1e-9; y += 0.002) grown.push_back({0.055, y, 0.0});
  ASSERT_GT(graph.extend(grown), 0);
  for (int j = before; j < graph.nodeCount(); ++j) {
    const DeformationNode& g = graph.nodes()[j];
    EXPECT_LT((g.rotation - turn).norm(), 1e-12) << "node " << j;
    EXPECT_GT(g.translation.z(), 0.0) << "node " << j;
    EXPECT_LE(g.translation.z(), 0.002 + 1e-12) << "node " << j;
  }
}

TEST(DeformationGraph, StateRoundTripsAndCorruptionIsNamed) {
  std::vector<Eigen::Vector3d> points, normals;
  plate(&points, &normals);
  DeformationGraph graph(points, NonRigidOptions{});
  graph.mutableNodes()[3].translation = Eigen::Vector3d(0.001, 0.002, 0.003);
  StateWriter out;
  graph.saveState(out);
  DeformationGraph restored(points, NonRigidOptions{});
  StateReader in(out.bytes(), "test.ckpt");
  restored.restoreState(in);
  EXPECT_TRUE(in.atEnd());
  const Eigen::Vector3d p(0.011, 0.003, 0.0);
  EXPECT_EQ(restored.warp(p), graph.warp(p));

  std::string bytes = out.bytes();
  bytes[bytes.size() / 2] ^= 0x7f;  // inside some node's numbers
  StateReader corrupt(bytes, "test.ckpt");
  DeformationGraph other(points, NonRigidOptions{});
  try {
    other.restoreState(corrupt);
    // A flipped byte in a translation is still a number: that state restores; what it cannot be is
    // a crash or a non-rotation.
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("test.ckpt"), std::string::npos);
  }
}

// A results file carries each frame's graph as a snapshot (nodes and transforms, no edges).
TEST(DeformationGraph, ASnapshotDrawsTheSameFieldAndABadOneIsNamed) {
  std::vector<Eigen::Vector3d> points, normals;
  plate(&points, &normals);
  DeformationGraph graph(points, NonRigidOptions{});
  graph.mutableNodes()[2].translation = Eigen::Vector3d(0.0, 0.0, -0.004);
  graph.mutableNodes()[2].rotation = Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const DeformationSnapshot snapshot = graph.snapshot();
  ASSERT_EQ(snapshot.nodes.size(), graph.nodes().size());
  for (const DeformationNode& g : snapshot.nodes) EXPECT_TRUE(g.neighbours.empty());
  const DeformationGraph again(snapshot, "frame 7");
  for (size_t j = 0; j < graph.nodes().size(); ++j) EXPECT_EQ(again.nodes()[j].neighbours, graph.nodes()[j].neighbours);
  for (size_t i = 0; i < points.size(); i += 17) EXPECT_LT((again.warp(points[i]) - graph.warp(points[i])).norm(), 1e-12);

  DeformationSnapshot bad = snapshot;
  bad.nodes[1].translation.x() = std::nan("");
  try {
    DeformationGraph broken(bad, "frame 7");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("frame 7: nodes[1]"), std::string::npos) << e.what();
  }
  bad = snapshot;
  bad.nodes[0].rotation *= 2.0;  // not a rotation
  EXPECT_THROW(DeformationGraph(bad, "frame 7"), InputError);
  bad = snapshot;
  bad.node_spacing_m = -1.0;
  try {
    DeformationGraph broken(bad, "frame 7");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("node_spacing_m"), std::string::npos) << e.what();
  }
}

TEST(DeformationGraph, OptionsOutOfRangeNameTheirParameter) {
  NonRigidOptions options;
  options.node_spacing_m = 0.0;
  try {
    options.validate();
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("object.node_spacing_m"), std::string::npos) << e.what();
  }
  NonRigidInput input;
  input.model_points.push_back(Eigen::Vector3d::Zero());
  DeformationGraph graph({Eigen::Vector3d::Zero()}, NonRigidOptions{});
  EXPECT_THROW(solveDeformation(graph, input, NonRigidOptions{}), InputError);
}

}  // namespace
}  // namespace hoi
