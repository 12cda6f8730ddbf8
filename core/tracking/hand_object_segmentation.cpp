#include "tracking/hand_object_segmentation.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cstdint>
#include <limits>
#include <unordered_map>
#include <pcl/ModelCoefficients.h>
#include <pcl/point_types.h>
#include <pcl/sample_consensus/method_types.h>
#include <pcl/sample_consensus/model_types.h>
#include <pcl/segmentation/sac_segmentation.h>

#include "base/error.h"
#include "base/option_fields.h"

namespace hoi {

void SegmentationOptions::validate() const {
  checkOptionRanges(*this);
  if (skin_cr_max < skin_cr_min) throw InputError("segment.skin_cr_max", "must be at least segment.skin_cr_min");
  if (skin_cb_max < skin_cb_min) throw InputError("segment.skin_cb_max", "must be at least segment.skin_cb_min");
}

namespace {

// The 5th to 95th percentile spread of the points along a direction.
float spread(std::vector<float> values) {
  if (values.size() < 2) return 0.0f;
  const size_t lo = values.size() / 20, hi = values.size() - 1 - values.size() / 20;
  std::nth_element(values.begin(), values.begin() + lo, values.end());
  const float low = values[lo];
  std::nth_element(values.begin(), values.begin() + hi, values.end());
  return values[hi] - low;
}

std::optional<SupportPlane> fitPlane(const DepthPointCloud& cloud, double band_m, bool near_horizontal, double min_share,
                                     double min_extent_m) {
  if (cloud.size() < 100 || band_m <= 0.0) return std::nullopt;
  auto points = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  const size_t stride = std::max<size_t>(1, cloud.size() / 8000);
  for (size_t i = 0; i < cloud.size(); i += stride)
    points->push_back(pcl::PointXYZ(cloud.points[i].x(), cloud.points[i].y(), cloud.points[i].z()));
  pcl::SACSegmentation<pcl::PointXYZ> ransac;
  ransac.setModelType(near_horizontal ? pcl::SACMODEL_PERPENDICULAR_PLANE : pcl::SACMODEL_PLANE);
  ransac.setMethodType(pcl::SAC_RANSAC);
  if (near_horizontal) {
    ransac.setAxis(Eigen::Vector3f::UnitY());
    ransac.setEpsAngle(40.0 * M_PI / 180.0);
  }
  ransac.setDistanceThreshold(band_m);
  ransac.setMaxIterations(200);
  ransac.setInputCloud(points);
  pcl::PointIndices inliers;
  pcl::ModelCoefficients coefficients;
  ransac.segment(inliers, coefficients);
  if (coefficients.values.size() != 4 || inliers.indices.size() < min_share * points->size()) return std::nullopt;
  SupportPlane plane;
  plane.normal = Eigen::Vector3f(coefficients.values[0], coefficients.values[1], coefficients.values[2]);
  plane.offset = coefficients.values[3];
  const float length = plane.normal.norm();
  if (!(length > 0.0f)) return std::nullopt;
  plane.normal /= length;
  plane.offset /= length;
  if (plane.offset < 0.0f) {  // the camera (origin) on the positive side
    plane.normal = -plane.normal;
    plane.offset = -plane.offset;
  }
  // Larger than a hand both ways (kMinSupportPlaneExtentM): a palm before a camera that sees no
  // table holds a third of the points too. The narrowest of the spreads along four in-plane
  // directions, 45 degrees apart, bounds the width of a strip closely enough.
  const Eigen::Vector3f a = plane.normal.unitOrthogonal(), b = plane.normal.cross(a);
  const std::array<Eigen::Vector3f, 4> directions = {a, b, (a + b).normalized(), (a - b).normalized()};
  float narrowest = std::numeric_limits<float>::max();
  for (const Eigen::Vector3f& direction : directions) {
    std::vector<float> along;
    along.reserve(inliers.indices.size());
    for (const int i : inliers.indices) along.push_back(direction.dot((*points)[static_cast<size_t>(i)].getVector3fMap()));
    narrowest = std::min(narrowest, spread(std::move(along)));
  }
  if (narrowest < min_extent_m) return std::nullopt;
  return plane;
}

// Calls visit(j) for the points j at the 8 pixels around `pixel` that have one (point_at: the
// point index of each pixel, -1 where there is none).
template <class Visit>
void forEachNeighbourPoint(const cv::Mat& point_at, const Eigen::Vector2i& pixel, Visit&& visit) {
  for (int dv = -1; dv <= 1; ++dv)
    for (int du = -1; du <= 1; ++du) {
      const int u = pixel.x() + du, v = pixel.y() + dv;
      if ((du == 0 && dv == 0) || u < 0 || v < 0 || u >= point_at.cols || v >= point_at.rows) continue;
      const int j = point_at.at<int>(v, u);
      if (j >= 0) visit(j);
    }
}

// Pass 3 before the first fusion: the object is one surface. From its point nearest the initial
// pose the object label spreads to the object points within first_object_step_m in space (in
// space, not across pixels: a dark object's depth has holes); the object points it does not reach
// are another surface (clutter, the other hand) and become background, unless one of them lies as
// near a hand or arm point: there the hand may have cut the object in two, and the part beyond it
// says nothing (kInvalid) until a later view.
void keepFirstObjectSurface(const DepthPointCloud& cloud, const Eigen::Vector3f& object_origin,
                            const SegmentationOptions& options, cv::Mat& classes) {
  const auto classAt = [&](size_t i) {
    return static_cast<PixelClass>(classes.at<std::uint8_t>(cloud.pixels[i].y(), cloud.pixels[i].x()));
  };
  const float step = static_cast<float>(options.first_object_step_m);
  // The object and hand points in cells of the step's size: a point's neighbours within the step
  // lie in its cell and the 26 around it.
  const auto cellOf = [&](const Eigen::Vector3f& p) {
    const Eigen::Vector3i c = (p / step).array().floor().cast<int>();
    return (static_cast<std::int64_t>(c.x() & 0x1FFFFF) << 42) | (static_cast<std::int64_t>(c.y() & 0x1FFFFF) << 21) |
           static_cast<std::int64_t>(c.z() & 0x1FFFFF);
  };
  std::unordered_map<std::int64_t, std::vector<int>> cells;
  int seed = -1;
  float nearest = std::numeric_limits<float>::infinity();
  for (size_t i = 0; i < cloud.size(); ++i) {
    const PixelClass c = classAt(i);
    if (c != PixelClass::kObject && c != PixelClass::kHand && c != PixelClass::kArm) continue;
    cells[cellOf(cloud.points[i])].push_back(static_cast<int>(i));
    if (c == PixelClass::kObject && (cloud.points[i] - object_origin).norm() < nearest) {
      nearest = (cloud.points[i] - object_origin).norm();
      seed = static_cast<int>(i);
    }
  }
  if (seed < 0) return;
  const auto forEachNear = [&](int i, const auto& visit) {
    const Eigen::Vector3f& p = cloud.points[static_cast<size_t>(i)];
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          const auto it = cells.find(cellOf(p + step * Eigen::Vector3f(dx, dy, dz)));
          if (it == cells.end()) continue;
          for (int j : it->second)
            if (j != i && (cloud.points[static_cast<size_t>(j)] - p).norm() <= step) visit(j);
        }
  };
  // component[i]: 0 unvisited, 1 the object's surface, 2.. the other surfaces.
  std::vector<int> component(cloud.size(), 0);
  std::vector<bool> near_hand(2, false);
  const auto spread = [&](int start, int id) {
    std::vector<int> queue = {start};
    component[static_cast<size_t>(start)] = id;
    bool by_hand = false;
    for (size_t k = 0; k < queue.size(); ++k)
      forEachNear(queue[k], [&](int j) {
        const PixelClass c = classAt(static_cast<size_t>(j));
        if (c != PixelClass::kObject) {
          by_hand = true;
          return;
        }
        if (component[static_cast<size_t>(j)] != 0) return;
        component[static_cast<size_t>(j)] = id;
        queue.push_back(j);
      });
    return by_hand;
  };
  spread(seed, 1);
  for (size_t i = 0; i < cloud.size(); ++i)
    if (classAt(i) == PixelClass::kObject && component[i] == 0) {
      const int id = static_cast<int>(near_hand.size());
      near_hand.push_back(spread(static_cast<int>(i), id));
    }
  for (size_t i = 0; i < cloud.size(); ++i)
    if (component[i] >= 2)
      classes.at<std::uint8_t>(cloud.pixels[i].y(), cloud.pixels[i].x()) = static_cast<std::uint8_t>(
          near_hand[static_cast<size_t>(component[i])] ? PixelClass::kInvalid : PixelClass::kBackground);
}

}  // namespace

