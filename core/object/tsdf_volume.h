#pragma once
// The object's static model S = {d(x), w(x)} of Stage I (paper Sec. 4.1, Eq. 1): a truncated signed
// distance volume in the object's canonical frame, fused from depth as in KinectFusion (projective
// distance, running weighted average, weights capped), with free-space carving so that the fused
// model is a closed solid, trilinear distance and gradient queries, and surface extraction.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <functional>
#include <opencv2/core/mat.hpp>
#include <string>
#include <vector>

#include "geometry/camera.h"
#include "geometry/triangle_mesh.h"

namespace hoi {

struct TsdfOptions {
  int resolution = 128;          // voxels along each side
  double volume_size_m = 0.30;   // side of the cube
  double truncation_m = 0.01;    // |d| is clipped to this (the band the tracker's ICP uses)
  double max_weight = 64.0;      // weights saturate, so that the model keeps adapting a little
  // Space no view has reached counts as object where it lies at most this far behind a seen object
  // surface (a thickness prior: a single view cannot see the back); elsewhere (depth dropouts,
  // outside the frustum) it counts as empty.
  double hidden_depth_m = 0.06;
  double voxelSizeM() const { return volume_size_m / resolution; }
  // Throws InputError naming "tsdf.<field>" and its range.
  static constexpr const char* kParameterStage = "tsdf";  // its parameters are tsdf.*
  template <class Self, class Fields> static void describe(Self& self, Fields& f) {
    f.integer("resolution", self.resolution, 8, 512, "Stage I: TSDF voxels along a side");
    f.real("volume_size_m", self.volume_size_m, 0.02, 2.0, "Stage I: TSDF cube side (m)");
    f.real("truncation_m", self.truncation_m, 0.001, 0.1, "Stage I: TSDF truncation (m)");
    f.real("hidden_depth_m", self.hidden_depth_m, 0.0, 2.0,
           "Stage I: unseen space this far behind a seen object surface counts as object (m)");
    f.real("max_weight", self.max_weight, 1.0, 10000.0, "Stage I: TSDF weight cap");
  }
  void validate() const;
};

// What each depth pixel shows, from the tracker's segmentation (paper Sec. 4.1): only object pixels
// write distances; background surfaces carve the space in front of and behind them (the object cannot
// be inside the table or the wall); the hand only carves the space in front of it (it may hide the
// object); invalid pixels say nothing.
// kArm: the forearm behind the wrist (and, fused, like the hand: free in front of it, unknown behind).
class StateWriter;
class StateReader;

enum class PixelClass : std::uint8_t { kInvalid = 0, kBackground = 1, kHand = 2, kObject = 3, kArm = 4 };

class TsdfVolume {
 public:
  // The cube is centred on `centre_canonical` (object frame, metres). Validates the options.
  TsdfVolume(TsdfOptions options, const Eigen::Vector3d& centre_canonical);

  // Fuses one depth map (CV_32FC1 metres, 0 = missing) with its per-pixel classes (CV_8UC1 of
  // PixelClass, same size). camera_from_object = W^t (object canonical -> camera).
  void integrate(const cv::Mat& depth_m, const cv::Mat& pixel_classes, const PinholeIntrinsics& intrinsics,
                 const Eigen::Isometry3d& camera_from_object);
  // The same through a non-rigid motion field W(x) = W_rigid D(x) (object/deformation_graph.h): a
  // voxel at canonical x is fused where the camera sees D(x). D is sampled every kDeformStepVoxels
  // voxels (from several threads at once: it must be safe to call concurrently) and interpolated
  // trilinearly in between; the deformation graph's nodes are several voxels apart.
  static constexpr int kDeformStepVoxels = 4;
  void integrate(const cv::Mat& depth_m, const cv::Mat& pixel_classes, const PinholeIntrinsics& intrinsics,
                 const Eigen::Isometry3d& camera_from_object,
                 const std::function<Eigen::Vector3d(const Eigen::Vector3d&)>& deform);

