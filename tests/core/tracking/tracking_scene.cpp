#include "core/tracking/tracking_scene.h"

#include "hand/hand_mesh.h"
#include "synth/mesh_renderer.h"

namespace hoi::test {

RenderedFrame renderTrackingScene(const PinholeIntrinsics& camera, const HandModel* hand, const HandPose& theta,
                                  const ObjectShape& object, const Eigen::Isometry3d& object_pose, double table_y_m) {
  std::vector<MeshInstance> instances;
  instances.reserve(4);
  // A wall far behind, as in a room: rays past the object end somewhere and carve free space.
  TriangleMesh wall;
  wall.vertices = {{-2, -2, 1.2}, {2, -2, 1.2}, {2, 2, 1.2}, {-2, 2, 1.2}};
  wall.faces = {{0, 1, 2}, {0, 2, 3}};
  instances.push_back({&wall, nullptr, Eigen::Isometry3d::Identity(), SceneLabel::kBackground, {0.5, 0.5, 0.5}});
  TriangleMesh table;
  if (table_y_m > 0) {
    table.vertices = {{-1, table_y_m, 0.1}, {1, table_y_m, 0.1}, {1, table_y_m, 1.5}, {-1, table_y_m, 1.5}};
    table.faces = {{0, 1, 2}, {0, 2, 3}};
    instances.push_back({&table, nullptr, Eigen::Isometry3d::Identity(), SceneLabel::kBackground, {0.55, 0.6, 0.65}});
  }
  const auto object_normals = object.mesh().vertexNormals();
  instances.push_back({&object.mesh(), &object_normals, object_pose, SceneLabel::kObject, {0.8, 0.35, 0.1}});
  HandSurfaceMesh hand_mesh;
  if (hand) {
    hand_mesh = tessellateHand(*hand, hand->pose(theta));
    instances.push_back({&hand_mesh.mesh, &hand_mesh.normals, Eigen::Isometry3d::Identity(), SceneLabel::kHand, {0.55, 0.67, 0.9}});
  }
  const MeshRenderedView view = renderMeshes(instances, camera, Eigen::Isometry3d::Identity(), MeshRenderOptions());
  RenderedFrame frame;
  frame.depth_m = view.depth_m;
  frame.labels = view.labels;
  frame.colour = view.color;
  frame.classes = cv::Mat(view.labels.size(), CV_8UC1, cv::Scalar(0));
  for (int v = 0; v < view.labels.rows; ++v)
    for (int u = 0; u < view.labels.cols; ++u) {
      if (view.depth_m.at<float>(v, u) <= 0) continue;
      const auto label = static_cast<SceneLabel>(view.labels.at<std::uint8_t>(v, u));
      frame.classes.at<std::uint8_t>(v, u) = static_cast<std::uint8_t>(
          label == SceneLabel::kObject ? PixelClass::kObject : label == SceneLabel::kHand ? PixelClass::kHand : PixelClass::kBackground);
    }
  return frame;
}

void fuseTurningObject(TsdfVolume& volume, const PinholeIntrinsics& camera, const ObjectShape& object,
                       const Eigen::Isometry3d& W0, int views) {
  for (int k = 0; k < views; ++k) {
    Eigen::Isometry3d W = W0;
    W.rotate(Eigen::AngleAxisd(2.0 * M_PI * k / views, Eigen::Vector3d::UnitY()));
    const RenderedFrame frame = renderTrackingScene(camera, nullptr, HandPose::Zero(), object, W, 0.0);
    volume.integrate(frame.depth_m, frame.classes, camera, W);
  }
}

}  // namespace hoi::test
