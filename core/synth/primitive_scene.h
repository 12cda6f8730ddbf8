#pragma once
// A scene of analytic primitives (spheres, capsules, boxes, planes) and an exact ray-casting
// renderer for depth and shaded colour. Hand and object occlude each other through a per-ray
// nearest hit (a z-buffer without rasterisation error).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <opencv2/core/mat.hpp>
#include <vector>

#include "geometry/camera.h"

namespace hoi {

enum class SceneLabel : uint8_t { kBackground = 0, kHand = 1, kObject = 2 };

struct ScenePrimitive {
  enum class Shape { kSphere, kCapsule, kBox, kPlane };
  Shape shape = Shape::kSphere;
  // Sphere: centre a, radius. Capsule: segment a-b, radius. Plane: point a, normal b.
  Eigen::Vector3d a = Eigen::Vector3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  double radius = 0.0;
  // Box: pose (scene_from_box) and half extents.
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  Eigen::Vector3d half_extents = Eigen::Vector3d::Zero();
  SceneLabel label = SceneLabel::kBackground;
  Eigen::Vector3d albedo_bgr = Eigen::Vector3d(0.5, 0.5, 0.5);  // 0..1 per channel

  static ScenePrimitive sphere(const Eigen::Vector3d& centre, double radius, SceneLabel label);
  static ScenePrimitive capsule(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double radius,
                                SceneLabel label);
  static ScenePrimitive box(const Eigen::Isometry3d& pose, const Eigen::Vector3d& half_extents,
                            SceneLabel label);
  static ScenePrimitive plane(const Eigen::Vector3d& point, const Eigen::Vector3d& normal,
                              SceneLabel label);
};

struct RayHit {
  double t = 0.0;  // ray parameter (distance along a unit direction)
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
  int primitive = -1;
};

// Nearest intersection with t > t_min of a unit-direction ray, or primitive = -1.
RayHit castRay(const std::vector<ScenePrimitive>& scene, const Eigen::Vector3d& origin,
               const Eigen::Vector3d& direction, double t_min = 1e-6);

struct RenderedView {
  cv::Mat depth_m;  // CV_32FC1, z along the optical axis, 0 where nothing was hit
  cv::Mat labels;   // CV_8UC1 SceneLabel per pixel
  cv::Mat color;    // CV_8UC3 BGR (filled by renderColor only)
};

// Renders the scene (given in the depth-camera frame) from a camera whose pose in the scene
// is scene_from_camera.
RenderedView renderDepth(const std::vector<ScenePrimitive>& scene, const PinholeIntrinsics& camera,
                         const Eigen::Isometry3d& scene_from_camera = Eigen::Isometry3d::Identity());
RenderedView renderColor(const std::vector<ScenePrimitive>& scene, const PinholeIntrinsics& camera,
                         const Eigen::Isometry3d& scene_from_camera = Eigen::Isometry3d::Identity());

// Metres -> raw 16-bit units (rounded), 0 stays 0, out of range saturates to 0 (no data).
cv::Mat quantizeDepth(const cv::Mat& depth_m, double depth_scale_m);

}  // namespace hoi
