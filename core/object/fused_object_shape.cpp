#include "object/fused_object_shape.h"

#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_types.h>

#include "base/error.h"

namespace hoi {
namespace {

class FusedObjectShape : public ObjectShape {
 public:
  FusedObjectShape(TriangleMesh surface, double spacing, std::string name)
      : mesh_(std::move(surface)), name_(std::move(name)), near_band_m_(1.5 * spacing) {
    if (mesh_.empty()) throw InputError("object model " + name_, "has no surface yet", "fuse more frames before the physics starts");
    mesh_.validate(name_);
    normals_ = mesh_.vertexNormals();
    auto cloud = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
    cloud->reserve(mesh_.vertices.size());
    for (const auto& v : mesh_.vertices) cloud->push_back(pcl::PointXYZ(float(v.x()), float(v.y()), float(v.z())));
    tree_.setInputCloud(cloud);
  }
  std::string name() const override { return name_; }
  DistanceQuery distanceQuery() const override { return {DistanceQuery::kNearestVertex}; }
  double signedDistance(const Eigen::Vector3d& p) const override {
    std::vector<int> nearest(1);
    std::vector<float> squared(1);
    if (tree_.nearestKSearch(pcl::PointXYZ(float(p.x()), float(p.y()), float(p.z())), 1, nearest, squared) < 1)
      return std::numeric_limits<double>::infinity();
    const Eigen::Vector3d offset = p - mesh_.vertices[nearest[0]];
    const double along_normal = normals_[nearest[0]].dot(offset);
    const double distance = offset.norm();
    if (distance <= near_band_m_) return along_normal;
    return along_normal >= 0.0 ? distance : -distance;
  }
  const TriangleMesh& mesh() const override { return mesh_; }

 private:
  TriangleMesh mesh_;
  std::vector<Eigen::Vector3d> normals_;
  std::string name_;
  double near_band_m_;
  pcl::KdTreeFLANN<pcl::PointXYZ> tree_;
};

}  // namespace

std::unique_ptr<ObjectShape> makeFusedObjectShape(TriangleMesh surface, double mesh_spacing_m, std::string name) {
  return std::make_unique<FusedObjectShape>(std::move(surface), mesh_spacing_m, std::move(name));
}

}  // namespace hoi
