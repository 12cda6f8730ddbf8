#include "synth/demo_scenario.h"

#include <algorithm>
#include <cmath>

#include "geometry/rigid_transform.h"

namespace hoi {
namespace {

double smoothstep(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * (3.0 - 2.0 * x);
}

const Eigen::Vector3d kSkinBgr(0.55, 0.66, 0.88);
const Eigen::Vector3d kBoxBgr(0.80, 0.45, 0.15);
const Eigen::Vector3d kWallBgr(0.55, 0.55, 0.55);

}  // namespace

std::vector<ScenePrimitive> demoScene(int index, const DemoScenarioOptions& options) {
  const double s = options.frame_count > 1 ? double(index) / (options.frame_count - 1) : 0.0;
  const double reach = smoothstep(s / 0.4);          // hand approaches the box
  const double close = smoothstep((s - 0.3) / 0.2);  // fingers close on it
  const double carry = smoothstep((s - 0.5) / 0.5);  // hand and box move together

  std::vector<ScenePrimitive> scene;
  // A wall behind the scene.
  scene.push_back(ScenePrimitive::plane({0, 0, 0.80}, {0, 0, -1}, SceneLabel::kBackground));
  scene.back().albedo_bgr = kWallBgr;

  // Box: 6 cm cube, carried to the right and turned about the vertical axis.
  const Eigen::Vector3d box_centre(-0.05 + 0.10 * carry, 0.02 - 0.03 * carry, 0.42);
  const Eigen::Isometry3d box_pose =
      rigidFromAxisAngle(Eigen::Vector3d(0.35, 0.6 * carry, 0.0), box_centre);
  scene.push_back(ScenePrimitive::box(box_pose, Eigen::Vector3d::Constant(0.03), SceneLabel::kObject));
  scene.back().albedo_bgr = kBoxBgr;

  // Hand in the box frame: palm above-left of the box, approaching from x < 0.
  const double approach = 0.12 * (1.0 - reach);
  auto in_box = [&](double x, double y, double z) {
    return box_pose * Eigen::Vector3d(x - approach, y, z);
  };
  // Palm: two fat capsules behind the box's -x face.
  scene.push_back(ScenePrimitive::capsule(in_box(-0.060, -0.02, -0.015), in_box(-0.060, 0.02, -0.015),
                                          0.022, SceneLabel::kHand));
  scene.push_back(ScenePrimitive::capsule(in_box(-0.085, -0.015, -0.005), in_box(-0.085, 0.015, -0.005),
                                          0.020, SceneLabel::kHand));
  // Four fingers over the top face towards +x, curling down as they close; thumb below.
  const double curl = 0.9 * close;
  for (int f = 0; f < 4; ++f) {
    const double y = -0.027 + 0.018 * f;
    const double length = f == 1 || f == 2 ? 0.075 : 0.062;
    const Eigen::Vector3d base(-0.045, y, -0.040);
    const Eigen::Vector3d middle = base + Eigen::Vector3d(0.5 * length, 0, 0.0);
    const Eigen::Vector3d tip = middle + 0.5 * length * Eigen::Vector3d(std::cos(curl), 0, std::sin(curl));
    scene.push_back(ScenePrimitive::capsule(in_box(base.x(), base.y(), base.z()),
                                            in_box(middle.x(), middle.y(), middle.z()), 0.0085,
                                            SceneLabel::kHand));
    scene.push_back(ScenePrimitive::capsule(in_box(middle.x(), middle.y(), middle.z()),
                                            in_box(tip.x(), tip.y(), tip.z()), 0.0075, SceneLabel::kHand));
  }
  const Eigen::Vector3d thumb_base(-0.055, 0.03, 0.01);
  const Eigen::Vector3d thumb_tip = thumb_base + Eigen::Vector3d(0.045, 0.01 - 0.012 * close, 0.02);
  scene.push_back(ScenePrimitive::capsule(in_box(thumb_base.x(), thumb_base.y(), thumb_base.z()),
                                          in_box(thumb_tip.x(), thumb_tip.y(), thumb_tip.z()), 0.009,
                                          SceneLabel::kHand));
  for (auto& p : scene)
    if (p.label == SceneLabel::kHand) p.albedo_bgr = kSkinBgr;
  return scene;
}

}  // namespace hoi
