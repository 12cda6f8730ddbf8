#include "sim/object_primitives.h"

#include <gtest/gtest.h>

#include "base/error.h"

namespace hoi {
namespace {

// Volume of a closed, outward-wound mesh by the divergence theorem.
double enclosedVolume(const TriangleMesh& mesh) {
  double volume = 0.0;
  for (const auto& f : mesh.faces)
    volume += mesh.vertices[f[0]].dot(mesh.vertices[f[1]].cross(mesh.vertices[f[2]])) / 6.0;
  return volume;
}

ShapePrimitive make(ShapePrimitive::Kind kind, const Eigen::Vector3d& size) {
  ShapePrimitive p;
  p.kind = kind;
  p.size_m = size;
  return p;
}

TEST(ObjectPrimitives, SignedDistancesMatchHandComputedValues) {
  const auto box = make(ShapePrimitive::Kind::kBox, {0.02, 0.03, 0.04});
  EXPECT_NEAR(primitiveSignedDistance(box, {0.05, 0, 0}), 0.03, 1e-12);
  EXPECT_NEAR(primitiveSignedDistance(box, {0, 0, 0}), -0.02, 1e-12);
  EXPECT_NEAR(primitiveSignedDistance(box, {0.05, 0.07, 0}), 0.05, 1e-12);  // 3-4-5 from the corner edge
  const auto cylinder = make(ShapePrimitive::Kind::kCylinder, {0.03, 0.05, 0});
  EXPECT_NEAR(primitiveSignedDistance(cylinder, {0.04, 0, 0}), 0.01, 1e-12);
  EXPECT_NEAR(primitiveSignedDistance(cylinder, {0, 0, 0.07}), 0.02, 1e-12);
  const auto capsule = make(ShapePrimitive::Kind::kCapsule, {0.01, 0.02, 0});
  EXPECT_NEAR(primitiveSignedDistance(capsule, {0, 0, 0.05}), 0.02, 1e-12);
  EXPECT_NEAR(primitiveSignedDistance(capsule, {0.03, 0, 0.01}), 0.02, 1e-12);
  ShapePrimitive moved = make(ShapePrimitive::Kind::kSphere, {0.01, 0, 0});
  moved.pose.translation() = Eigen::Vector3d(0.1, 0, 0);
  EXPECT_NEAR(primitiveSignedDistance(moved, {0.1, 0.03, 0}), 0.02, 1e-12);
}

TEST(ObjectPrimitives, TessellationsAreClosedOutwardAndOfTheRightVolume) {
  const auto box = make(ShapePrimitive::Kind::kBox, {0.02, 0.03, 0.04});
  EXPECT_NEAR(enclosedVolume(tessellatePrimitive(box)), 8 * 0.02 * 0.03 * 0.04, 1e-12);
  const auto cylinder = make(ShapePrimitive::Kind::kCylinder, {0.03, 0.05, 0});
  EXPECT_NEAR(enclosedVolume(tessellatePrimitive(cylinder, 64)), M_PI * 0.03 * 0.03 * 0.1, 2e-3 * M_PI * 0.009 * 0.1);
  const auto sphere = make(ShapePrimitive::Kind::kSphere, {0.04, 0, 0});
  EXPECT_NEAR(enclosedVolume(tessellatePrimitive(sphere, 64)), 4.0 / 3.0 * M_PI * 0.04 * 0.04 * 0.04, 0.01 * 2.7e-4);
}

TEST(ObjectPrimitives, TheUnionIsTheNearestPrimitive) {
  ShapePrimitive a = make(ShapePrimitive::Kind::kSphere, {0.02, 0, 0});
  ShapePrimitive b = a;
  b.pose.translation() = Eigen::Vector3d(0.1, 0, 0);
  const auto shape = makePrimitiveUnionShape({a, b}, "pair");
  EXPECT_NEAR(shape->signedDistance({0.05, 0, 0}), 0.03, 1e-12);
  EXPECT_NEAR(shape->signedDistance({0.1, 0, 0}), -0.02, 1e-12);
  EXPECT_FALSE(shape->mesh().empty());
  EXPECT_THROW(makePrimitiveUnionShape({}, "none"), InputError);
  EXPECT_THROW(makePrimitiveUnionShape({make(ShapePrimitive::Kind::kBox, {0.01, 0, 0.01})}, "flat"), InputError);
}

}  // namespace
}  // namespace hoi
