#include "sim/skinned_hand.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "base/error.h"
#include "sim/object_primitives.h"

namespace hoi {
namespace {

// Signed distance of a point to the union of the simulated hand's geoms at `posed`.
double distanceToGeoms(const std::vector<SimHandGeom>& geoms, const PosedHand& posed, const Eigen::Vector3d& p) {
  double d = 1e9;
  for (const SimHandGeom& g : geoms) {
    ShapePrimitive shape = g.shape;
    shape.pose = posed.joint_frames[g.joint] * shape.pose;
    d = std::min(d, primitiveSignedDistance(shape, p));
  }
  return d;
}

HandPose aGrasp(const HandModel& hand) {
  HandPose theta = hand.restPose();
  for (int f = 0; f < kFingerCount; ++f)
    for (int k = 1; k <= 3; ++k) theta[fingerDofBase(f) + k] = std::min(0.7, hand.limits().upper[fingerDofBase(f) + k]);
  theta[7] = 0.3;  // wrist flexion
  return theta;
}

TEST(SkinnedHand, AtRestTheSkinIsItsRestMeshAndEveryVertexIsFullyWeighted) {
  const HandModel hand = HandModel::makeDefaultRightHand();
  const auto geoms = buildSimHandGeoms(hand, 1.0);
  const SkinnedHand skin = buildSkinnedHand(hand, geoms);
  ASSERT_GT(skin.rest_mesh.vertices.size(), 2000u);
  ASSERT_EQ(skin.weights.size(), skin.rest_mesh.vertices.size());
  ASSERT_EQ(skin.parts.size(), skin.rest_mesh.vertices.size());
  for (const auto& w : skin.weights) {
    double sum = 0.0;
    for (const auto& [joint, weight] : w) {
      EXPECT_GT(weight, 0.0);
      sum += weight;
    }
    ASSERT_NEAR(sum, 1.0, 1e-9);
  }
  const TriangleMesh at_rest = skin.posed(hand.pose(HandPose::Zero()));
  for (size_t v = 0; v < at_rest.vertices.size(); ++v)
    ASSERT_LT((at_rest.vertices[v] - skin.rest_mesh.vertices[v]).norm(), 1e-9);
  EXPECT_NO_THROW(at_rest.validate("skin"));
}

TEST(SkinnedHand, TheSkinFollowsTheSimulatedGeomsWhenTheFingersBend) {
  // The contacts happen on the simulated capsules and the palm's box: the hand's skin (the forearm
  // aside, which is drawn only) must not stand off them, and most of it lies on them, within the
  // skin's own shape (flattened cross-sections, a rounded palm, blended knuckles), in a grasp as at rest.
  const HandModel hand = HandModel::makeDefaultRightHand(0.17, 0.08);
  const auto geoms = buildSimHandGeoms(hand, 1.1);
  std::vector<SimHandGeom> colliding;
  for (const SimHandGeom& g : geoms)
    if (g.collides) colliding.push_back(g);
  const SkinnedHand skin = buildSkinnedHand(hand, geoms);
  for (const HandPose& theta : {hand.restPose(), aGrasp(hand)}) {
    const PosedHand posed = hand.pose(theta);
    const TriangleMesh mesh = skin.posed(posed);
    int hand_vertices = 0, on = 0;
    double farthest_outside = 0.0;
    for (size_t v = 0; v < mesh.vertices.size(); ++v) {
      if (skin.parts[v] == SkinnedHand::Part::kForearm) continue;
      ++hand_vertices;
      const double d = distanceToGeoms(colliding, posed, mesh.vertices[v]);
      on += std::abs(d) < 0.001;
      farthest_outside = std::max(farthest_outside, d);
    }
    EXPECT_GT(on, 0.6 * hand_vertices);
    EXPECT_LT(farthest_outside, 0.003);
  }
}

TEST(SkinnedHand, TheFingertipEndsWhereTheClickedTipIs) {
  const HandModel hand = HandModel::makeDefaultRightHand();
  const auto geoms = buildSimHandGeoms(hand, 1.0);
  const SkinnedHand skin = buildSkinnedHand(hand, geoms);
  const PosedHand posed = hand.pose(aGrasp(hand));
  const TriangleMesh mesh = skin.posed(posed);
  for (const SimHandGeom& g : geoms) {
    if (g.finger < 0) continue;
    const Eigen::Vector3d tip =
        posed.joint_frames[g.joint] * (g.shape.pose * Eigen::Vector3d(0, 0, g.shape.size_m.y() + g.shape.size_m.x()));
    double nearest = 1e9;
    for (const Eigen::Vector3d& v : mesh.vertices) nearest = std::min(nearest, (v - tip).norm());
    EXPECT_LT(nearest, 0.0015) << "finger " << g.finger;
  }
}

TEST(SkinnedHand, BadOptionsNameTheirField) {
  SkinnedHandOptions options;
  options.finger_flatness = 0.7;
  try {
    options.validate();
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("skin.finger_flatness"), std::string::npos);
  }
}

}  // namespace
}  // namespace hoi
