#include "object/tsdf_volume.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>

#include "base/error.h"
#include "object/fused_object_shape.h"
#include "object/object_shape.h"
#include "synth/sr300_cameras.h"
#include "core/tracking/tracking_scene.h"

namespace hoi {
namespace {

Eigen::Isometry3d objectAt(double z) {
  Eigen::Isometry3d W = Eigen::Isometry3d::Identity();
  W.translation() = Eigen::Vector3d(0.0, 0.0, z);
  return W;
}

// Volume enclosed by a closed, outward-wound mesh (divergence theorem).
double enclosedVolume(const TriangleMesh& mesh) {
  double v = 0.0;
  for (const auto& f : mesh.faces) v += mesh.vertices[f[0]].dot(mesh.vertices[f[1]].cross(mesh.vertices[f[2]])) / 6.0;
  return v;
}

bool everyEdgeSharedByTwoFaces(const TriangleMesh& mesh) {
  std::map<std::pair<int, int>, int> edges;
  for (const auto& f : mesh.faces)
    for (int k = 0; k < 3; ++k) {
      const int a = f[k], b = f[(k + 1) % 3];
      ++edges[{std::min(a, b), std::max(a, b)}];
    }
  for (const auto& [edge, count] : edges)
    if (count != 2) return false;
  return !edges.empty();
}

TEST(TsdfVolume, OneViewGivesTheSeenSurfaceAndDistancesInFrontOfIt) {
  const PinholeIntrinsics camera = sr300CameraRig().depth;
  const auto box = makeObjectByName("box");  // flat faces: known distances
  TsdfVolume volume(TsdfOptions{}, Eigen::Vector3d::Zero());
  const Eigen::Isometry3d W = objectAt(0.5);
  const test::RenderedFrame frame = test::renderTrackingScene(camera, nullptr, HandPose::Zero(), *box, W, 0.0);
  volume.integrate(frame.depth_m, frame.classes, camera, W);
  EXPECT_EQ(volume.integratedFrames(), 1);
  // The face towards the camera is at z = -half extent in the object frame.
  const Eigen::Vector3d on_face = box->closestPoint(Eigen::Vector3d(0.0, 0.0, -0.5));
  float d = 0;
  ASSERT_TRUE(volume.distance(on_face.cast<float>(), &d));
  EXPECT_NEAR(d, 0.0, 0.0015);
  ASSERT_TRUE(volume.distance((on_face + Eigen::Vector3d(0, 0, -0.005)).cast<float>(), &d));
  EXPECT_NEAR(d, 0.005, 0.0015);  // 5 mm in front, straight towards the camera
  ASSERT_TRUE(volume.distance((on_face + Eigen::Vector3d(0, 0, -0.05)).cast<float>(), &d));
  EXPECT_NEAR(d, volume.options().truncation_m, 1e-6);  // far in front: truncated
  Eigen::Vector3f gradient;
  ASSERT_TRUE(volume.distanceAndGradient(on_face.cast<float>(), &d, &gradient));
  EXPECT_GT(gradient.normalized().dot(Eigen::Vector3f(0, 0, -1)), 0.95f);  // Eq. 1: the normal faces the camera
  // Far behind the seen face nothing is known.
  EXPECT_FALSE(volume.distance((on_face + Eigen::Vector3d(0, 0, 0.03)).cast<float>(), &d));
}

// Behind the seen face no view has reached: the observed distance is undefined there, the hull's
// (what the segmentation and the hand's non-penetration may ask) is inside, and at the hull's back,
// hidden_depth_m behind the face, it rises away from the camera.
TEST(TsdfVolume, FusedThroughADeformationItIsWhereTheDeformationPutsTheView) {
  const PinholeIntrinsics camera = sr300CameraRig().depth;
  const auto box = makeObjectByName("box");
  const test::RenderedFrame frame = test::renderTrackingScene(camera, nullptr, HandPose::Zero(), *box, objectAt(0.5), 0.0);
  TsdfVolume rigid(TsdfOptions{}, Eigen::Vector3d::Zero()), deformed(TsdfOptions{}, Eigen::Vector3d::Zero());
  rigid.integrate(frame.depth_m, frame.classes, camera, objectAt(0.5));
  // W_rigid 1 cm short of the box, D moving everything the last centimetre: the same view.
  deformed.integrate(frame.depth_m, frame.classes, camera, objectAt(0.49),
                     [](const Eigen::Vector3d& x) { return Eigen::Vector3d(x + Eigen::Vector3d(0.0, 0.0, 0.01)); });
  ASSERT_EQ(rigid.distances().size(), deformed.distances().size());
  double worst = 0.0;
  for (size_t i = 0; i < rigid.distances().size(); ++i) {
    EXPECT_EQ(rigid.weights()[i], deformed.weights()[i]) << i;
    worst = std::max(worst, double(std::abs(rigid.distances()[i] - deformed.distances()[i])));
  }
  EXPECT_LT(worst, 1e-4);
  // A deformation that bends: the face towards the camera, pushed 5 mm back in its middle only, is
  // found 5 mm in front of the seen surface there and unmoved at its rim.
  const auto dent = [](const Eigen::Vector3d& x) {
    return Eigen::Vector3d(x + Eigen::Vector3d(0.0, 0.0, 0.005 * std::exp(-(x.x() * x.x() + x.y() * x.y()) / (2 * 0.01 * 0.01))));
  };
  TsdfVolume dented(TsdfOptions{}, Eigen::Vector3d::Zero());
  dented.integrate(frame.depth_m, frame.classes, camera, objectAt(0.5), dent);
  const Eigen::Vector3d centre = box->closestPoint(Eigen::Vector3d(0.0, 0.0, -0.5));
  float at_centre = 0, at_rim = 0;
  ASSERT_TRUE(dented.distance(centre.cast<float>(), &at_centre));
  ASSERT_TRUE(dented.distance((centre + Eigen::Vector3d(0.03, 0.0, 0.0)).cast<float>(), &at_rim));
  EXPECT_NEAR(at_centre, -0.005, 0.0015);  // D puts the canonical face 5 mm behind the seen one
  EXPECT_NEAR(at_rim, 0.0, 0.0015);
}

TEST(TsdfVolume, TheHullHasADistanceWhereNoViewReached) {
  const PinholeIntrinsics camera = sr300CameraRig().depth;
  const auto box = makeObjectByName("box");
  TsdfOptions options;
  options.hidden_depth_m = 0.02;
  TsdfVolume volume(options, Eigen::Vector3d::Zero());
  test::fuseTurningObject(volume, camera, *box, objectAt(0.5), 1);  // one view
  const Eigen::Vector3d on_face = box->closestPoint(Eigen::Vector3d(0.0, 0.0, -0.5));
  float d = 0;
  Eigen::Vector3f gradient;
  const Eigen::Vector3f inside = (on_face + Eigen::Vector3d(0, 0, 0.012)).cast<float>();
  EXPECT_FALSE(volume.distanceAndGradient(inside, &d, &gradient));
  ASSERT_TRUE(volume.hullDistanceAndGradient(inside, &d, &gradient));
  EXPECT_LT(d, -0.5f * static_cast<float>(options.truncation_m));
  const Eigen::Vector3f back = (on_face + Eigen::Vector3d(0, 0, options.hidden_depth_m)).cast<float>();
  ASSERT_TRUE(volume.hullDistanceAndGradient(back, &d, &gradient));
  EXPECT_GT(gradient.normalized().dot(Eigen::Vector3f(0, 0, 1)), 0.95f);
  EXPECT_FALSE(volume.hullDistanceAndGradient(Eigen::Vector3f(1.0f, 0.0f, 0.0f), &d, &gradient));  // outside the volume
  // The faces the hull guessed are most of the surface; turned all round, the box is seen (below).
  EXPECT_GT(volume.unseenSurfaceFraction(volume.extractSurface()), 0.4);
  EXPECT_EQ(volume.unseenSurfaceFraction(TriangleMesh{}), 0.0);
}

TEST(TsdfVolume, FusedTurningObjectIsClosedAndMatchesTheShape) {
  const PinholeIntrinsics camera = sr300CameraRig().depth;
  const auto box = makeObjectByName("box");
  TsdfVolume volume(TsdfOptions{}, Eigen::Vector3d::Zero());
  test::fuseTurningObject(volume, camera, *box, objectAt(0.45), 12);
  const TriangleMesh mesh = volume.extractSurface();
  ASSERT_FALSE(mesh.empty());
  EXPECT_TRUE(everyEdgeSharedByTwoFaces(mesh));  // marching tetrahedra: watertight
  double worst = 0.0, sum = 0.0;
  for (const auto& v : mesh.vertices) {
    const double e = std::abs(box->signedDistance(v));
    worst = std::max(worst, e);
    sum += e;
  }
  EXPECT_LT(sum / mesh.vertices.size(), 0.0015);  // mean surface error below a voxel (2.3 mm)
  EXPECT_LT(worst, 0.012);                         // top and bottom are only seen at a grazing angle
  const double truth = enclosedVolume(box->mesh());
  EXPECT_NEAR(enclosedVolume(mesh), truth, 0.2 * truth);
  EXPECT_GT(volume.observedInsideVoxelCount(), 0);
  EXPECT_LT(volume.unseenSurfaceFraction(mesh), 0.25);  // top and bottom at a grazing angle

  // The physics' view of the fused model: distances beyond the truncation band, with the sign.
  const auto fused = makeFusedObjectShape(mesh, volume.voxelSizeM());
  for (const Eigen::Vector3d& p : {Eigen::Vector3d(0, 0, -0.07), Eigen::Vector3d(0.09, 0, 0), Eigen::Vector3d(0, 0, 0)})
    EXPECT_NEAR(fused->signedDistance(p), box->signedDistance(p), 0.004) << p.transpose();
}

TEST(TsdfVolume, HiddenSpaceIsBoundedByTheThicknessPrior) {
  const PinholeIntrinsics camera = sr300CameraRig().depth;
  const auto box = makeObjectByName("box");
  TsdfOptions options;
  options.hidden_depth_m = 0.03;
  TsdfVolume volume(options, Eigen::Vector3d::Zero());
  const test::RenderedFrame frame = test::renderTrackingScene(camera, nullptr, HandPose::Zero(), *box, objectAt(0.45), 0.0);
  volume.integrate(frame.depth_m, frame.classes, camera, objectAt(0.45));
  const TriangleMesh mesh = volume.extractSurface();
  double deepest = -1.0;
  for (const auto& v : mesh.vertices) deepest = std::max(deepest, v.z());
  const double front = box->closestPoint(Eigen::Vector3d(0, 0, -0.5)).z();
  EXPECT_LT(deepest - front, 0.03 + 3 * volume.voxelSizeM());
  EXPECT_GT(deepest - front, 0.03 - 2 * volume.voxelSizeM());
}

// Filled from a known shape, the volume is that shape: the skipped far blocks hold what asking each
// voxel would give, the surface is where the shape's is, and a shape beyond the border is refused.
TEST(TsdfVolume, FilledFromAShapeItIsThatShape) {
  const auto box = makeBox(Eigen::Vector3d(0.04, 0.035, 0.035));
  TsdfVolume volume(TsdfOptions{}, Eigen::Vector3d::Zero());
  volume.fillFromSignedDistance([&](const Eigen::Vector3d& p) { return box->signedDistance(p); });
  const float truncation = static_cast<float>(volume.options().truncation_m);
  const int n = volume.options().resolution;
  int checked = 0;
  for (int i = 0; i < n * n * n; i += 997) {  // a spread of voxels, near and far
    const int x = i % n, y = (i / n) % n, z = i / (n * n);
    const Eigen::Vector3d p = volume.origin() + volume.voxelSizeM() * Eigen::Vector3d(x, y, z);
    EXPECT_FLOAT_EQ(volume.distances()[i], std::clamp(static_cast<float>(box->signedDistance(p)), -truncation, truncation));
    EXPECT_GT(volume.weights()[i], 0.0f);
    ++checked;
  }
  EXPECT_GT(checked, 2000);
  EXPECT_EQ(volume.observedVoxelCount(), n * n * n);
  EXPECT_EQ(volume.integratedFrames(), 1);
  float d;
  ASSERT_TRUE(volume.distance(Eigen::Vector3f(0.0f, 0.0f, 0.0f), &d));
  EXPECT_FLOAT_EQ(d, -truncation);
  ASSERT_TRUE(volume.distance(Eigen::Vector3f(0.043f, 0.0f, 0.0f), &d));
  EXPECT_NEAR(d, 0.003, 5e-4);
  const TriangleMesh surface = volume.extractSurface();
  EXPECT_TRUE(everyEdgeSharedByTwoFaces(surface));
  EXPECT_NEAR(enclosedVolume(surface), 0.08 * 0.07 * 0.07, 0.08 * 0.07 * 0.07 * 0.05);
  const auto big = makeBox(Eigen::Vector3d(0.2, 0.035, 0.035));
  TsdfVolume small(TsdfOptions{}, Eigen::Vector3d::Zero());
  EXPECT_THROW(small.fillFromSignedDistance([&](const Eigen::Vector3d& p) { return big->signedDistance(p); }), InputError);
}

TEST(TsdfVolume, BadInputIsRejected) {
  TsdfOptions options;
  options.truncation_m = 0.001;  // below 1.5 voxels
  EXPECT_THROW(TsdfVolume(options, Eigen::Vector3d::Zero()), InputError);
  TsdfVolume volume(TsdfOptions{}, Eigen::Vector3d::Zero());
  const PinholeIntrinsics camera = sr300CameraRig().depth;
  const cv::Mat depth(camera.height, camera.width, CV_32FC1, cv::Scalar(0.5));
  const cv::Mat classes(camera.height, camera.width, CV_8UC1, cv::Scalar(3));
  Eigen::Isometry3d bad = objectAt(0.5);
  bad(0, 3) = std::nan("");
  EXPECT_THROW(volume.integrate(depth, classes, camera, bad), InputError);
  EXPECT_THROW(volume.integrate(depth, cv::Mat(10, 10, CV_8UC1), camera, objectAt(0.5)), InputError);
  float d;
  EXPECT_FALSE(volume.distance(Eigen::Vector3f(5, 5, 5), &d));
}

}  // namespace
}  // namespace hoi
