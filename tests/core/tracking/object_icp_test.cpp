#include "tracking/object_icp.h"

#include <gtest/gtest.h>

#include "geometry/rigid_transform.h"
#include "base/error.h"
#include "object/object_shape.h"
#include "synth/sr300_cameras.h"
#include "core/tracking/tracking_scene.h"

namespace hoi {
namespace {

std::vector<Eigen::Vector3f> objectPoints(const test::RenderedFrame& frame, const PinholeIntrinsics& camera) {
  std::vector<Eigen::Vector3f> points;
  for (int v = 0; v < frame.depth_m.rows; ++v)
    for (int u = 0; u < frame.depth_m.cols; ++u)
      if (frame.classes.at<std::uint8_t>(v, u) == static_cast<std::uint8_t>(PixelClass::kObject))
        points.push_back(camera.backProject(u, v, frame.depth_m.at<float>(v, u)).cast<float>());
  return points;
}

TEST(ObjectIcp, RecoversAKnownMotionOfTheFusedBox) {
  const PinholeIntrinsics camera = sr300CameraRig().depth;
  const auto box = makeObjectByName("box");
  Eigen::Isometry3d W0 = Eigen::Isometry3d::Identity();
  W0.translation() = Eigen::Vector3d(0.0, 0.0, 0.45);
  W0.rotate(Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitX()));  // the top face in view: all six DOF observable
  TsdfVolume volume(TsdfOptions{}, Eigen::Vector3d::Zero());
  test::fuseTurningObject(volume, camera, *box, W0, 12);
  // The box moved by 6 mm and 3 degrees; ICP starts from the old pose.
  Eigen::Isometry3d moved = W0;
  moved.pretranslate(Eigen::Vector3d(0.004, -0.003, 0.003));
  moved.rotate(Eigen::AngleAxisd(0.05, Eigen::Vector3d(0.3, 1.0, 0.2).normalized()));
  const test::RenderedFrame frame = test::renderTrackingScene(camera, nullptr, HandPose::Zero(), *box, moved, 0.0);
  const ObjectIcpResult result = trackObject(objectPoints(frame, camera), volume, W0, ObjectIcpOptions{});
  EXPECT_LT(translationDistance(result.camera_from_object, moved), 0.001);
  EXPECT_LT(rotationAngleBetween(result.camera_from_object, moved), 0.01);
  EXPECT_LT(result.rms_m, 0.001);
  EXPECT_GT(result.inliers, 100);
  // No points: lost; the prediction is kept, or the previous pose when it is given.
  const ObjectIcpResult none = trackObject({}, volume, W0, ObjectIcpOptions{});
  EXPECT_TRUE(none.lost);
  EXPECT_LT(translationDistance(none.camera_from_object, W0), 1e-12);
  const ObjectIcpResult held = trackObject({}, volume, moved, ObjectIcpOptions{}, &W0);
  EXPECT_TRUE(held.lost);
  EXPECT_LT(translationDistance(held.camera_from_object, W0), 1e-12);
  // Points the model cannot explain (all 10 cm away): lost as well.
  std::vector<Eigen::Vector3f> far = objectPoints(frame, camera);
  for (auto& p : far) p.z() += 0.1f;
  const ObjectIcpResult away = trackObject(far, volume, moved, ObjectIcpOptions{}, &W0);
  EXPECT_TRUE(away.lost);
  EXPECT_LT(translationDistance(away.camera_from_object, W0), 1e-12);
  // A result that explains fewer points than the prediction did is refused (here any loss counts).
  EXPECT_FALSE(result.refused);
  EXPECT_GE(result.inliers, result.initial_inliers);
}

// A bottle's turn about its own axis moves none of its surface: the points cannot say how far it
// turned. That direction keeps the previous frame's pose instead of the prediction, while the
// directions the points do see follow them; a box, which shows every direction, just follows the points.
TEST(ObjectIcp, UnobservableDirectionsKeepThePreviousPose) {
  const auto bottle = makeBottle();
  const auto box = makeObjectByName("box");
  Eigen::Isometry3d truth = Eigen::Isometry3d::Identity();
  truth.translation() = Eigen::Vector3d(0.0, 0.0, 0.45);
  truth.rotate(Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitX()));
  for (const ObjectShape* shape : {bottle.get(), box.get()}) {
    Eigen::AlignedBox3d bounds;
    for (const auto& v : shape->mesh().vertices) bounds.extend(v);
    TsdfVolume volume(TsdfOptions{}, bounds.center());
    volume.fillFromSignedDistance([shape](const Eigen::Vector3d& p) { return shape->signedDistance(p); });
    std::vector<Eigen::Vector3f> points;
    for (const auto& p : shape->sampleSurface(1500, 7)) points.push_back((truth * p).cast<float>());
    // The prediction: turned 10 degrees about the object's z (the bottle's axis) and 2 mm off along x.
    Eigen::Isometry3d predicted = truth * Eigen::AngleAxisd(0.17, Eigen::Vector3d::UnitZ());
    predicted.pretranslate(Eigen::Vector3d(0.002, 0.0, 0.0));
    const ObjectIcpResult held = trackObject(points, volume, predicted, ObjectIcpOptions{}, &truth);
    const ObjectIcpResult free = trackObject(points, volume, predicted, ObjectIcpOptions{});
    EXPECT_LT(translationDistance(held.camera_from_object, truth), 5e-4) << shape->name();
    EXPECT_LT(rotationAngleBetween(held.camera_from_object, truth), 0.004) << shape->name();
    if (shape == bottle.get()) {
      EXPECT_GE(held.held_directions, 1);
      EXPECT_GT(rotationAngleBetween(free.camera_from_object, truth), 0.08);  // most of the prediction's turn stays
    } else {
      EXPECT_EQ(held.held_directions, 0);
      EXPECT_LT(rotationAngleBetween(free.camera_from_object, truth), 0.004);
    }
  }
}

TEST(ObjectIcp, OptionsAreValidated) {
  ObjectIcpOptions options;
  options.huber_m = 0.0;
  EXPECT_THROW(options.validate(), InputError);
  options = ObjectIcpOptions{};
  options.min_inlier_retention = 1.5;
  EXPECT_THROW(options.validate(), InputError);
}

}  // namespace
}  // namespace hoi
