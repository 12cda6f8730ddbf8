#include "synth/mesh_renderer.h"

#include <algorithm>
#include <cmath>

namespace hoi {

MeshRenderedView renderMeshes(const std::vector<MeshInstance>& instances, const PinholeIntrinsics& k,
                              const Eigen::Isometry3d& scene_from_camera, const MeshRenderOptions& options) {
  MeshRenderedView view;
  view.depth_m = cv::Mat::zeros(k.height, k.width, CV_32FC1);
  view.labels = cv::Mat::zeros(k.height, k.width, CV_8UC1);
  view.normals = cv::Mat::zeros(k.height, k.width, CV_32FC3);
  cv::Mat inverse_depth = cv::Mat::zeros(k.height, k.width, CV_32FC1);  // z-buffer on 1/z
  cv::Mat shade_index(k.height, k.width, CV_32SC1, cv::Scalar(-1));
  const Eigen::Isometry3d camera_from_scene = scene_from_camera.inverse();

  for (size_t m = 0; m < instances.size(); ++m) {
    const MeshInstance& inst = instances[m];
    const TriangleMesh& mesh = *inst.mesh;
    const Eigen::Isometry3d camera_from_mesh = camera_from_scene * inst.pose;
    std::vector<Eigen::Vector3d> cam(mesh.vertices.size());
    for (size_t v = 0; v < cam.size(); ++v) cam[v] = camera_from_mesh * mesh.vertices[v];
    std::vector<Eigen::Vector3d> cam_normals;
    if (inst.vertex_normals) {
      cam_normals.resize(cam.size());
      for (size_t v = 0; v < cam.size(); ++v) cam_normals[v] = camera_from_mesh.linear() * (*inst.vertex_normals)[v];
    }
    for (const auto& f : mesh.faces) {
      const Eigen::Vector3d& a = cam[f[0]];
      const Eigen::Vector3d& b = cam[f[1]];
      const Eigen::Vector3d& c = cam[f[2]];
      if (a.z() < options.near_m || b.z() < options.near_m || c.z() < options.near_m) continue;
      const Eigen::Vector3d face_normal = (b - a).cross(c - a).normalized();
      // Pixel coordinates.
      const double ua = k.fx * a.x() / a.z() + k.cx, va = k.fy * a.y() / a.z() + k.cy;
      const double ub = k.fx * b.x() / b.z() + k.cx, vb = k.fy * b.y() / b.z() + k.cy;
      const double uc = k.fx * c.x() / c.z() + k.cx, vc = k.fy * c.y() / c.z() + k.cy;
      const double area = (ub - ua) * (vc - va) - (vb - va) * (uc - ua);
      if (std::abs(area) < 1e-12) continue;
      // Pixel (u, v) is sampled at its centre, which is (u, v) in the camera's convention.
      const int u0 = std::max(0, static_cast<int>(std::ceil(std::min({ua, ub, uc}))));
      const int u1 = std::min(k.width - 1, static_cast<int>(std::floor(std::max({ua, ub, uc}))));
      const int v0 = std::max(0, static_cast<int>(std::ceil(std::min({va, vb, vc}))));
      const int v1 = std::min(k.height - 1, static_cast<int>(std::floor(std::max({va, vb, vc}))));
      for (int v = v0; v <= v1; ++v) {
        for (int u = u0; u <= u1; ++u) {
          const double px = u, py = v;
          const double w0 = ((ub - px) * (vc - py) - (vb - py) * (uc - px)) / area;
          const double w1 = ((uc - px) * (va - py) - (vc - py) * (ua - px)) / area;
          const double w2 = 1.0 - w0 - w1;
          if (w0 < 0 || w1 < 0 || w2 < 0) continue;
          // 1/z is affine in screen space: perspective-correct depth.
          const double iz = w0 / a.z() + w1 / b.z() + w2 / c.z();
          float& best = inverse_depth.at<float>(v, u);
          if (iz <= best) continue;
          best = static_cast<float>(iz);
          const double z = 1.0 / iz;
          view.depth_m.at<float>(v, u) = static_cast<float>(z);
          view.labels.at<uint8_t>(v, u) = static_cast<uint8_t>(inst.label);
          Eigen::Vector3d n = face_normal;
          if (!cam_normals.empty()) {
            n = (w0 / a.z() * cam_normals[f[0]] + w1 / b.z() * cam_normals[f[1]] + w2 / c.z() * cam_normals[f[2]]) * z;
            const double len = n.norm();
            n = len > 0 ? Eigen::Vector3d(n / len) : face_normal;
          }
          view.normals.at<cv::Vec3f>(v, u) = cv::Vec3f(float(n.x()), float(n.y()), float(n.z()));
          shade_index.at<int>(v, u) = static_cast<int>(m);
        }
      }
    }
  }
  if (options.with_color) {
    view.color = cv::Mat(k.height, k.width, CV_8UC3);
    for (int v = 0; v < k.height; ++v)
      for (int u = 0; u < k.width; ++u) {
        const int m = shade_index.at<int>(v, u);
        Eigen::Vector3d bgr = options.background_bgr;
        if (m >= 0) {
          // Headlight Lambert shading plus ambient light.
          const cv::Vec3f n = view.normals.at<cv::Vec3f>(v, u);
          const Eigen::Vector3d ray = k.rayThrough(u, v);
          const double lambert = std::abs(ray.dot(Eigen::Vector3d(n[0], n[1], n[2])));
          bgr = instances[m].albedo_bgr * (0.3 + 0.7 * lambert);
        }
        cv::Vec3b& out = view.color.at<cv::Vec3b>(v, u);
        for (int ch = 0; ch < 3; ++ch) out[ch] = static_cast<uint8_t>(std::clamp(bgr[ch] * 255.0, 0.0, 255.0));
      }
  }
  return view;
}

}  // namespace hoi
