#include "geometry/rigid_transform.h"

#include <gtest/gtest.h>

#include <cmath>

#include "base/error.h"

namespace hoi {
namespace {

TEST(RigidTransform, AxisAngleRoundTrip) {
  const Eigen::Vector3d r(0.3, -0.2, 0.9);
  const Eigen::Isometry3d t = rigidFromAxisAngle(r, {1, 2, 3});
  EXPECT_TRUE(axisAngleOf(t).isApprox(r, 1e-12));
  EXPECT_TRUE(t.translation().isApprox(Eigen::Vector3d(1, 2, 3)));
  EXPECT_TRUE(rigidFromAxisAngle(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()).isApprox(
      Eigen::Isometry3d::Identity()));
}

TEST(RigidTransform, ValidateRejectsNaNAndNonRotations) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  EXPECT_NO_THROW(validateRigid(m, "pose"));
  m(0, 3) = std::nan("");
  EXPECT_THROW(validateRigid(m, "pose"), InputError);
  m = Eigen::Matrix4d::Identity();
  m(0, 0) = 2.0;
  EXPECT_THROW(validateRigid(m, "pose"), InputError);
  m = Eigen::Matrix4d::Identity();
  m(0, 0) = -1.0;  // a reflection
  EXPECT_THROW(validateRigid(m, "pose"), InputError);
  m = Eigen::Matrix4d::Identity();
  m(3, 0) = 0.1;
  try {
    validateRigid(m, "object_pose");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "object_pose");
  }
}

TEST(RigidTransform, OrthonormalizedRepairsDrift) {
  Eigen::Isometry3d t = rigidFromAxisAngle({0.1, 0.2, 0.3}, {0, 0, 1});
  t.linear() *= 1.001;
  const Eigen::Isometry3d fixed = orthonormalized(t);
  EXPECT_NO_THROW(validateRigid(fixed, "fixed"));
  EXPECT_LT(rotationAngleBetween(fixed, rigidFromAxisAngle({0.1, 0.2, 0.3}, {0, 0, 1})), 1e-9);
}

TEST(RigidTransform, DistancesAndInterpolation) {
  const Eigen::Isometry3d a = rigidFromAxisAngle({0, 0, 0}, {0, 0, 0});
  const Eigen::Isometry3d b = rigidFromAxisAngle({0, 0, 1.0}, {2, 0, 0});
  EXPECT_NEAR(rotationAngleBetween(a, b), 1.0, 1e-12);
  EXPECT_NEAR(translationDistance(a, b), 2.0, 1e-12);
  const Eigen::Isometry3d mid = interpolateRigid(a, b, 0.5);
  EXPECT_NEAR(rotationAngleBetween(a, mid), 0.5, 1e-12);
  EXPECT_TRUE(mid.translation().isApprox(Eigen::Vector3d(1, 0, 0)));
}

}  // namespace
}  // namespace hoi
