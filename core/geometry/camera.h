#pragma once
// Pinhole camera model and the depth/colour camera pair of an RGB-D sensor.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>
#include <string>

namespace hoi {

// Pinhole intrinsics in pixels, no distortion (SR300 and Kinect streams are rectified).
struct PinholeIntrinsics {
  int width = 0;
  int height = 0;
  double fx = 0.0;
  double fy = 0.0;
  double cx = 0.0;
  double cy = 0.0;

  // Throws InputError naming `field_prefix`.field when a value is out of range.
  void validate(const std::string& field_prefix) const;

  // Camera-frame point (metres) -> pixel (u right, v down). Requires z > 0.
  Eigen::Vector2d project(const Eigen::Vector3d& point_camera) const;
  // Pixel (u, v) at depth z (metres along the optical axis) -> camera-frame point.
  Eigen::Vector3d backProject(double u, double v, double depth_m) const;
  // Camera-frame unit ray direction through pixel (u, v) with z = 1 scaling.
  Eigen::Vector3d rayThrough(double u, double v) const;
  bool contains(const Eigen::Vector2d& pixel) const;
  // Intrinsics of the same camera at a different resolution (scale factor s on both axes).
  PinholeIntrinsics scaled(double s) const;
};

// The two cameras of an RGB-D sensor. The depth camera frame is the "camera frame" of the project.
struct RgbdCameraRig {
  PinholeIntrinsics depth;
  std::optional<PinholeIntrinsics> color;
  // Rigid transform taking depth-camera coordinates to colour-camera coordinates.
  Eigen::Isometry3d depth_to_color = Eigen::Isometry3d::Identity();

  void validate() const;
  // Depth-camera point -> colour image pixel. Requires a colour camera.
  Eigen::Vector2d projectToColor(const Eigen::Vector3d& point_depth_camera) const;
};

}  // namespace hoi
