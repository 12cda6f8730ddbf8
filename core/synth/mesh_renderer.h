#pragma once
// Z-buffered software rasteriser for triangle meshes: depth along the optical axis (perspective
// correct), per-pixel label, camera-frame normal and Lambert-shaded colour. Used for generated
// sequences (hand sphere-mesh, object models, recorded meshes); hand and object occlude each other.
#include <Eigen/Geometry>
#include <opencv2/core/mat.hpp>
#include <vector>

#include "geometry/camera.h"
#include "geometry/triangle_mesh.h"
#include "synth/primitive_scene.h"

namespace hoi {

struct MeshInstance {
  const TriangleMesh* mesh = nullptr;
  const std::vector<Eigen::Vector3d>* vertex_normals = nullptr;  // optional, mesh frame
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();        // scene from mesh
  SceneLabel label = SceneLabel::kObject;
  Eigen::Vector3d albedo_bgr = Eigen::Vector3d(0.5, 0.5, 0.5);
};

struct MeshRenderOptions {
  bool with_color = true;
  double near_m = 0.05;
  Eigen::Vector3d background_bgr = Eigen::Vector3d(0.45, 0.45, 0.45);
};

// Renders from a camera whose pose in the scene is scene_from_camera. RenderedView.normals holds
// camera-frame unit normals (CV_32FC3) where something was hit.
struct MeshRenderedView : RenderedView {
  cv::Mat normals;
};
MeshRenderedView renderMeshes(const std::vector<MeshInstance>& instances, const PinholeIntrinsics& camera,
                              const Eigen::Isometry3d& scene_from_camera, const MeshRenderOptions& options);

}  // namespace hoi
