#include "tracking/model_segmentation.h"

#include <gtest/gtest.h>

#include "synth/scenario.h"

namespace hoi {
namespace {

TEST(ModelSegmentation, PointsOnEachSurfaceGetItsLabel) {
  const Scenario s = buildScenario("movebox", 2);
  const PosedHand posed = s.hand.pose(s.frames[0].theta);
  const Eigen::Isometry3d W = s.frames[0].object_pose;
  DepthPointCloud cloud;
  // A point on a fingertip sphere, one on the object surface, one far away.
  const int tip = s.hand.fingertipSphere(1);
  cloud.points.push_back((posed.centres[tip] + Eigen::Vector3d(0, 0, -s.hand.spheres()[tip].radius)).cast<float>());
  const Eigen::Vector3d on_object = W * s.object->sampleSurface(1, 3)[0];
  cloud.points.push_back(on_object.cast<float>());
  cloud.points.push_back(Eigen::Vector3f(0.5f, 0.5f, 3.0f));
  const auto labels = segmentByModels(cloud, &s.hand, &posed, s.object.get(), W, 0.005);
  ASSERT_EQ(labels.size(), 3u);
  EXPECT_EQ(labels[0], PointLabel::kHand);
  EXPECT_EQ(labels[1], PointLabel::kObject);
  EXPECT_EQ(labels[2], PointLabel::kBackground);
  // Without models everything is background.
  const auto none = segmentByModels(cloud, nullptr, nullptr, nullptr, W, 0.005);
  EXPECT_EQ(none[0], PointLabel::kBackground);
}

}  // namespace
}  // namespace hoi
