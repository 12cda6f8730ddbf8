#include "synth/scenario.h"

#include <gtest/gtest.h>

#include <map>

#include "hand/hand_mesh.h"
#include "base/error.h"
#include "synth/mesh_renderer.h"
#include "synth/sr300_cameras.h"

namespace hoi {
namespace {

class ScenarioTest : public ::testing::TestWithParam<std::string> {};

// Each scenario at the paper's length (built once; a few hundred milliseconds each).
const Scenario& scenarioFor(const std::string& name) {
  static std::map<std::string, Scenario> cache;  // test-local cache of built scenarios
  auto it = cache.find(name);
  if (it == cache.end()) it = cache.emplace(name, buildScenario(name)).first;
  return it->second;
}

TEST_P(ScenarioTest, ObjectIsHeldWithThreeOrMoreLoadedContacts) {
  const Scenario& s = scenarioFor(GetParam());
  int held = 0;
  for (const auto& f : s.frames) {
    if (!f.held) continue;
    ++held;
    int loaded = 0;
    for (const auto& c : f.contacts) loaded += c.in_contact && c.loaded;
    EXPECT_GE(loaded, 3) << "frame " << f.index;
  }
  EXPECT_GT(held, 30);
  EXPECT_FALSE(s.frames.front().held);
  EXPECT_FALSE(s.frames.back().held);
}

TEST_P(ScenarioTest, TipsTouchTheSurfaceWhereInContact) {
  const Scenario& s = scenarioFor(GetParam());
  for (const auto& f : s.frames) {
    const PosedHand posed = s.hand.pose(f.theta);
    for (int t = 0; t < kFingerCount; ++t) {
      if (!f.contacts[t].in_contact) continue;
      const int sphere = s.hand.fingertipSphere(t);
      const Eigen::Vector3d centre = posed.centres[sphere];
      const double gap = s.object->signedDistance(f.object_pose.inverse() * centre) - s.hand.spheres()[sphere].radius;
      EXPECT_LT(std::abs(gap), f.contacts[t].loaded ? 2e-4 : 1e-3) << "frame " << f.index << " tip " << t;
      EXPECT_LT(s.object->signedDistance(f.object_pose.inverse() * f.contacts[t].point), 1e-6);
    }
  }
}

TEST_P(ScenarioTest, ForcesExplainTheObjectMotion) {
  const Scenario& s = scenarioFor(GetParam());
  const MassProperties mass = hollowMassProperties(s.object->mesh().vertices, s.object_mass_kg);
  for (const auto& f : s.frames) {
    int contacts = 0;
    Eigen::Vector3d total = Eigen::Vector3d::Zero(), torque = Eigen::Vector3d::Zero();
    const Eigen::Vector3d com = f.object_pose * mass.centre_of_mass;
    for (const auto& c : f.contacts) {
      if (!c.in_contact || !c.loaded) continue;
      ++contacts;
      total += c.force;
      torque += (c.point - com).cross(c.force);
    }
    if (!f.held || contacts < 2) continue;
    // Newton (Eq. 6) and Euler (Eqs. 7-8) with the hollow inertia rotated to the camera frame.
    const Eigen::Vector3d expected = s.object_mass_kg * (f.object_linear_acceleration - s.gravity);
    EXPECT_LT((total - expected).norm(), 1e-6) << "frame " << f.index;
    const Eigen::Matrix3d R = f.object_pose.linear();
    const Eigen::Matrix3d I = R * mass.inertia * R.transpose();
    const Eigen::Vector3d w = f.object_angular_velocity;
    EXPECT_LT((torque - (I * f.object_angular_acceleration + w.cross(I * w))).norm(), 1e-6) << "frame " << f.index;
    EXPECT_TRUE(f.forces_within_cones) << "frame " << f.index;
    for (int t = 0; t < kFingerCount; ++t) {
      if (f.contacts[t].in_contact && f.contacts[t].loaded) {
        EXPECT_LT(f.contacts[t].force.dot(f.contacts[t].normal), 1e-9) << "tips push, never pull";
      }
    }
  }
}

TEST_P(ScenarioTest, LoadedContactsDoNotSlide) {
  const Scenario& s = scenarioFor(GetParam());
  for (size_t i = 1; i < s.frames.size(); ++i) {
    const auto &a = s.frames[i - 1], &b = s.frames[i];
    for (int t = 0; t < kFingerCount; ++t) {
      if (!(a.contacts[t].in_contact && a.contacts[t].loaded && b.contacts[t].in_contact && b.contacts[t].loaded)) continue;
      const double slide = (a.object_pose.inverse() * a.contacts[t].point - b.object_pose.inverse() * b.contacts[t].point).norm();
      EXPECT_LT(slide, 5e-4) << "frame " << b.index << " tip " << t;
    }
  }
}

// The hand stays outside its object: no sphere of the ground-truth hand sinks in, in any frame
// (before, the grasps put the thumb's interphalangeal sphere 10 mm inside the box and the bottle).
TEST_P(ScenarioTest, HandSpheresStayOutsideTheObject) {
  const Scenario& s = scenarioFor(GetParam());
  double deepest = 0.0;
  int deepest_frame = -1, deepest_sphere = -1;
  for (const auto& f : s.frames) {
    const PosedHand posed = s.hand.pose(f.theta);
    for (size_t k = 0; k < posed.centres.size(); ++k) {
      const Eigen::Vector3d centre = f.object_pose.inverse() * posed.centres[k];
      const double depth = s.hand.spheres()[k].radius - s.object->signedDistance(centre);
      if (depth > deepest) {
        deepest = depth;
        deepest_frame = f.index;
        deepest_sphere = static_cast<int>(k);
      }
    }
  }
  EXPECT_LT(deepest, 1e-4) << "sphere " << deepest_sphere << " is " << 1000.0 * deepest << " mm inside at frame "
                           << deepest_frame;
}

TEST_P(ScenarioTest, MotionIsSmooth) {
  const Scenario& s = scenarioFor(GetParam());
  for (size_t i = 1; i < s.frames.size(); ++i) {
    const PosedHand a = s.hand.pose(s.frames[i - 1].theta), b = s.hand.pose(s.frames[i].theta);
    for (int t = 0; t < kFingerCount; ++t) {
      const int sphere = s.hand.fingertipSphere(t);
      // At 30 fps: less than 1.5 cm a frame (0.45 m/s).
      EXPECT_LT((a.centres[sphere] - b.centres[sphere]).norm(), 0.015) << "frame " << i << " tip " << t;
    }
  }
}

TEST_P(ScenarioTest, GroundTruthTipsProjectOntoRenderedHandPixels) {
  const Scenario& s = scenarioFor(GetParam());
  const RgbdCameraRig rig = sr300CameraRig();
  const std::vector<Eigen::Vector3d> object_normals = s.object->mesh().vertexNormals();
  int checked = 0;
  for (size_t i = 0; i < s.frames.size(); i += 40) {
    const ScenarioFrame& f = s.frames[i];
    const PosedHand posed = s.hand.pose(f.theta);
    const HandSurfaceMesh hand_mesh = tessellateHand(s.hand, posed);
    std::vector<MeshInstance> instances = {
        {&s.object->mesh(), &object_normals, f.object_pose, SceneLabel::kObject, {0.5, 0.5, 0.5}},
        {&hand_mesh.mesh, &hand_mesh.normals, Eigen::Isometry3d::Identity(), SceneLabel::kHand, {0.5, 0.5, 0.5}}};
    const MeshRenderedView view = renderMeshes(instances, *rig.color, rig.depth_to_color.inverse(), MeshRenderOptions());
    for (int t = 0; t < kFingerCount; ++t) {
      const int sphere = s.hand.fingertipSphere(t);
      const Eigen::Vector3d centre = posed.centres[sphere];
      const Eigen::Vector2d px = rig.projectToColor(centre);
      const int u = static_cast<int>(std::lround(px.x())), v = static_cast<int>(std::lround(px.y()));
      ASSERT_TRUE(rig.color->contains(px));
      // The front point of the tip sphere, seen from the colour camera.
      const Eigen::Vector3d camera_centre = rig.depth_to_color.inverse().translation();
      const Eigen::Vector3d ray = (centre - camera_centre).normalized();
      const Eigen::Vector3d front = centre - s.hand.spheres()[sphere].radius * ray;
      // Occluded by the object (or touching it along the line of sight, which is ambiguous at a
      // pixel's size)? March from the camera to the front point.
      bool occluded = false;
      const double length = (front - camera_centre).norm();
      for (double d = 0.0; d <= length && !occluded; d += 0.0005)
        occluded = s.object->signedDistance(f.object_pose.inverse() * (camera_centre + d * ray)) < 0.001;
      if (occluded) continue;
      // Not behind the object: the pixel shows the hand, no further away than the tip's front.
      EXPECT_EQ(view.labels.at<uint8_t>(v, u), static_cast<uint8_t>(SceneLabel::kHand)) << "frame " << i << " tip " << t;
      const double z_front = (rig.depth_to_color * front).z();
      EXPECT_LT(view.depth_m.at<float>(v, u), z_front + 0.0015) << "frame " << i << " tip " << t;
      ++checked;
    }
  }
  EXPECT_GT(checked, 5);
}

INSTANTIATE_TEST_SUITE_P(Benchmark, ScenarioTest, ::testing::Values("movebox", "rotatebottle", "handletoy"));

TEST(Scenario, UnknownNameAndBadCountAreErrors) {
  EXPECT_THROW(buildScenario("juggle"), InputError);
  EXPECT_THROW(buildScenario("movebox", -2), InputError);
}

TEST(Scenario, PaperLengths) {
  EXPECT_EQ(buildScenario("movebox").frames.size(), 480u);
}

}  // namespace
}  // namespace hoi
