#include "tracking/object_icp.h"

#include <gtest/gtest.h>

#include "geometry/rigid_transform.h"
#include "io/error.h"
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
  // No points: the prediction is kept.
  const ObjectIcpResult none = trackObject({}, volume, W0, ObjectIcpOptions{});
  EXPECT_LT(translationDistance(none.camera_from_object, W0), 1e-12);
}

TEST(ObjectIcp, OptionsAreValidated) {
  ObjectIcpOptions options;
  options.huber_m = 0.0;
  EXPECT_THROW(options.validate(), InputError);
}

}  // namespace
}  // namespace hoi
