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

TEST(ModelSegmentation, BlockCullingKeepsEveryHandPoint) {
  // Points scattered through the hand's bounding region: the culled test labels exactly the points
  // whose distance to the whole hand surface is within the band.
  const Scenario s = buildScenario("movebox", 2);
  const PosedHand posed = s.hand.pose(s.frames[0].theta);
  Eigen::Vector3d low = posed.centres[0], high = low;
  for (const Eigen::Vector3d& c : posed.centres) low = low.cwiseMin(c), high = high.cwiseMax(c);
  DepthPointCloud cloud;
  std::srand(7);
  for (int i = 0; i < 20000; ++i) {
    const Eigen::Vector3d u = (Eigen::Vector3d::Random() + Eigen::Vector3d::Ones()) / 2;
    const Eigen::Vector3d p = low.array() - 0.02 + u.array() * (high - low).array() + 0.04 * u.array();
    cloud.points.push_back(p.cast<float>());
  }
  const double band = 0.01;
  const auto labels = segmentByModels(cloud, &s.hand, &posed, nullptr, Eigen::Isometry3d::Identity(), band);
  int hand_points = 0;
  for (size_t i = 0; i < cloud.size(); ++i) {
    const bool near = s.hand.querySurface(posed, cloud.points[i].cast<double>()).signed_distance <= band;
    ASSERT_EQ(labels[i] == PointLabel::kHand, near) << "point " << i;
    hand_points += near;
  }
  EXPECT_GT(hand_points, 1000);  // the test covers both answers
}

}  // namespace
}  // namespace hoi