int skinAtPoint(const Eigen::Vector3f& p, const cv::Mat& colour, const RgbdCameraRig& cameras,
                const SegmentationOptions& options) {
  const Eigen::Vector2d c = cameras.projectToColor(p.cast<double>());
  const int u = static_cast<int>(std::lround(c.x())), v = static_cast<int>(std::lround(c.y()));
  if (u < 0 || v < 0 || u >= colour.cols || v >= colour.rows) return -1;
  return isSkinColour(colour.at<cv::Vec3b>(v, u), options) ? 1 : 0;
}

std::optional<SupportPlane> fitSupportPlane(const DepthPointCloud& cloud, double band_m, double min_extent_m) {
  return fitPlane(cloud, band_m, true, 0.1, min_extent_m);
}

std::optional<SupportPlane> fitDominantPlane(const DepthPointCloud& cloud, double band_m, double min_share,
                                             double min_extent_m) {
  return fitPlane(cloud, band_m, false, min_share, min_extent_m);
}

std::optional<SupportPlane> fitTablePlane(const DepthPointCloud& cloud, const SegmentationOptions& options) {
  std::optional<SupportPlane> plane = fitSupportPlane(cloud, options.support_band_m, options.support_min_extent_m);
  // A head-mounted camera looks down at the table: a plane of any tilt that fills a third of the view.
  if (!plane && options.support_plane_any_tilt)
    plane = fitDominantPlane(cloud, options.support_band_m, 0.3, options.support_min_extent_m);
  return plane;
}