  // A known model instead of fusion: every voxel takes `signed_distance` (metres, negative inside,
  // canonical frame) at its centre, clipped to the truncation, at full weight, as if seen from
  // every side; counts as one integrated frame. Blocks of 4^3 voxels whose centre lies further
  // from the surface than the truncation plus the block's reach are filled without asking each
  // voxel (a signed distance changes by at most the distance moved). Throws InputError when the
  // object reaches the volume's border.
  void fillFromSignedDistance(const std::function<double(const Eigen::Vector3d&)>& signed_distance);

  // Trilinear distance in metres at a canonical point; false when the point is outside the volume
  // or next to a voxel no view has reached (no distance there).
  bool distance(const Eigen::Vector3f& p, float* d) const;
  // Trilinear value where unobserved voxels count as inside (-truncation): what the segmentation
  // asks (space no view has carved may still be object). False outside the volume.
  bool hullDistance(const Eigen::Vector3f& p, float* d) const;
  // Distance and its gradient (central differences of the trilinear field, metres per metre).
  bool distanceAndGradient(const Eigen::Vector3f& p, float* d, Eigen::Vector3f* gradient) const;
  // The same of hullDistance: defined wherever the volume is, steep at the hull's unseen faces.
  bool hullDistanceAndGradient(const Eigen::Vector3f& p, float* d, Eigen::Vector3f* gradient) const;

  // The zero level set (Eq. 1) as a closed triangle mesh in the canonical frame, wound outwards.
  // Voxels no view has reached count as inside where they were hidden behind the object (within
  // hidden_depth_m): the unseen part of the object is the hull that the carving leaves (it shrinks
  // onto the object as the object turns in front of the camera).
  // Extraction by marching tetrahedra (six per cube, along the main diagonal): the marching-cubes
  // family without a case table and without its ambiguous faces, so the mesh is watertight.
  TriangleMesh extractSurface() const;

  // The share of `mesh`'s vertices (a surface extracted from this volume) next to a voxel no view
  // reached: the hull's guessed faces, where tsdf.hidden_depth_m and not the depth put the surface.
  // 0 for an empty mesh.
  double unseenSurfaceFraction(const TriangleMesh& mesh) const;

  // Voxels observed inside the object (d < 0 with weight > 0): what the completion rule watches.
  int observedInsideVoxelCount() const;
  int observedVoxelCount() const;
  int integratedFrames() const { return integrated_frames_; }

  // The fused voxels for a checkpoint (base/state_stream.h, `hoi run --resume`). restoreState
  // throws InputError when the checkpoint's volume has another resolution or extent.
  void saveState(StateWriter& out) const;
  void restoreState(StateReader& in);

  const TsdfOptions& options() const { return options_; }
  double voxelSizeM() const { return voxel_size_; }
  const Eigen::Vector3d& origin() const { return origin_; }  // canonical position of voxel (0,0,0)

  // Raw access (index = x + n * (y + n * z)), for tests and the benchmark.
  const std::vector<float>& distances() const { return tsdf_; }
  const std::vector<float>& weights() const { return weight_; }

 private:
  size_t index(int x, int y, int z) const { return static_cast<size_t>(x) + n_ * (static_cast<size_t>(y) + n_ * z); }
  // Trilinear interpolation of the fused distances (observed_only: false next to unobserved voxels)
  // or of the extraction values.
  bool interpolate(const Eigen::Vector3f& p, bool observed_only, float* d) const;
  // interpolate and its central differences (half a voxel either side).
  bool interpolateWithGradient(const Eigen::Vector3f& p, bool observed_only, float* d, Eigen::Vector3f* gradient) const;
  // Value used for extraction: the fused distance, or -truncation where unobserved.
  float extractionValue(size_t i) const;

  TsdfOptions options_;
  size_t n_;
  double voxel_size_;
  Eigen::Vector3d origin_;
  std::vector<float> tsdf_;    // metres, in [-truncation, truncation]
  std::vector<float> weight_;  // 0 = never observed
  std::vector<std::uint8_t> hidden_;  // 1 = was within hidden_depth_m behind a seen object surface
  int integrated_frames_ = 0;
};

}  // namespace hoi
