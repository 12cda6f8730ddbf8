#pragma once
// Scoring one run of the independent benchmark against its simulated truth (docs/benchmarks.md,
// "What the figures mean"): the paper's Table 1 on the fingertip a person clicks, split by what the
// depth camera sees, Table 2 by the paper's definition and against the true object, contact state
// and forces against MuJoCo's, and the field's plausibility figures (ObMan, ContactOpt):
// penetration, intersection volume, simulation displacement, plus the force replay.
#include <array>
#include <limits>
#include <memory>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

#include "geometry/camera.h"
#include "hand/hand_model.h"
#include "pipeline/frame_result.h"
#include "sim/benchmark_split.h"
#include "sim/interaction_simulation.h"
#include "io/ground_truth.h"

namespace hoi {

// The report.json "modes" block of one mode (per sequence, or averaged over the split).
struct BenchmarkMetrics {
  double tip_px = 0, tip_px_visible = 0, tip_px_hidden = 0;
  double tip_mm = 0, tip_mm_visible = 0, tip_mm_hidden = 0;
  double pck_auc = 0;
  double implausible_paper = 0;  // held frames with fewer than two contacts / held frames
  double implausible_true = 0;   // held frames with a penetration > 4 mm or a true contact's gap > 4 mm
  double penetration_true_mm = 0;  // mean over frames of the deepest hand sphere in the true object
  double intersection_cm3 = 0;     // hand volume inside the true object, mean over the sampled frames
  double sim_displacement_mm = 0;  // the object released at its estimated pose by the hand fixed at its
  double contact_f1 = 0, contact_precision = 0, contact_recall = 0;
  double force_error_n = 0;      // |F_est - F_true| per fingertip, mean over held tip-frames
  double replay_drift_mm = 0;    // 10 frames of the estimated forces, from the tracked pose
  double replay_drift_true_mm = 0;  // the same replay, against the true pose
  double lost_ratio = 0;      // frames the tracker reported lost (hand unseen or unhealthy, or object lost) / frames
  double recovered_frames = 0;  // frames in which the automatic start found the hand again
  // The mean distance from the tracked live object surface (the fused model's seen part, through
  // the run's deformation, at its pose) to the true live surface, over the frames with a model
  // (NaN: none). The hull's guessed back is left out: its error is tsdf.hidden_depth_m's guess.
  double object_surface_mm = std::numeric_limits<double>::quiet_NaN();
  // What the means are over.
  int frames = 0, held_frames = 0, tips_visible = 0, tips_hidden = 0, sampled_frames = 0, replay_windows = 0;
  int surface_frames = 0;
  std::array<double, 51> pck{};  // fraction of tips within tau px, tau = 0..50
  // Per evaluated frame (a sequence's, for the plots; empty in averages): the mean tip error (px)
  // and which tips the run has in contact.
  std::vector<int> frame_indices;
  std::vector<double> per_frame_px;
  std::vector<std::array<bool, kFingerCount>> per_frame_contacts;
};

struct BenchmarkEvaluationOptions {
  double contact_gap_m = 0.004;         // Table 2 against the truth: a true contact's gap above this
  double penetration_limit_m = 0.004;   // and a penetration deeper than this make a frame implausible
  int sample_every_frames = 10;         // intersection volume and simulation displacement
  double intersection_grid_m = 0.003;
  int replay_frames = 10;
};

// The fingertip a person would click on the project's sphere-mesh at theta: the fingertip sphere's
// far end along its distal bone (the finger's +y), on its surface.
std::array<Eigen::Vector3d, kFingerCount> clickedTipsOfSphereMesh(const HandModel& hand, const HandPose& theta);

// `truth` is the sequence's ground truth (camera frame, tip_point "distal surface"); `sim` the same
// sequence simulated again (its object, table and gravity for the MuJoCo figures), `world_from_camera`
// the camera's pose in it; `hand` the run's sphere-mesh (the tracker's). Frames are matched by index.
BenchmarkMetrics evaluateBenchmarkRun(const std::vector<FrameResult>& run, const GroundTruth& truth,
                                      const SimulatedInteraction& sim, const Eigen::Isometry3d& world_from_camera,
                                      const HandModel& hand, const RgbdCameraRig& cameras,
                                      const BenchmarkEvaluationOptions& options = {});

class TriangleMeshDistance;
// The true object's live surface, frame by frame (object_surface_mm): the simulated object's mesh
// at the frame's true pose, through the sequence's deformation where it has one.
class TrueObjectSurface {
 public:
  // `sim` is kept by reference: it must outlive this.
  TrueObjectSurface(const BenchmarkSequenceSpec& spec, const SimulatedInteraction& sim,
                    const Eigen::Isometry3d& world_from_camera);
  ~TrueObjectSurface();
  // The mean unsigned distance (m) from `points` (camera frame) to frame `frame`'s true surface;
  // NaN without points or for a frame the simulation does not have.
  double meanDistanceM(int frame, const std::vector<Eigen::Vector3d>& points) const;
  // Up to `count` of a model mesh's vertices that `seen` keeps (empty: all), evenly through its
  // list, placed by `pose`: the live surface a run's model and pose give.
  static std::vector<Eigen::Vector3d> livePoints(const TriangleMesh& model, const std::vector<bool>& seen,
                                                 const Eigen::Isometry3d& pose, int count = 2000);

 private:
  const SimulatedInteraction& sim_;
  Eigen::Isometry3d camera_from_world_;
  ObjectDeformationField deformation_;
  TriangleMesh rest_;
  std::unique_ptr<TriangleMeshDistance> rigid_;  // the rigid object's, built once
};

// The mean of each figure over the sequences (each sequence weighs the same).
BenchmarkMetrics averageBenchmarkMetrics(const std::vector<BenchmarkMetrics>& sequences);
nlohmann::json benchmarkMetricsJson(const BenchmarkMetrics& metrics);

}  // namespace hoi