bool isSkinColour(const cv::Vec3b& bgr, const SegmentationOptions& o) {
  const double b = bgr[0], g = bgr[1], r = bgr[2];
  const double y = 0.299 * r + 0.587 * g + 0.114 * b;
  const double cr = (r - y) * 0.713 + 128.0, cb = (b - y) * 0.564 + 128.0;
  return cr >= o.skin_cr_min && cr <= o.skin_cr_max && cb >= o.skin_cb_min && cb <= o.skin_cb_max;
}

Segmentation segmentHandObject(const DepthPointCloud& cloud, const PinholeIntrinsics& depth_intrinsics,
                               const cv::Mat& colour, const RgbdCameraRig& cameras, const HandModel& hand,
                               const PosedHand& predicted_hand, const TsdfVolume& volume,
                               const Eigen::Isometry3d& predicted_object_pose, const std::optional<SupportPlane>& plane,
                               const SegmentationOptions& options) {
  Segmentation out;
  out.classes = cv::Mat(depth_intrinsics.height, depth_intrinsics.width, CV_8UC1, cv::Scalar(0));
  Eigen::AlignedBox3f hand_box;
  for (size_t s = 0; s < predicted_hand.centres.size(); ++s) {
    const float r = static_cast<float>(hand.spheres()[s].radius + options.hand_band_m + options.roi_margin_m);
    hand_box.extend(predicted_hand.centres[s].cast<float>() - Eigen::Vector3f::Constant(r));
    hand_box.extend(predicted_hand.centres[s].cast<float>() + Eigen::Vector3f::Constant(r));
  }
  const Eigen::Vector3f volume_centre =
      (predicted_object_pose * (volume.origin() + Eigen::Vector3d::Constant(0.5 * volume.options().volume_size_m))).cast<float>();
  const float object_radius = static_cast<float>(0.5 * std::sqrt(3.0) * volume.options().volume_size_m + options.roi_margin_m);
  const Eigen::Isometry3f to_object = predicted_object_pose.inverse().cast<float>();
  const bool have_colour = options.use_colour && !colour.empty() && cameras.color;
  const float hand_band = static_cast<float>(options.hand_band_m), object_band = static_cast<float>(options.object_band_m);
  // Before the first fusion the model says nothing: the object is whatever else lies within 0.75
  // of the volume's side of the initial object pose (its origin need not be its middle: a bottle's
  // is its base, and its neck is 0.18 m above it).
  const bool empty_model = volume.integratedFrames() == 0;
  const float first_radius = static_cast<float>(0.75 * volume.options().volume_size_m);
  const Eigen::Vector3f object_origin = predicted_object_pose.translation().cast<float>();
  const Eigen::Isometry3d& forearm = predicted_hand.joint_frames[static_cast<size_t>(hand.forearmJoint())];
  const Eigen::Vector3f wrist = forearm.translation().cast<float>();
  const Eigen::Vector3f towards_fingers = forearm.linear().col(1).cast<float>();
  const bool cut_forearm = options.forearm_cut_m >= 0.0;
  const float forearm_cut = static_cast<float>(options.forearm_cut_m);
  const float forearm_radius = static_cast<float>(hand.forearmRadiusM());
  const float forearm_band = static_cast<float>(options.forearm_band_m);
  auto skinAt = [&](const Eigen::Vector3f& p) { return skinAtPoint(p, colour, cameras, options); };
  // Points the hand's region may grow into (pass 2): in its region of interest, neither table nor
  // object nor arm, but farther than hand_band_m from the predicted surface.
  std::vector<std::uint8_t> growable(options.hand_grow_step_m > 0.0 ? cloud.size() : 0, 0);
  cv::Mat point_at(depth_intrinsics.height, depth_intrinsics.width, CV_32SC1, cv::Scalar(-1));
  // Pass 1 on both cores: each point decides its own pixel's class (pixels are distinct).
  const int point_count = static_cast<int>(cloud.size());
#pragma omp parallel for schedule(dynamic, 512)
  for (int point = 0; point < point_count; ++point) {
    const size_t i = static_cast<size_t>(point);
    const Eigen::Vector3f& p = cloud.points[i];
    const Eigen::Vector2i& pixel = cloud.pixels[i];
    point_at.at<int>(pixel.y(), pixel.x()) = static_cast<int>(i);
    std::uint8_t& label = out.classes.at<std::uint8_t>(pixel.y(), pixel.x());
    label = static_cast<std::uint8_t>(PixelClass::kBackground);
    const bool in_hand_roi = hand_box.contains(p);
    const bool in_object_roi = (p - volume_centre).norm() <= object_radius;
    if (!in_hand_roi && !in_object_roi) continue;
    if (plane && plane->signedDistance(p) < options.support_band_m) {
      // On the table: not hand, not object. Within the band it may still be the object's bottom,
      // so the fusion must not carve there: the class says nothing (kInvalid).
      if (plane->signedDistance(p) > -options.support_band_m) label = static_cast<std::uint8_t>(PixelClass::kInvalid);
      continue;
    }
    float hand_distance = std::numeric_limits<float>::infinity();
    if (in_hand_roi) hand_distance = static_cast<float>(hand.querySurface(predicted_hand, p.cast<double>()).signed_distance);
    float object_distance = std::numeric_limits<float>::infinity();
    if (empty_model)
      object_distance = 0.0f;
    else if (in_object_roi && !volume.hullDistance(to_object * p, &object_distance))
      object_distance = std::numeric_limits<float>::infinity();
    const bool hand_like = hand_distance < hand_band;
    const bool object_like = empty_model ? (p - object_origin).norm() < first_radius : object_distance < object_band;
    PixelClass decided = PixelClass::kBackground;
    if (hand_like && object_like) {
      if (have_colour) {
        const int skin = skinAt(p);
        decided = skin > 0 ? PixelClass::kHand
                  : skin == 0 ? PixelClass::kObject
                  : std::abs(hand_distance) <= std::abs(object_distance) ? PixelClass::kHand : PixelClass::kObject;
      } else {
        decided = std::abs(hand_distance) <= std::abs(object_distance) ? PixelClass::kHand : PixelClass::kObject;
      }
    } else if (hand_like) {
      decided = PixelClass::kHand;
    } else if (object_like) {
      decided = PixelClass::kObject;
    }
    bool arm_side = false;
    if (cut_forearm && in_hand_roi && decided != PixelClass::kObject && (p - wrist).dot(towards_fingers) < -forearm_cut) {
      // Behind the wrist: arm where the forearm explains it better than the hand, else (clutter
      // beside the arm) background; a finger bent back over the wrist stays hand.
      const float along = std::max(0.0f, -(p - wrist).dot(towards_fingers));
      const float arm_distance = (p - (wrist - along * towards_fingers)).norm() - forearm_radius;
      if (arm_distance < hand_distance) {
        decided = arm_distance < forearm_band ? PixelClass::kArm : PixelClass::kBackground;
        arm_side = true;
      }
    }
    label = static_cast<std::uint8_t>(decided);
    if (!growable.empty() && in_hand_roi && decided == PixelClass::kBackground && !arm_side &&
        (!have_colour || !options.grow_requires_skin || skinAt(p) != 0))
      growable[i] = 1;
  }
  // Pass 2: the hand is one surface. From the points near the prediction it grows to neighbouring
  // pixels whose points lie within hand_grow_step_m, so that fingers that moved farther than the
  // band in one frame stay hand; depth edges (a finger in front of the object, the hand in front
  // of the wall) stop it.
  if (!growable.empty()) {
    const float step = static_cast<float>(options.hand_grow_step_m);
    std::vector<int> queue;  // the seeds: pass 1's hand points, in order
    for (size_t i = 0; i < cloud.size(); ++i)
      if (out.classes.at<std::uint8_t>(cloud.pixels[i].y(), cloud.pixels[i].x()) == static_cast<std::uint8_t>(PixelClass::kHand))
        queue.push_back(static_cast<int>(i));
    for (size_t k = 0; k < queue.size(); ++k) {
      const int i = queue[k];
      forEachNeighbourPoint(point_at, cloud.pixels[static_cast<size_t>(i)], [&](int j) {
        if (!growable[static_cast<size_t>(j)]) return;
        if ((cloud.points[static_cast<size_t>(j)] - cloud.points[static_cast<size_t>(i)]).norm() > step) return;
        growable[static_cast<size_t>(j)] = 0;
        const Eigen::Vector2i& at = cloud.pixels[static_cast<size_t>(j)];
        out.classes.at<std::uint8_t>(at.y(), at.x()) = static_cast<std::uint8_t>(PixelClass::kHand);
        queue.push_back(j);
      });
    }
  }
  if (empty_model && options.first_object_step_m > 0.0) keepFirstObjectSurface(cloud, object_origin, options, out.classes);
  for (size_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector2i& pixel = cloud.pixels[i];
    const auto decided = static_cast<PixelClass>(out.classes.at<std::uint8_t>(pixel.y(), pixel.x()));
    if (decided == PixelClass::kHand) out.hand_points.push_back(static_cast<int>(i));
    if (decided == PixelClass::kObject) out.object_points.push_back(static_cast<int>(i));
    if (decided == PixelClass::kArm) out.arm_points.push_back(static_cast<int>(i));
  }
  // Pixels without depth stay kInvalid (0).
  return out;
}

}  // namespace hoi
