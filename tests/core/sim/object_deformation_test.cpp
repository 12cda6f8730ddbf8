#include "sim/object_deformation.h"

#include <gtest/gtest.h>

#include <cmath>

#include "sim/interaction_simulation.h"

namespace hoi {
namespace {

using Vec3 = Eigen::Vector3d;

// A carried object without MuJoCo: frame k lifted by k cm, held by two tips at `contacts`
// (canonical), the object unturned, so that canonical directions are the world's.
SimulatedInteraction carried(const std::string& family, const std::vector<Vec3>& contacts) {
  SimulatedInteraction sim;
  sim.spec.fps = 30.0;
  sim.spec.object = makeSimObject(family, 1.0, 0.1, 0.5);
  sim.object = makePrimitiveUnionShape(sim.spec.object.primitives, family);
  for (int k = 0; k < 8; ++k) {
    SimulatedFrame f;
    f.index = k;
    f.object_pose = Eigen::Isometry3d(Eigen::Translation3d(0.0, 0.07 - 0.01 * k, 0.5));  // world +y is down
    for (size_t t = 0; t < contacts.size(); ++t) {
      f.tip_touching[t] = true;
      f.tip_contact_point_m[t] = f.object_pose * contacts[t];
    }
    sim.frames.push_back(f);
  }
  return sim;
}

TEST(ObjectDeformation, ATallBarHeldByItsTopSwingsItsLowerPartOnceLifted) {
  // Upright (its length along the canonical y, -y up), pinched across its depth 21 mm below the top.
  const SimulatedInteraction sim = carried("bar", {Vec3(0.0, -0.054, -0.02), Vec3(0.0, -0.054, 0.02)});
  ObjectDeformationSpec spec;
  spec.kind = ObjectDeformationSpec::Kind::kBend;
  spec.amplitude = 0.3;
  spec.width_m = 0.02;
  const ObjectDeformationField field(spec, sim, Vec3::Zero());
  ASSERT_TRUE(field.active());
  const Vec3 bottom(0.0, 0.075, 0.0), top(0.0, -0.075, 0.0), held(0.02, -0.06, -0.02);
  // On the table nothing bends; lifted by the ramp's 3 cm or more, all of it.
  EXPECT_EQ(field.strength(0), 0.0);
  EXPECT_EQ((field.apply(bottom, 0) - bottom).norm(), 0.0);
  EXPECT_EQ(field.strength(5), 1.0);
  const int k = 5;
  // Where the fingers hold it and above, the bar does not move (the simulated contacts stay true).
  EXPECT_EQ((field.apply(held, k) - held).norm(), 0.0);
  EXPECT_EQ((field.apply(top, k) - top).norm(), 0.0);
  // Beyond the hinge (12 mm below the contacts) the lower part turns towards the bar's width (x).
  const double hinge = -0.054 + 0.012, length = 0.075 - hinge;
  const double angle = 0.3 * std::sin(2.0 * M_PI * k / 30.0 / 1.2);
  const Vec3 moved = field.apply(bottom, k);
  EXPECT_NEAR(moved.x(), length * std::sin(angle), 1e-9);
  EXPECT_NEAR(moved.y(), hinge + length * std::cos(angle), 1e-9);
  EXPECT_NEAR(moved.z(), 0.0, 1e-12);
  EXPECT_GT(moved.x(), 0.02) << "a swing of centimetres";
  // The mesh keeps its faces and its vertices' count.
  const TriangleMesh rest = deformableRestMesh(sim.object->mesh());
  const TriangleMesh bent = field.deformedMesh(rest, k);
  EXPECT_EQ(bent.faces, rest.faces);
  EXPECT_EQ(bent.vertices.size(), rest.vertices.size());
  for (const auto& f : rest.faces)
    for (int c = 0; c < 3; ++c) EXPECT_LE((rest.vertices[f[c]] - rest.vertices[f[(c + 1) % 3]]).norm(), 0.004 + 1e-9);
}

TEST(ObjectDeformation, ABottleHeldByItsTopIsDentedOnTheSideThatFacedTheCamera) {
  // An upright cylinder (its axis the canonical y), held near its top.
  const SimulatedInteraction sim = carried("cylinder", {Vec3(0.0, -0.045, -0.032), Vec3(0.0, -0.045, 0.032)});
  ObjectDeformationSpec spec;
  spec.kind = ObjectDeformationSpec::Kind::kDent;
  spec.amplitude = 0.009;
  spec.width_m = 0.015;
  const ObjectDeformationField field(spec, sim, Vec3::Zero());  // the camera at the origin, the object at z = 0.5
  const double radius = sim.spec.object.primitives[0].size_m.x();
  const Vec3 facing(0.0, 0.0, -radius), behind(0.0, 0.0, radius), top_contact(0.0, -0.045, -0.032);
  EXPECT_EQ((field.apply(facing, 0) - facing).norm(), 0.0) << "not on the table";
  const int k = 6;
  EXPECT_NEAR((field.apply(facing, k) - facing).z(), 0.009, 1e-4) << "pressed in, away from the camera";
  EXPECT_LT((field.apply(behind, k) - behind).norm(), 1e-5) << "the far side stays (a hundredth of a mm)";
  EXPECT_LT((field.apply(top_contact, k) - top_contact).norm(), 1e-4) << "the grasp stays where MuJoCo put it";
}

TEST(ObjectDeformation, NoneLeavesEveryPointWhereItIs) {
  const SimulatedInteraction sim = carried("box", {Vec3(0.0, 0.0, -0.03)});
  const ObjectDeformationField field(ObjectDeformationSpec(), sim, Vec3::Zero());
  EXPECT_FALSE(field.active());
  const Vec3 p(0.01, 0.02, 0.03);
  EXPECT_EQ(field.apply(p, 5), p);
  EXPECT_STREQ(objectDeformationKindName(ObjectDeformationSpec::Kind::kNone), "none");
}

}  // namespace
}  // namespace hoi
