#include "object/tsdf_volume.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <unordered_map>

#include "base/error.h"
#include "base/state_stream.h"
#include "base/option_fields.h"

namespace hoi {

void TsdfOptions::validate() const {
  checkOptionRanges(*this);
  if (truncation_m < 1.5 * voxelSizeM())
    throw InputError("tsdf.truncation_m", "is below 1.5 voxels (" + std::to_string(1.5 * voxelSizeM()) + " m)",
                     "raise it or the resolution");
}

TsdfVolume::TsdfVolume(TsdfOptions options, const Eigen::Vector3d& centre_canonical) : options_(options) {
  options_.validate();
  n_ = static_cast<size_t>(options_.resolution);
  voxel_size_ = options_.voxelSizeM();
  origin_ = centre_canonical - Eigen::Vector3d::Constant(0.5 * voxel_size_ * (options_.resolution - 1));
  tsdf_.assign(n_ * n_ * n_, static_cast<float>(options_.truncation_m));
  weight_.assign(n_ * n_ * n_, 0.0f);
  hidden_.assign(n_ * n_ * n_, 0);
}

void TsdfVolume::fillFromSignedDistance(const std::function<double(const Eigen::Vector3d&)>& signed_distance) {
  const int n = static_cast<int>(n_), block = 4;
  const float truncation = static_cast<float>(options_.truncation_m);
  const double reach = options_.truncation_m + std::sqrt(3.0) * 0.5 * block * voxel_size_;
  auto centreOf = [&](double x, double y, double z) { return Eigen::Vector3d(origin_ + voxel_size_ * Eigen::Vector3d(x, y, z)); };
  for (int bz = 0; bz < n; bz += block)
    for (int by = 0; by < n; by += block)
      for (int bx = 0; bx < n; bx += block) {
        const int ex = std::min(n, bx + block), ey = std::min(n, by + block), ez = std::min(n, bz + block);
        const double at_centre = signed_distance(centreOf(0.5 * (bx + ex - 1), 0.5 * (by + ey - 1), 0.5 * (bz + ez - 1)));
        const bool far = std::abs(at_centre) >= reach;
        for (int z = bz; z < ez; ++z)
          for (int y = by; y < ey; ++y)
            for (int x = bx; x < ex; ++x) {
              const double d = far ? at_centre : signed_distance(centreOf(x, y, z));
              const size_t i = index(x, y, z);
              const bool border = x == 0 || y == 0 || z == 0 || x == n - 1 || y == n - 1 || z == n - 1;
              if (border && d <= 0.0)
                throw InputError("object model", "reaches the border of the TSDF volume (" + std::to_string(options_.volume_size_m) + " m)",
                                 "raise tsdf.volume_size_m or check the model's units (metres)");
              tsdf_[i] = std::clamp(static_cast<float>(d), -truncation, truncation);
              weight_[i] = static_cast<float>(options_.max_weight);
              hidden_[i] = 0;
            }
      }
  integrated_frames_ = 1;
}

void TsdfVolume::integrate(const cv::Mat& depth_m, const cv::Mat& pixel_classes, const PinholeIntrinsics& intrinsics,
                           const Eigen::Isometry3d& camera_from_object) {
  integrate(depth_m, pixel_classes, intrinsics, camera_from_object, nullptr);
}

void TsdfVolume::integrate(const cv::Mat& depth_m, const cv::Mat& pixel_classes, const PinholeIntrinsics& intrinsics,
                           const Eigen::Isometry3d& camera_from_object,
                           const std::function<Eigen::Vector3d(const Eigen::Vector3d&)>& deform) {
  if (depth_m.type() != CV_32FC1 || pixel_classes.type() != CV_8UC1 || depth_m.size() != pixel_classes.size() ||
      depth_m.cols != intrinsics.width || depth_m.rows != intrinsics.height)
    throw InputError("TSDF integration", "needs a CV_32FC1 depth map and a CV_8UC1 class map of the camera's size");
  if (!camera_from_object.matrix().allFinite()) throw InputError("object pose W", "holds NaN or infinity", "check the tracker's input");
  const Eigen::Matrix3f rotation = camera_from_object.linear().cast<float>();
  const Eigen::Vector3f translation = camera_from_object.translation().cast<float>();
  const float truncation = static_cast<float>(options_.truncation_m);
  const float max_weight = static_cast<float>(options_.max_weight);
  const float hidden_depth = static_cast<float>(options_.hidden_depth_m);
  const float width_limit = static_cast<float>(intrinsics.width) - 0.5f, height_limit = static_cast<float>(intrinsics.height) - 0.5f;
  const float fx = static_cast<float>(intrinsics.fx), fy = static_cast<float>(intrinsics.fy);
  const float cx = static_cast<float>(intrinsics.cx), cy = static_cast<float>(intrinsics.cy);
  const float voxel = static_cast<float>(voxel_size_);
  const Eigen::Vector3f origin = origin_.cast<float>();
  const Eigen::Vector3f step_x = rotation.col(0) * voxel;
  const int n = static_cast<int>(n_);
  // D(x) - x on a lattice every kDeformStepVoxels voxels (it reaches one step past the last voxel).
  const int step = kDeformStepVoxels, lattice = n / step + 2;
  std::vector<Eigen::Vector3f> displacement;
  if (deform) {
    displacement.resize(static_cast<size_t>(lattice) * lattice * lattice);
#pragma omp parallel for schedule(dynamic, 1)
    for (int c = 0; c < lattice; ++c)
      for (int b = 0; b < lattice; ++b)
        for (int a = 0; a < lattice; ++a) {
          const Eigen::Vector3d x = origin_ + voxel_size_ * step * Eigen::Vector3d(a, b, c);
          displacement[a + lattice * (b + static_cast<size_t>(lattice) * c)] = (deform(x) - x).cast<float>();
        }
  }
  auto displaced = [&](int x, int y, int z) {
    const int a = x / step, b = y / step, c = z / step;
    const float fa = float(x % step) / step, fb = float(y % step) / step, fc = float(z % step) / step;
    auto at = [&](int i, int j, int k) -> const Eigen::Vector3f& {
      return displacement[(a + i) + lattice * ((b + j) + static_cast<size_t>(lattice) * (c + k))];
    };
    const Eigen::Vector3f d = (1 - fc) * ((1 - fb) * ((1 - fa) * at(0, 0, 0) + fa * at(1, 0, 0)) + fb * ((1 - fa) * at(0, 1, 0) + fa * at(1, 1, 0))) +
                              fc * ((1 - fb) * ((1 - fa) * at(0, 0, 1) + fa * at(1, 0, 1)) + fb * ((1 - fa) * at(0, 1, 1) + fa * at(1, 1, 1)));
    return Eigen::Vector3f(origin + voxel * Eigen::Vector3f(x, y, z) + d);
  };

#pragma omp parallel for schedule(dynamic, 4)
  for (int z = 0; z < n; ++z) {
    for (int y = 0; y < n; ++y) {
      Eigen::Vector3f camera = rotation * (origin + Eigen::Vector3f(0.0f, y * voxel, z * voxel)) + translation;
      size_t i = index(0, y, z);
      for (int x = 0; x < n; ++x, ++i, camera += step_x) {
        if (deform) camera = rotation * displaced(x, y, z) + translation;
        if (camera.z() <= 1e-3f) continue;
        const float inverse_z = 1.0f / camera.z();
        const float pu = fx * camera.x() * inverse_z + cx, pv = fy * camera.y() * inverse_z + cy;
        if (!(pu >= -0.5f && pv >= -0.5f && pu < width_limit && pv < height_limit)) continue;
        const int u = static_cast<int>(pu + 0.5f), v = static_cast<int>(pv + 0.5f);
        const float depth = depth_m.ptr<float>(v)[u];
        const auto pixel_class = static_cast<PixelClass>(pixel_classes.ptr<std::uint8_t>(v)[u]);
        if (depth <= 0.0f || pixel_class == PixelClass::kInvalid) continue;
        const float sdf = depth - camera.z();  // projective distance, positive in front of the surface
        float value;
        switch (pixel_class) {
          case PixelClass::kObject:
            if (sdf < -truncation) {  // behind the seen surface: unknown, perhaps the object's hidden part
              if (sdf >= -hidden_depth) hidden_[i] = 1;
              continue;
            }
            value = std::min(sdf, truncation);
            break;
          case PixelClass::kBackground:
            value = truncation;  // in front of, on or inside the table or wall: not the object
            break;
          default:  // the hand or the arm: free in front of it, unknown behind it
            if (sdf <= truncation) continue;
            value = truncation;
            break;
        }
        const float w = weight_[i];
        tsdf_[i] = (tsdf_[i] * w + value) / (w + 1.0f);
        weight_[i] = std::min(w + 1.0f, max_weight);
      }
    }
  }
  ++integrated_frames_;
}

bool TsdfVolume::interpolate(const Eigen::Vector3f& p, bool observed_only, float* d) const {
  const Eigen::Vector3f g = (p - origin_.cast<float>()) / static_cast<float>(voxel_size_);
  const int x0 = static_cast<int>(std::floor(g.x())), y0 = static_cast<int>(std::floor(g.y())),
            z0 = static_cast<int>(std::floor(g.z()));
  const int n = static_cast<int>(n_);
  if (x0 < 0 || y0 < 0 || z0 < 0 || x0 >= n - 1 || y0 >= n - 1 || z0 >= n - 1) return false;
  const float fx = g.x() - x0, fy = g.y() - y0, fz = g.z() - z0;
  float value = 0.0f;
  for (int k = 0; k < 8; ++k) {
    const int dx = k & 1, dy = (k >> 1) & 1, dz = (k >> 2) & 1;
    const size_t i = index(x0 + dx, y0 + dy, z0 + dz);
    if (observed_only && weight_[i] <= 0.0f) return false;
    value += (dx ? fx : 1.0f - fx) * (dy ? fy : 1.0f - fy) * (dz ? fz : 1.0f - fz) *
             (observed_only ? tsdf_[i] : extractionValue(i));
  }
  *d = value;
  return true;
}

bool TsdfVolume::distance(const Eigen::Vector3f& p, float* d) const { return interpolate(p, true, d); }

bool TsdfVolume::hullDistance(const Eigen::Vector3f& p, float* d) const { return interpolate(p, false, d); }

bool TsdfVolume::distanceAndGradient(const Eigen::Vector3f& p, float* d, Eigen::Vector3f* gradient) const {
  return interpolateWithGradient(p, true, d, gradient);
}

bool TsdfVolume::hullDistanceAndGradient(const Eigen::Vector3f& p, float* d, Eigen::Vector3f* gradient) const {
  return interpolateWithGradient(p, false, d, gradient);
}

bool TsdfVolume::interpolateWithGradient(const Eigen::Vector3f& p, bool observed_only, float* d,
                                         Eigen::Vector3f* gradient) const {
  if (!interpolate(p, observed_only, d)) return false;
  const float h = 0.5f * static_cast<float>(voxel_size_);
  for (int a = 0; a < 3; ++a) {
    Eigen::Vector3f e = Eigen::Vector3f::Zero();
    e[a] = h;
    float plus, minus;
    if (!interpolate(p + e, observed_only, &plus) || !interpolate(p - e, observed_only, &minus)) return false;
    (*gradient)[a] = (plus - minus) / (2.0f * h);
  }
  return true;
}

double TsdfVolume::unseenSurfaceFraction(const TriangleMesh& mesh) const {
  if (mesh.vertices.empty()) return 0.0;
  float d;
  const auto unseen = std::count_if(mesh.vertices.begin(), mesh.vertices.end(),
                                    [&](const Eigen::Vector3d& v) { return !distance(v.cast<float>(), &d); });
  return static_cast<double>(unseen) / static_cast<double>(mesh.vertices.size());
}

float TsdfVolume::extractionValue(size_t i) const {
  if (weight_[i] > 0.0f) return tsdf_[i];
  return hidden_[i] ? -static_cast<float>(options_.truncation_m) : static_cast<float>(options_.truncation_m);
}

TriangleMesh TsdfVolume::extractSurface() const {
  const int n = static_cast<int>(n_);
  const float outside = static_cast<float>(options_.truncation_m);
  // The outermost layer counts as outside, so that a solid touching the border is closed too.
  auto value = [&](int x, int y, int z) {
    if (x == 0 || y == 0 || z == 0 || x == n - 1 || y == n - 1 || z == n - 1) return outside;
    return extractionValue(index(x, y, z));
  };
  auto position = [&](int x, int y, int z) { return Eigen::Vector3d(origin_ + voxel_size_ * Eigen::Vector3d(x, y, z)); };
  // Cube corner k sits at (k & 1, (k >> 1) & 1, (k >> 2) & 1); six tetrahedra around the diagonal 0-7.
  static const std::array<std::array<int, 4>, 6> kTetrahedra = {{
      {0, 1, 3, 7}, {0, 1, 5, 7}, {0, 2, 3, 7}, {0, 2, 6, 7}, {0, 4, 5, 7}, {0, 4, 6, 7}}};
  TriangleMesh mesh;
  std::unordered_map<std::uint64_t, int> edge_vertices;
  const std::uint64_t count = static_cast<std::uint64_t>(n_) * n_ * n_;
  std::array<std::uint64_t, 8> grid{};
  std::array<float, 8> values{};
  std::array<Eigen::Vector3d, 8> corners;
  auto edgeVertex = [&](int a, int b) {
    const std::uint64_t lo = std::min(grid[a], grid[b]), hi = std::max(grid[a], grid[b]);
    const auto [it, inserted] = edge_vertices.try_emplace(lo * count + hi, static_cast<int>(mesh.vertices.size()));
    if (inserted) {
      const double t = values[a] / (values[a] - values[b]);
      mesh.vertices.push_back(corners[a] + t * (corners[b] - corners[a]));
    }
    return it->second;
  };
  for (int z = 0; z + 1 < n; ++z)
    for (int y = 0; y + 1 < n; ++y)
      for (int x = 0; x + 1 < n; ++x) {
        bool any_inside = false, any_outside = false;
        for (int k = 0; k < 8; ++k) {
          const int cx = x + (k & 1), cy = y + ((k >> 1) & 1), cz = z + ((k >> 2) & 1);
          values[k] = value(cx, cy, cz);
          (values[k] < 0.0f ? any_inside : any_outside) = true;
        }
        if (!any_inside || !any_outside) continue;
        for (int k = 0; k < 8; ++k) {
          const int cx = x + (k & 1), cy = y + ((k >> 1) & 1), cz = z + ((k >> 2) & 1);
          grid[k] = index(cx, cy, cz);
          corners[k] = position(cx, cy, cz);
        }
        for (const auto& tet : kTetrahedra) {
          std::array<int, 4> inside{}, outside_corners{};
          int inside_count = 0, outside_count = 0;
          for (int c : tet) (values[c] < 0.0f ? inside[inside_count++] : outside_corners[outside_count++]) = c;
          if (inside_count == 0 || outside_count == 0) continue;
          Eigen::Vector3d inside_centre = Eigen::Vector3d::Zero(), outside_centre = Eigen::Vector3d::Zero();
          for (int k = 0; k < inside_count; ++k) inside_centre += corners[inside[k]] / inside_count;
          for (int k = 0; k < outside_count; ++k) outside_centre += corners[outside_corners[k]] / outside_count;
          const Eigen::Vector3d outward = outside_centre - inside_centre;
          auto addTriangle = [&](int a, int b, int c) {
            const Eigen::Vector3d normal = (mesh.vertices[b] - mesh.vertices[a]).cross(mesh.vertices[c] - mesh.vertices[a]);
            if (normal.dot(outward) < 0.0) std::swap(b, c);
            if (a != b && b != c && a != c) mesh.faces.push_back({a, b, c});
          };
          if (inside_count == 1 || outside_count == 1) {
            // One corner on its own: a triangle across its three edges.
            const bool lone_inside = inside_count == 1;
            const int lone = lone_inside ? inside[0] : outside_corners[0];
            const auto& others = lone_inside ? outside_corners : inside;
            addTriangle(edgeVertex(lone, others[0]), edgeVertex(lone, others[1]), edgeVertex(lone, others[2]));
          } else {
            // Two and two: a quad across the four edges between the pairs.
            const int a = edgeVertex(inside[0], outside_corners[0]), b = edgeVertex(inside[0], outside_corners[1]);
            const int c = edgeVertex(inside[1], outside_corners[1]), d = edgeVertex(inside[1], outside_corners[0]);
            addTriangle(a, b, c);
            addTriangle(a, c, d);
          }
        }
      }
  return mesh;
}

int TsdfVolume::observedInsideVoxelCount() const {
  int count = 0;
  for (size_t i = 0; i < tsdf_.size(); ++i) count += weight_[i] > 0.0f && tsdf_[i] < 0.0f;
  return count;
}

int TsdfVolume::observedVoxelCount() const {
  int count = 0;
  for (float w : weight_) count += w > 0.0f;
  return count;
}

void TsdfVolume::saveState(StateWriter& out) const {
  out.write(static_cast<std::uint64_t>(n_));
  out.write(voxel_size_);
  out.write(origin_);
  out.write(tsdf_);
  out.write(weight_);
  out.write(hidden_);
  out.write(integrated_frames_);
}

void TsdfVolume::restoreState(StateReader& in) {
  in.expect(static_cast<std::uint64_t>(n_), "tsdf.resolution");
  in.expect(voxel_size_, "the TSDF voxel size");
  in.read(origin_);
  in.read(tsdf_);
  in.read(weight_);
  in.read(hidden_);
  in.read(integrated_frames_);
  const size_t voxels = n_ * n_ * n_;
  if (tsdf_.size() != voxels || weight_.size() != voxels || hidden_.size() != voxels || !origin_.allFinite())
    in.corrupt("the TSDF voxels");
}

}  // namespace hoi
