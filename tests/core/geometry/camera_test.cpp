#include "geometry/camera.h"

#include <gtest/gtest.h>

#include "base/error.h"

namespace hoi {
namespace {

PinholeIntrinsics sr300Depth() { return {320, 240, 236.6, 236.6, 158.3, 122.6}; }

TEST(PinholeIntrinsics, ProjectInvertsBackProject) {
  const PinholeIntrinsics k = sr300Depth();
  for (double u : {0.0, 100.5, 319.0})
    for (double v : {0.0, 57.25, 239.0}) {
      const Eigen::Vector3d p = k.backProject(u, v, 0.47);
      EXPECT_NEAR(p.z(), 0.47, 1e-15);
      const Eigen::Vector2d px = k.project(p);
      EXPECT_NEAR(px.x(), u, 1e-9);
      EXPECT_NEAR(px.y(), v, 1e-9);
    }
}

TEST(PinholeIntrinsics, PrincipalPointProjectsFromOpticalAxis) {
  const PinholeIntrinsics k = sr300Depth();
  const Eigen::Vector2d px = k.project({0.0, 0.0, 2.0});
  EXPECT_DOUBLE_EQ(px.x(), 158.3);
  EXPECT_DOUBLE_EQ(px.y(), 122.6);
  // 1 cm to the right at 1 m is fx / 100 pixels.
  EXPECT_NEAR(k.project({0.01, 0.0, 1.0}).x() - 158.3, 2.366, 1e-12);
}

TEST(PinholeIntrinsics, RayThroughIsUnitAndPointsAtBackProjection) {
  const PinholeIntrinsics k = sr300Depth();
  const Eigen::Vector3d ray = k.rayThrough(12.0, 200.0);
  EXPECT_NEAR(ray.norm(), 1.0, 1e-12);
  EXPECT_NEAR(ray.dot(k.backProject(12.0, 200.0, 1.0).normalized()), 1.0, 1e-12);
}

TEST(PinholeIntrinsics, ScaledHalvesAboutPixelCentres) {
  const PinholeIntrinsics full{640, 480, 473.2, 473.2, 317.1, 245.7};
  const PinholeIntrinsics half = full.scaled(0.5);
  EXPECT_EQ(half.width, 320);
  EXPECT_EQ(half.height, 240);
  EXPECT_DOUBLE_EQ(half.fx, 236.6);
  // The same 3D point lands on corresponding pixels: u_half = (u_full + 0.5) / 2 - 0.5.
  const Eigen::Vector3d p(0.03, -0.02, 0.5);
  EXPECT_NEAR(half.project(p).x(), (full.project(p).x() + 0.5) * 0.5 - 0.5, 1e-12);
}

TEST(PinholeIntrinsics, ValidateNamesTheBadField) {
  PinholeIntrinsics k = sr300Depth();
  k.fx = -1.0;
  try {
    k.validate("depth");
    FAIL() << "negative fx accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "depth.fx");
  }
  k = sr300Depth();
  k.width = 0;
  EXPECT_THROW(k.validate("depth"), InputError);
}

TEST(RgbdCameraRig, ProjectToColorAppliesExtrinsics) {
  RgbdCameraRig rig;
  rig.depth = sr300Depth();
  rig.color = PinholeIntrinsics{640, 480, 613.3, 613.3, 314.2, 234.4};
  rig.depth_to_color.translation() = Eigen::Vector3d(0.0257, 0, 0);
  const Eigen::Vector2d px = rig.projectToColor({0.0, 0.0, 0.5});
  EXPECT_NEAR(px.x(), 314.2 + 613.3 * 0.0257 / 0.5, 1e-9);
  EXPECT_NEAR(px.y(), 234.4, 1e-12);
  rig.color.reset();
  EXPECT_THROW(rig.projectToColor({0, 0, 1}), InputError);
}

}  // namespace
}  // namespace hoi
