#include "sim/benchmark_evaluation.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>

#include "base/error.h"
#include "object/triangle_mesh_distance.h"

namespace hoi {
namespace {

using Vec3 = Eigen::Vector3d;
using Iso = Eigen::Isometry3d;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct Mean {
  double sum = 0.0;
  int count = 0;
  void add(double v) {
    sum += v;
    ++count;
  }
  double value() const { return count > 0 ? sum / count : kNaN; }
};

// theta with its wrist moved by a rigid transform (the fingers are in the hand's own frames).
HandPose movedTheta(const HandPose& theta, const Iso& transform) {
  HandPose out = theta;
  setWristInTheta(out, transform * wristFromTheta(theta), theta);
  return out;
}

double deepestSphereM(const HandModel& hand, const PosedHand& posed, const ObjectShape& object, const Iso& object_pose) {
  const Iso to_object = object_pose.inverse();
  double deepest = 0.0;
  for (size_t s = 0; s < posed.centres.size(); ++s)
    deepest = std::max(deepest, hand.spheres()[s].radius - object.signedDistance(to_object * posed.centres[s]));
  return deepest;
}

// The object's angular velocity from two poses a frame apart (world).
Vec3 angularVelocity(const Iso& before, const Iso& after, double fps) {
  const Eigen::AngleAxisd delta(after.linear() * before.linear().transpose());
  return delta.axis() * delta.angle() * fps;
}

}  // namespace

std::array<Vec3, kFingerCount> clickedTipsOfSphereMesh(const HandModel& hand, const HandPose& theta) {
  const PosedHand posed = hand.pose(theta);
  std::array<Vec3, kFingerCount> tips;
  for (int f = 0; f < kFingerCount; ++f) {
    const int s = hand.fingertipSphere(f);
    const Vec3 along = posed.joint_frames[hand.fingertipJoint(f)].linear() * Vec3::UnitY();
    tips[f] = posed.centres[s] + hand.spheres()[s].radius * along;
  }
  return tips;
}

BenchmarkMetrics evaluateBenchmarkRun(const std::vector<FrameResult>& run, const GroundTruth& truth,
                                      const SimulatedInteraction& sim, const Iso& world_from_camera,
                                      const HandModel& hand, const RgbdCameraRig& cameras,
                                      const BenchmarkEvaluationOptions& options) {
  std::map<int, const GroundTruthFrame*> by_index;
  for (const GroundTruthFrame& f : truth.frames) by_index[f.index] = &f;
  std::map<int, const FrameResult*> run_by_index;
  for (const FrameResult& r : run) run_by_index[r.index] = &r;
  const ObjectShape& object = *sim.object;
  const double fps = sim.spec.fps;

  BenchmarkMetrics m;
  Mean px, px_visible, px_hidden, mm, mm_visible, mm_hidden, implausible_paper, implausible_true, penetration,
      intersection, displacement, force, drift, drift_true;
  std::array<int, 51> within{};
  int tips = 0, true_positive = 0, false_positive = 0, false_negative = 0;
  // Canonical-frame grid points inside the true object (the intersection volume's samples).
  std::vector<Vec3> inside;
  {
    Vec3 lo = Vec3::Constant(1e9), hi = Vec3::Constant(-1e9);
    for (const Vec3& v : object.mesh().vertices) {
      lo = lo.cwiseMin(v);
      hi = hi.cwiseMax(v);
    }
    const double h = options.intersection_grid_m;
    for (double x = lo.x() + h / 2; x < hi.x(); x += h)
      for (double y = lo.y() + h / 2; y < hi.y(); y += h)
        for (double z = lo.z() + h / 2; z < hi.z(); z += h)
          if (object.signedDistance(Vec3(x, y, z)) < 0.0) inside.emplace_back(x, y, z);
  }
  const double voxel_cm3 = std::pow(options.intersection_grid_m * 100.0, 3);

  for (const FrameResult& r : run) {
    const auto it = by_index.find(r.index);
    if (it == by_index.end()) continue;
    const GroundTruthFrame& gt = *it->second;
    ++m.frames;
    const Iso true_pose(gt.object_pose);
    const PosedHand posed = hand.pose(r.theta);
    const auto tips_est = clickedTipsOfSphereMesh(hand, r.theta);
    double frame_px = 0.0;
    std::array<bool, kFingerCount> frame_contacts{};
    for (int f = 0; f < kFingerCount; ++f) {
      const double e_px = (cameras.projectToColor(tips_est[f]) - gt.tips_px[f]).norm();
      frame_px += e_px / kFingerCount;
      frame_contacts[f] = r.tips[f].in_contact;
      const double e_mm = 1000.0 * (tips_est[f] - gt.tips_m[f]).norm();
      px.add(e_px);
      mm.add(e_mm);
      (gt.tips_visible[f] ? px_visible : px_hidden).add(e_px);
      (gt.tips_visible[f] ? mm_visible : mm_hidden).add(e_mm);
      (gt.tips_visible[f] ? m.tips_visible : m.tips_hidden) += 1;
      ++tips;
      for (int tau = 0; tau <= 50; ++tau) within[tau] += e_px <= tau;
      const bool estimated = r.tips[f].in_contact, true_contact = gt.contacts[f].in_contact;
      true_positive += estimated && true_contact;
      false_positive += estimated && !true_contact;
      false_negative += !estimated && true_contact;
    }
    m.frame_indices.push_back(r.index);
    m.per_frame_px.push_back(frame_px);
    m.per_frame_contacts.push_back(frame_contacts);
    const double deepest = deepestSphereM(hand, posed, object, true_pose);
    penetration.add(1000.0 * deepest);
    if (gt.held) {
      ++m.held_frames;
      implausible_paper.add(r.contactCount() < 2 ? 1.0 : 0.0);
      bool implausible = deepest > options.penetration_limit_m;
      for (int f = 0; f < kFingerCount; ++f) {
        if (gt.contacts[f].in_contact) {
          const int s = hand.fingertipSphere(f);
          const double gap = object.signedDistance(true_pose.inverse() * posed.centres[s]) - hand.spheres()[s].radius;
          implausible = implausible || gap > options.contact_gap_m;
        }
        force.add((r.tips[f].optimized.force - gt.contacts[f].force).norm());
      }
      implausible_true.add(implausible ? 1.0 : 0.0);
    }
    if (r.index % options.sample_every_frames == 0) {
      ++m.sampled_frames;
      int count = 0;
      for (const Vec3& p : inside)
        if (hand.querySurface(posed, true_pose * p).signed_distance < 0.0) ++count;
      intersection.add(count * voxel_cm3);
      if (gt.held) {
        const double moved = simulationDisplacementM(sim, hand, movedTheta(r.theta, world_from_camera),
                                                     world_from_camera * r.object_pose);
        displacement.add(1000.0 * std::min(moved, 1.0));
      }
    }
  }
  if (m.frames == 0) throw InputError("sequence " + truth.sequence, "the run shares no frame with the ground truth");

  // Force replay over windows of replay_frames held frames, one every replay_frames.
  const int n = options.replay_frames;
  for (const FrameResult& r : run) {
    if (r.index % n != 0) continue;
    bool window = run_by_index.count(r.index - 1) > 0;
    for (int k = 0; k <= n && window; ++k)
      window = by_index.count(r.index + k) && by_index[r.index + k]->held && run_by_index.count(r.index + k);
    if (!window) continue;
    const FrameResult& before = *run_by_index[r.index - 1];
    const Iso start = world_from_camera * r.object_pose;
    const Iso previous = world_from_camera * before.object_pose;
    const Vec3 com = start * sim.mass.centre_of_mass, com_before = previous * sim.mass.centre_of_mass;
    std::vector<ReplayInterval> intervals;
    for (int k = 1; k <= n; ++k) {
      const FrameResult& frame = *run_by_index[r.index + k];
      ReplayInterval interval;
      for (int f = 0; f < kFingerCount; ++f) {
        if (frame.tips[f].optimized.force.norm() == 0.0) continue;
        interval.points_m.push_back(world_from_camera * frame.tips[f].candidate.surface_point);
        interval.forces_n.push_back(world_from_camera.linear() * frame.tips[f].optimized.force);
      }
      intervals.push_back(interval);
    }
    const auto poses = replayObjectForces(sim, start, (com - com_before) * fps, angularVelocity(previous, start, fps), intervals);
    const Vec3 replayed = poses.back() * sim.mass.centre_of_mass;
    const Vec3 tracked = world_from_camera * run_by_index[r.index + n]->object_pose * sim.mass.centre_of_mass;
    const Vec3 true_com = world_from_camera * Iso(by_index[r.index + n]->object_pose) * sim.mass.centre_of_mass;
    drift.add(1000.0 * (replayed - tracked).norm());
    drift_true.add(1000.0 * (replayed - true_com).norm());
    ++m.replay_windows;
  }

  m.tip_px = px.value();
  m.tip_px_visible = px_visible.value();
  m.tip_px_hidden = px_hidden.value();
  m.tip_mm = mm.value();
  m.tip_mm_visible = mm_visible.value();
  m.tip_mm_hidden = mm_hidden.value();
  double auc = 0.0;
  for (int tau = 0; tau <= 50; ++tau) {
    m.pck[tau] = tips > 0 ? static_cast<double>(within[tau]) / tips : 0.0;
    auc += m.pck[tau] / 51.0;
  }
  m.pck_auc = auc;
  m.implausible_paper = implausible_paper.value();
  m.implausible_true = implausible_true.value();
  m.penetration_true_mm = penetration.value();
  m.intersection_cm3 = intersection.value();
  m.sim_displacement_mm = displacement.value();
  m.contact_precision = true_positive + false_positive > 0 ? static_cast<double>(true_positive) / (true_positive + false_positive) : kNaN;
  m.contact_recall = true_positive + false_negative > 0 ? static_cast<double>(true_positive) / (true_positive + false_negative) : kNaN;
  m.contact_f1 = true_positive > 0 ? 2.0 * true_positive / (2.0 * true_positive + false_positive + false_negative)
                                   : (false_positive + false_negative > 0 ? 0.0 : kNaN);
  m.force_error_n = force.value();
  m.replay_drift_mm = drift.value();
  m.replay_drift_true_mm = drift_true.value();
  int lost = 0, recovered = 0;
  for (const FrameResult& r : run) {
    lost += r.lost;
    recovered += r.recovered;
  }
  m.lost_ratio = run.empty() ? 0.0 : static_cast<double>(lost) / run.size();
  m.recovered_frames = recovered;
  return m;
}

TrueObjectSurface::TrueObjectSurface(const BenchmarkSequenceSpec& spec, const SimulatedInteraction& sim,
                                     const Eigen::Isometry3d& world_from_camera)
    : sim_(sim), camera_from_world_(world_from_camera.inverse()), deformation_(benchmarkDeformation(spec, sim)) {
  if (deformation_.active())
    rest_ = deformableRestMesh(sim.object->mesh());
  else
    rigid_ = std::make_unique<TriangleMeshDistance>(sim.object->mesh(), spec.name + " (the true object)", false);
}

TrueObjectSurface::~TrueObjectSurface() = default;

double TrueObjectSurface::meanDistanceM(int frame, const std::vector<Eigen::Vector3d>& points) const {
  if (points.empty() || frame < 0 || frame >= static_cast<int>(sim_.frames.size()))
    return std::numeric_limits<double>::quiet_NaN();
  // In the true object's canonical frame, against the frame's deformed surface.
  const Eigen::Isometry3d object_from_camera = (camera_from_world_ * sim_.frames[frame].object_pose).inverse();
  std::unique_ptr<TriangleMeshDistance> deformed;
  if (!rigid_) deformed = std::make_unique<TriangleMeshDistance>(deformation_.deformedMesh(rest_, frame), "the true live surface", false);
  const TriangleMeshDistance& surface = rigid_ ? *rigid_ : *deformed;
  Mean mean;
  for (const Eigen::Vector3d& p : points) mean.add(surface.nearest(object_from_camera * p).distance);
  return mean.value();
}

std::vector<Eigen::Vector3d> TrueObjectSurface::livePoints(const TriangleMesh& model, const std::vector<bool>& seen,
                                                           const Eigen::Isometry3d& pose, int count) {
  const size_t n = model.vertices.size();
  const bool all = seen.size() != n;
  const size_t kept = all ? n : static_cast<size_t>(std::count(seen.begin(), seen.end(), true));
  const size_t stride = std::max<size_t>(1, kept / std::max(1, count));
  std::vector<Eigen::Vector3d> points;
  size_t k = 0;
  for (size_t i = 0; i < n; ++i)
    if ((all || seen[i]) && k++ % stride == 0) points.push_back(pose * model.vertices[i]);
  return points;
}

BenchmarkMetrics averageBenchmarkMetrics(const std::vector<BenchmarkMetrics>& sequences) {
  BenchmarkMetrics out;
  const auto average = [&](double BenchmarkMetrics::*field) {
    Mean mean;
    for (const auto& s : sequences)
      if (std::isfinite(s.*field)) mean.add(s.*field);
    out.*field = mean.value();
  };
  for (double BenchmarkMetrics::*field :
       {&BenchmarkMetrics::tip_px, &BenchmarkMetrics::tip_px_visible, &BenchmarkMetrics::tip_px_hidden,
        &BenchmarkMetrics::tip_mm, &BenchmarkMetrics::tip_mm_visible, &BenchmarkMetrics::tip_mm_hidden,
        &BenchmarkMetrics::pck_auc, &BenchmarkMetrics::implausible_paper, &BenchmarkMetrics::implausible_true,
        &BenchmarkMetrics::penetration_true_mm, &BenchmarkMetrics::intersection_cm3,
        &BenchmarkMetrics::sim_displacement_mm, &BenchmarkMetrics::contact_f1, &BenchmarkMetrics::contact_precision,
        &BenchmarkMetrics::contact_recall, &BenchmarkMetrics::force_error_n, &BenchmarkMetrics::replay_drift_mm,
        &BenchmarkMetrics::replay_drift_true_mm, &BenchmarkMetrics::lost_ratio, &BenchmarkMetrics::recovered_frames,
        &BenchmarkMetrics::object_surface_mm})
    average(field);
  for (const auto& s : sequences) {
    out.frames += s.frames;
    out.held_frames += s.held_frames;
    out.tips_visible += s.tips_visible;
    out.tips_hidden += s.tips_hidden;
    out.sampled_frames += s.sampled_frames;
    out.replay_windows += s.replay_windows;
    out.surface_frames += s.surface_frames;
  }
  for (int tau = 0; tau <= 50; ++tau) {
    Mean mean;
    for (const auto& s : sequences) mean.add(s.pck[tau]);
    out.pck[tau] = sequences.empty() ? 0.0 : mean.value();
  }
  return out;
}

nlohmann::json benchmarkMetricsJson(const BenchmarkMetrics& m) {
  const auto number = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
  return {{"tip_px", number(m.tip_px)},
          {"tip_px_visible", number(m.tip_px_visible)},
          {"tip_px_hidden", number(m.tip_px_hidden)},
          {"tip_mm", number(m.tip_mm)},
          {"tip_mm_visible", number(m.tip_mm_visible)},
          {"tip_mm_hidden", number(m.tip_mm_hidden)},
          {"pck_auc", number(m.pck_auc)},
          {"implausible_paper", number(m.implausible_paper)},
          {"implausible_true", number(m.implausible_true)},
          {"penetration_true_mm", number(m.penetration_true_mm)},
          {"intersection_cm3", number(m.intersection_cm3)},
          {"sim_displacement_mm", number(m.sim_displacement_mm)},
          {"lost_ratio", number(m.lost_ratio)},
          {"recovered_frames", number(m.recovered_frames)},
          {"object_surface_mm", number(m.object_surface_mm)},
          {"surface_frames", m.surface_frames},
          {"contact_f1", number(m.contact_f1)},
          {"contact_precision", number(m.contact_precision)},
          {"contact_recall", number(m.contact_recall)},
          {"force_error_n", number(m.force_error_n)},
          {"replay_drift_mm", number(m.replay_drift_mm)},
          {"replay_drift_true_mm", number(m.replay_drift_true_mm)},
          {"frames", m.frames},
          {"held_frames", m.held_frames},
          {"tips_visible", m.tips_visible},
          {"tips_hidden", m.tips_hidden},
          {"sampled_frames", m.sampled_frames},
          {"replay_windows", m.replay_windows}};
}

}  // namespace hoi
