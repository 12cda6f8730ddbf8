#include "synth/primitive_scene.h"

#include <cmath>
#include <algorithm>
#include <limits>

namespace hoi {
namespace {

using Vec3 = Eigen::Vector3d;
constexpr double kNoHit = std::numeric_limits<double>::infinity();

// Ray-sphere: smallest root of |o + t d - c|^2 = r^2 above t_min.
double intersectSphere(const Vec3& o, const Vec3& d, const Vec3& c, double r, double t_min, Vec3* n) {
  const Vec3 oc = o - c;
  const double b = oc.dot(d);
  const double disc = b * b - (oc.squaredNorm() - r * r);
  if (disc < 0.0) return kNoHit;
  const double s = std::sqrt(disc);
  double t = -b - s;
  if (t <= t_min) t = -b + s;
  if (t <= t_min) return kNoHit;
  *n = (o + t * d - c) / r;
  return t;
}

// Ray-capsule: the infinite cylinder around segment a-b clipped to the segment, plus end caps.
double intersectCapsule(const Vec3& o, const Vec3& d, const Vec3& a, const Vec3& b, double r,
                        double t_min, Vec3* n) {
  const Vec3 ba = b - a;
  const double len2 = ba.squaredNorm();
  double best = kNoHit;
  Vec3 best_n = Vec3::Zero();
  if (len2 > 1e-18) {
    const Vec3 axis = ba / std::sqrt(len2);
    const Vec3 oa = o - a;
    const Vec3 d_perp = d - d.dot(axis) * axis;
    const Vec3 oa_perp = oa - oa.dot(axis) * axis;
    const double qa = d_perp.squaredNorm();
    if (qa > 1e-18) {
      const double qb = d_perp.dot(oa_perp);
      const double qc = oa_perp.squaredNorm() - r * r;
      const double disc = qb * qb - qa * qc;
      if (disc >= 0.0) {
        const double s = std::sqrt(disc);
        for (double t : {(-qb - s) / qa, (-qb + s) / qa}) {
          if (t <= t_min || t >= best) continue;
          const Vec3 p = o + t * d;
          const double h = (p - a).dot(axis);
          if (h < 0.0 || h * h > len2) continue;
          best = t;
          best_n = (p - a - h * axis) / r;
        }
      }
    }
  }
  Vec3 cap_n = Vec3::Zero();
  for (const Vec3* centre : {&a, &b}) {
    const double t = intersectSphere(o, d, *centre, r, t_min, &cap_n);
    if (t < best) {
      best = t;
      best_n = cap_n;
    }
  }
  if (best < kNoHit) *n = best_n;
  return best;
}

// Ray-oriented box by the slab method in the box frame.
double intersectBox(const Vec3& o, const Vec3& d, const Eigen::Isometry3d& pose, const Vec3& half,
                    double t_min, Vec3* n) {
  const Eigen::Matrix3d rt = pose.linear().transpose();
  const Vec3 ol = rt * (o - pose.translation());
  const Vec3 dl = rt * d;
  double t_near = -kNoHit, t_far = kNoHit;
  int axis_near = -1, axis_far = -1;
  for (int i = 0; i < 3; ++i) {
    if (std::abs(dl[i]) < 1e-15) {
      if (std::abs(ol[i]) > half[i]) return kNoHit;
      continue;
    }
    double t1 = (-half[i] - ol[i]) / dl[i];
    double t2 = (half[i] - ol[i]) / dl[i];
    if (t1 > t2) std::swap(t1, t2);
    if (t1 > t_near) { t_near = t1; axis_near = i; }
    if (t2 < t_far) { t_far = t2; axis_far = i; }
    if (t_near > t_far) return kNoHit;
  }
  double t = t_near;
  int axis = axis_near;
  if (t <= t_min) { t = t_far; axis = axis_far; }
  if (t <= t_min || axis < 0) return kNoHit;
  const Vec3 p = ol + t * dl;
  Vec3 nl = Vec3::Zero();
  nl[axis] = p[axis] > 0 ? 1.0 : -1.0;
  *n = pose.linear() * nl;
  return t;
}

double intersectPlane(const Vec3& o, const Vec3& d, const Vec3& p, const Vec3& normal, double t_min,
                      Vec3* n) {
  const double denom = normal.dot(d);
  if (std::abs(denom) < 1e-15) return kNoHit;
  const double t = (p - o).dot(normal) / denom;
  if (t <= t_min) return kNoHit;
  *n = normal;
  return t;
}

template <typename Shade>
RenderedView render(const std::vector<ScenePrimitive>& scene, const PinholeIntrinsics& k,
                    const Eigen::Isometry3d& scene_from_camera, bool with_color, Shade shade) {
  RenderedView view;
  view.depth_m = cv::Mat::zeros(k.height, k.width, CV_32FC1);
  view.labels = cv::Mat::zeros(k.height, k.width, CV_8UC1);
  if (with_color) view.color = cv::Mat::zeros(k.height, k.width, CV_8UC3);
  const Vec3 origin = scene_from_camera.translation();
  const Eigen::Matrix3d rotation = scene_from_camera.linear();
  for (int v = 0; v < k.height; ++v) {
    for (int u = 0; u < k.width; ++u) {
      const Vec3 ray_camera((u - k.cx) / k.fx, (v - k.cy) / k.fy, 1.0);
      const double ray_length = ray_camera.norm();
      const Vec3 direction = rotation * (ray_camera / ray_length);
      const RayHit hit = castRay(scene, origin, direction);
      if (hit.primitive < 0) continue;
      // z along the optical axis = t / |ray with z = 1|.
      view.depth_m.at<float>(v, u) = static_cast<float>(hit.t / ray_length);
      const ScenePrimitive& primitive = scene[hit.primitive];
      view.labels.at<uint8_t>(v, u) = static_cast<uint8_t>(primitive.label);
      if (with_color) view.color.at<cv::Vec3b>(v, u) = shade(primitive, hit, direction);
    }
  }
  return view;
}

}  // namespace

ScenePrimitive ScenePrimitive::sphere(const Vec3& centre, double radius, SceneLabel label) {
  ScenePrimitive p;
  p.shape = Shape::kSphere;
  p.a = centre;
  p.radius = radius;
  p.label = label;
  return p;
}

ScenePrimitive ScenePrimitive::capsule(const Vec3& a, const Vec3& b, double radius, SceneLabel label) {
  ScenePrimitive p;
  p.shape = Shape::kCapsule;
  p.a = a;
  p.b = b;
  p.radius = radius;
  p.label = label;
  return p;
}

ScenePrimitive ScenePrimitive::box(const Eigen::Isometry3d& pose, const Vec3& half_extents,
                                   SceneLabel label) {
  ScenePrimitive p;
  p.shape = Shape::kBox;
  p.pose = pose;
  p.half_extents = half_extents;
  p.label = label;
  return p;
}

ScenePrimitive ScenePrimitive::plane(const Vec3& point, const Vec3& normal, SceneLabel label) {
  ScenePrimitive p;
  p.shape = Shape::kPlane;
  p.a = point;
  p.b = normal.normalized();
  p.label = label;
  return p;
}

RayHit castRay(const std::vector<ScenePrimitive>& scene, const Vec3& origin, const Vec3& direction,
               double t_min) {
  RayHit best;
  best.t = kNoHit;
  Vec3 n = Vec3::Zero();
  for (size_t i = 0; i < scene.size(); ++i) {
    const ScenePrimitive& p = scene[i];
    double t = kNoHit;
    switch (p.shape) {
      case ScenePrimitive::Shape::kSphere:
        t = intersectSphere(origin, direction, p.a, p.radius, t_min, &n);
        break;
      case ScenePrimitive::Shape::kCapsule:
        t = intersectCapsule(origin, direction, p.a, p.b, p.radius, t_min, &n);
        break;
      case ScenePrimitive::Shape::kBox:
        t = intersectBox(origin, direction, p.pose, p.half_extents, t_min, &n);
        break;
      case ScenePrimitive::Shape::kPlane:
        t = intersectPlane(origin, direction, p.a, p.b, t_min, &n);
        break;
    }
    if (t < best.t) {
      best.t = t;
      best.normal = n;
      best.primitive = static_cast<int>(i);
    }
  }
  if (best.primitive < 0) best.t = 0.0;
  return best;
}

RenderedView renderDepth(const std::vector<ScenePrimitive>& scene, const PinholeIntrinsics& camera,
                         const Eigen::Isometry3d& scene_from_camera) {
  return render(scene, camera, scene_from_camera, false,
                [](const ScenePrimitive&, const RayHit&, const Vec3&) { return cv::Vec3b(); });
}

RenderedView renderColor(const std::vector<ScenePrimitive>& scene, const PinholeIntrinsics& camera,
                         const Eigen::Isometry3d& scene_from_camera) {
  // Lambertian shading with a headlight plus ambient light.
  return render(scene, camera, scene_from_camera, true,
                [](const ScenePrimitive& p, const RayHit& hit, const Vec3& direction) {
                  const double lambert = std::abs(hit.normal.dot(direction));
                  const double intensity = 0.25 + 0.75 * lambert;
                  cv::Vec3b out;
                  for (int c = 0; c < 3; ++c)
                    out[c] = static_cast<uint8_t>(std::clamp(p.albedo_bgr[c] * intensity * 255.0, 0.0, 255.0));
                  return out;
                });
}

cv::Mat quantizeDepth(const cv::Mat& depth_m, double depth_scale_m) {
  cv::Mat raw(depth_m.size(), CV_16UC1);
  for (int v = 0; v < depth_m.rows; ++v) {
    const float* src = depth_m.ptr<float>(v);
    uint16_t* dst = raw.ptr<uint16_t>(v);
    for (int u = 0; u < depth_m.cols; ++u) {
      const double units = std::round(src[u] / depth_scale_m);
      dst[u] = (src[u] > 0.0f && units <= 65535.0) ? static_cast<uint16_t>(units) : 0;
    }
  }
  return raw;
}

}  // namespace hoi
