#include "geometry/camera.h"

#include <cmath>

#include "geometry/rigid_transform.h"
#include "base/error.h"

namespace hoi {
namespace {
void requirePositiveFinite(double value, const std::string& field) {
  if (!std::isfinite(value) || value <= 0.0)
    throw InputError(field, "must be a positive finite number, got " + std::to_string(value));
}
}  // namespace

void PinholeIntrinsics::validate(const std::string& field_prefix) const {
  if (width <= 0 || width > 16384)
    throw InputError(field_prefix + ".width", "must be in 1..16384, got " + std::to_string(width));
  if (height <= 0 || height > 16384)
    throw InputError(field_prefix + ".height",
                     "must be in 1..16384, got " + std::to_string(height));
  requirePositiveFinite(fx, field_prefix + ".fx");
  requirePositiveFinite(fy, field_prefix + ".fy");
  if (!std::isfinite(cx) || cx < -width || cx > 2.0 * width)
    throw InputError(field_prefix + ".cx", "is far outside the image, got " + std::to_string(cx));
  if (!std::isfinite(cy) || cy < -height || cy > 2.0 * height)
    throw InputError(field_prefix + ".cy", "is far outside the image, got " + std::to_string(cy));
}

Eigen::Vector2d PinholeIntrinsics::project(const Eigen::Vector3d& p) const {
  return {fx * p.x() / p.z() + cx, fy * p.y() / p.z() + cy};
}

Eigen::Vector3d PinholeIntrinsics::backProject(double u, double v, double depth_m) const {
  return {(u - cx) / fx * depth_m, (v - cy) / fy * depth_m, depth_m};
}

Eigen::Vector3d PinholeIntrinsics::rayThrough(double u, double v) const {
  return Eigen::Vector3d((u - cx) / fx, (v - cy) / fy, 1.0).normalized();
}

bool PinholeIntrinsics::contains(const Eigen::Vector2d& pixel) const {
  return pixel.x() >= 0.0 && pixel.y() >= 0.0 && pixel.x() < width && pixel.y() < height;
}

PinholeIntrinsics PinholeIntrinsics::scaled(double s) const {
  PinholeIntrinsics out = *this;
  out.width = static_cast<int>(std::lround(width * s));
  out.height = static_cast<int>(std::lround(height * s));
  out.fx = fx * s;
  out.fy = fy * s;
  // Pixel centres: continuous coordinate c maps to (c + 0.5) * s - 0.5.
  out.cx = (cx + 0.5) * s - 0.5;
  out.cy = (cy + 0.5) * s - 0.5;
  return out;
}

void RgbdCameraRig::validate() const {
  depth.validate("depth");
  if (color) color->validate("color");
  validateRigid(depth_to_color, "depth_to_color");
}

Eigen::Vector2d RgbdCameraRig::projectToColor(const Eigen::Vector3d& p) const {
  if (!color) throw InputError("color", "the sequence has no colour camera");
  return color->project(depth_to_color * p);
}

}  // namespace hoi
