// hoi-bench: Google Benchmark targets. Figures and the commands that made them go in
// docs/benchmarks.md; compare ratios measured in the same run.
#include <benchmark/benchmark.h>

#include "hand/hand_mesh.h"
#include "pipeline/perturbed_ground_truth.h"
#include "pipeline/physics_refiner.h"
#include "synth/demo_scenario.h"
#include "synth/mesh_renderer.h"
#include "synth/scenario.h"
#include "synth/sensor_noise.h"
#include "synth/primitive_scene.h"
#include "synth/sr300_cameras.h"
#include "tracking/depth_preprocessing.h"
#include "tracking/model_segmentation.h"
#include "tracking/kinematic_tracker.h"
#include "pipeline/sequence_run.h"
#include "sim/benchmark_split.h"
#include "synth/scenario_writer.h"
#include "io/sequence_folder.h"
#include "object/deformation_graph.h"
#include "object/distance_grid.h"
#include "object/fused_object_shape.h"
#include "object/object_shape.h"
#include "object/tsdf_volume.h"
#include "object/triangle_mesh_distance.h"

#include <filesystem>
#include <map>
#include <opencv2/rgbd/volume.hpp>

namespace hoi {
namespace {

cv::Mat demoDepth() {
  const RgbdCameraRig rig = sr300CameraRig();
  return quantizeDepth(renderDepth(demoScene(30, DemoScenarioOptions()), rig.depth).depth_m,
                       kSr300DepthScaleM);
}

// Stage I input: range gate, bilateral filter and back-projection of one 320x240 frame.
void BM_PreprocessDepth320x240(benchmark::State& state) {
  const cv::Mat raw = demoDepth();
  const RgbdCameraRig rig = sr300CameraRig();
  DepthPreprocessor preprocessor;
  size_t points = 0;
  for (auto _ : state) {
    const DepthPointCloud& cloud = preprocessor.process(raw, kSr300DepthScaleM, rig.depth);
    points = cloud.size();
    benchmark::DoNotOptimize(cloud.points.data());
  }
  state.counters["points"] = static_cast<double>(points);
}
BENCHMARK(BM_PreprocessDepth320x240)->Unit(benchmark::kMillisecond);

void BM_BilateralFilterDepth320x240(benchmark::State& state) {
  DepthPreprocessOptions options;
  const cv::Mat metres = depthToMetres(demoDepth(), kSr300DepthScaleM, options);
  cv::Mat filtered;
  for (auto _ : state) {
    bilateralFilterDepthInto(metres, options, filtered);
    benchmark::DoNotOptimize(filtered.data);
  }
}
BENCHMARK(BM_BilateralFilterDepth320x240)->Unit(benchmark::kMillisecond);

void BM_BackProjectDepth320x240(benchmark::State& state) {
  DepthPreprocessOptions options;
  const cv::Mat metres = depthToMetres(demoDepth(), kSr300DepthScaleM, options);
  const RgbdCameraRig rig = sr300CameraRig();
  DepthPointCloud cloud;
  for (auto _ : state) {
    backProjectDepthInto(metres, rig.depth, options, cloud);
    benchmark::DoNotOptimize(cloud.points.data());
  }
}
BENCHMARK(BM_BackProjectDepth320x240)->Unit(benchmark::kMillisecond);

// Exact ray-cast rendering of the demo scene at the depth resolution.
void BM_RenderDemoDepth320x240(benchmark::State& state) {
  const RgbdCameraRig rig = sr300CameraRig();
  const auto scene = demoScene(30, DemoScenarioOptions());
  for (auto _ : state) benchmark::DoNotOptimize(renderDepth(scene, rig.depth).depth_m.data);
}
BENCHMARK(BM_RenderDemoDepth320x240)->Unit(benchmark::kMillisecond);

// The object and the posed hand of one scenario frame, as the mesh renderer takes them.
std::vector<MeshInstance> frameInstances(const Scenario& scenario, const ScenarioFrame& frame, const HandSurfaceMesh& hand,
                                         const std::vector<Eigen::Vector3d>& object_normals) {
  return {{&scenario.object->mesh(), &object_normals, frame.object_pose, SceneLabel::kObject, {}},
          {&hand.mesh, &hand.normals, Eigen::Isometry3d::Identity(), SceneLabel::kHand, {}}};
}

// One generated benchmark frame: hand tessellation, z-buffered depth at 320x240, SR300 noise and
// quantisation (what `hoi synth` does per frame, without the colour image and the PNG encoding).
void BM_RenderScenarioDepth320x240WithNoise(benchmark::State& state) {
  static const Scenario scenario = buildScenario("movebox", 480);
  const ScenarioFrame& frame = scenario.frames[250];
  const RgbdCameraRig rig = sr300CameraRig();
  const std::vector<Eigen::Vector3d> object_normals = scenario.object->mesh().vertexNormals();
  SensorNoiseOptions noise;
  int index = 0;
  for (auto _ : state) {
    const HandSurfaceMesh hand = tessellateHand(scenario.hand, scenario.hand.pose(frame.theta));
    const std::vector<MeshInstance> instances = frameInstances(scenario, frame, hand, object_normals);
    MeshRenderOptions options;
    options.with_color = false;
    const MeshRenderedView view = renderMeshes(instances, rig.depth, Eigen::Isometry3d::Identity(), options);
    const cv::Mat raw = quantizeDepth(applyDepthNoise(view.depth_m, view.normals, rig.depth, noise, 1, index++), kSr300DepthScaleM);
    benchmark::DoNotOptimize(raw.data);
  }
}
BENCHMARK(BM_RenderScenarioDepth320x240WithNoise)->Unit(benchmark::kMillisecond);

// The workbench's cloud colouring: a rendered movebox frame (hand on the box) segmented by the models.
void BM_ModelSegmentation320x240(benchmark::State& state) {
  static const Scenario scenario = buildScenario("movebox", 480);
  const ScenarioFrame& frame = scenario.frames[250];
  const RgbdCameraRig rig = sr300CameraRig();
  const std::vector<Eigen::Vector3d> object_normals = scenario.object->mesh().vertexNormals();
  const HandSurfaceMesh hand = tessellateHand(scenario.hand, scenario.hand.pose(frame.theta));
  const std::vector<MeshInstance> instances = frameInstances(scenario, frame, hand, object_normals);
  MeshRenderOptions render;
  render.with_color = false;
  const cv::Mat raw = quantizeDepth(renderMeshes(instances, rig.depth, Eigen::Isometry3d::Identity(), render).depth_m,
                                    kSr300DepthScaleM);
  DepthPreprocessor preprocessor;
  preprocessor.process(raw, kSr300DepthScaleM, rig.depth);
  const PosedHand posed = scenario.hand.pose(frame.theta);
  size_t hand_points = 0;
  for (auto _ : state) {
    const auto labels = segmentByModels(preprocessor.cloud(), &scenario.hand, &posed, scenario.object.get(), frame.object_pose);
    hand_points = std::count(labels.begin(), labels.end(), PointLabel::kHand);
    benchmark::DoNotOptimize(labels.data());
  }
  state.counters["points"] = static_cast<double>(preprocessor.cloud().size());
  state.counters["hand_points"] = static_cast<double>(hand_points);
}
BENCHMARK(BM_ModelSegmentation320x240)->Unit(benchmark::kMillisecond);

// The movebox box as the tracker fuses it (paper Eq. 1): twelve views of the box alone turning about
// the camera's y axis, integrated into the default TSDF, its surface extracted and queried by
// nearest vertex (makeFusedObjectShape), as KinematicTracker builds the physics' model.
std::shared_ptr<const ObjectShape> fusedBoxModel(const ObjectShape& box) {
  const RgbdCameraRig rig = sr300CameraRig();
  TsdfVolume volume(TsdfOptions{}, Eigen::Vector3d::Zero());
  const std::vector<Eigen::Vector3d> normals = box.mesh().vertexNormals();
  for (int k = 0; k < 12; ++k) {
    MeshInstance instance;
    instance.mesh = &box.mesh();
    instance.vertex_normals = &normals;
    instance.pose = Eigen::Translation3d(0, 0, 0.45) * Eigen::AngleAxisd(2.0 * M_PI * k / 12, Eigen::Vector3d::UnitY());
    MeshRenderOptions render;
    render.with_color = false;
    const cv::Mat depth = renderMeshes({instance}, rig.depth, Eigen::Isometry3d::Identity(), render).depth_m;
    cv::Mat classes(depth.size(), CV_8UC1, cv::Scalar(static_cast<int>(PixelClass::kBackground)));
    classes.setTo(static_cast<int>(PixelClass::kObject), depth > 0.0f);
    volume.integrate(depth, classes, rig.depth, instance.pose);
  }
  return makeFusedObjectShape(volume.extractSurface(), volume.voxelSizeM(), "fused box");
}

enum class PhysicsObject { kAnalytic, kMesh, kFusedKdTree, kFusedGrid, kFusedGridCold };

// Stages II+III with IK for one frame of five fingertips (the paper: 8 ms on a Ryzen 5700G):
// perturbed-gt kinematics on movebox, frames of the carry phase, mode full, one thread, each frame
// with its rendered depth (the confidences of Eq. 12 count real points).
void runPhysicsFrames(benchmark::State& state, const PipelineOptions& options,
                      PhysicsObject object_kind = PhysicsObject::kAnalytic) {
  static const Scenario scenario = buildScenario("movebox", 480);
  constexpr int kFirst = 130, kLast = 300;
  const RgbdCameraRig rig = sr300CameraRig();
  static const std::vector<cv::Mat> depths = [&] {
    const std::vector<Eigen::Vector3d> object_normals = scenario.object->mesh().vertexNormals();
    std::vector<cv::Mat> out(kLast);
    for (int i = kFirst; i < kLast; ++i) {
      const ScenarioFrame& frame = scenario.frames[i];
      const HandSurfaceMesh hand = tessellateHand(scenario.hand, scenario.hand.pose(frame.theta));
      const std::vector<MeshInstance> instances = frameInstances(scenario, frame, hand, object_normals);
      MeshRenderOptions render;
      render.with_color = false;
      out[i] = renderMeshes(instances, rig.depth, Eigen::Isometry3d::Identity(), render).depth_m;
    }
    return out;
  }();
  PerturbedGroundTruth kinematics(scenario.hand, options.perturb);
  std::vector<HandPose> thetas;
  std::vector<Eigen::Isometry3d> poses;
  for (const auto& f : scenario.frames) {
    GroundTruthFrame gt;
    gt.has_theta = true;
    gt.theta = f.theta;
    gt.object_pose = f.object_pose.matrix();
    gt.tips_visible = {true, false, false, false, true};
    HandPose theta;
    Eigen::Isometry3d pose;
    kinematics.next(gt, &theta, &pose);
    thetas.push_back(theta);
    poses.push_back(pose);
  }
  const ObjectShape* object = scenario.object.get();
  static const std::shared_ptr<const ObjectShape> fused = fusedBoxModel(*scenario.object);
  const auto fresh_grid = [] {
    return makeDistanceGridShape(fused, TsdfOptions{}.voxelSizeM(), TrackerOptions{}.distance_grid_margin_m);
  };
  std::shared_ptr<const ObjectShape> grid;
  if (object_kind == PhysicsObject::kMesh) {
    static const std::unique_ptr<ObjectShape> mesh_object = makeMeshShape(scenario.object->mesh(), "box mesh");
    object = mesh_object.get();
  } else if (object_kind == PhysicsObject::kFusedKdTree) {
    object = fused.get();
  } else if (object_kind == PhysicsObject::kFusedGrid) {
    static const std::shared_ptr<const ObjectShape> warm_grid = fresh_grid();
    object = warm_grid.get();
  }
  // Each pass over the carry phase starts from the state after its first ten frames; with a cold
  // grid also from a grid no query has filled (the ten frames are not timed).
  std::unique_ptr<PhysicsRefiner> refiner;
  const auto start_pass = [&] {
    if (object_kind == PhysicsObject::kFusedGridCold) {
      grid = fresh_grid();
      object = grid.get();
    }
    refiner = std::make_unique<PhysicsRefiner>(scenario.hand, *object, options, RefinementMode::kFull, 30.0, rig);
    for (int warm = kFirst; warm < kFirst + 10; ++warm) refiner->process(warm, thetas[warm], poses[warm], depths[warm]);
  };
  start_pass();
  int i = kFirst + 10;
  for (auto _ : state) {
    const FrameResult r = refiner->process(i, thetas[i], poses[i], depths[i]);
    benchmark::DoNotOptimize(r.theta.data());
    if (++i >= kLast) {  // the held part of the sequence, in order
      i = kFirst + 10;
      state.PauseTiming();
      start_pass();
      state.ResumeTiming();
    }
  }
}
// The deformation solve of a non-rigid object (object/deformation_graph.h) at 300 graph nodes: a
// sphere whose surface carries 300 nodes at the default spacing, squeezed 9 mm at its equator, seen
// from the front; the default iterations and samples, from the identity each time, on one core (the
// samples' blends kept, as the tracker keeps them).
void BM_NonRigidSolve300(benchmark::State& state) {
  const NonRigidOptions options;
  TriangleMesh sphere;
  DeformationGraph graph;
  for (double radius = 0.05; radius < 0.08; radius += 0.0005) {  // the radius whose graph has 300 nodes
    sphere = makeIcosphere(Eigen::Vector3d::Zero(), radius, 5);
    graph = DeformationGraph(sphere.vertices, options);
    if (graph.nodeCount() >= 300) break;
  }
  NonRigidInput input;
  sampleMeshVertices(sphere, options.max_points, &input.model_points, &input.model_normals);
  input.model_blends = graph.blends(input.model_points);  // as the tracker keeps them from frame to frame
  input.camera_from_object.translation() = Eigen::Vector3d(0.0, 0.0, 0.4);
  for (const Eigen::Vector3d& v : sphere.vertices) {
    const Eigen::Vector3d squeezed(v.x() * (1.0 - 0.15 * std::exp(-std::pow(v.z() / 0.03, 2))), v.y(), v.z());
    if (v.z() < 0.0) input.live_points.push_back((input.camera_from_object * squeezed).cast<float>());
  }
  NonRigidResult result;
  for (auto _ : state) {
    graph.resetDeformation();
    result = solveDeformation(graph, input, options);
    benchmark::DoNotOptimize(result.energy_after);
  }
  state.counters["nodes"] = graph.nodeCount();
  state.counters["correspondences"] = result.correspondences;
  state.counters["iterations"] = result.iterations;
  state.counters["rms_mm"] = result.data_rms_mm;
}
BENCHMARK(BM_NonRigidSolve300)->Unit(benchmark::kMillisecond);

void BM_PhysicsFrame(benchmark::State& state) { runPhysicsFrames(state, PipelineOptions()); }
BENCHMARK(BM_PhysicsFrame)->Unit(benchmark::kMillisecond);
// The same with the finger joints' confidences in the IK (ik.seen_joint_rad_weight 2e-3, off by
// default): what they cost.
void BM_PhysicsFrameWithJointConfidences(benchmark::State& state) {
  PipelineOptions options;
  options.ik.seen_joint_rad_weight = 2e-3;
  runPhysicsFrames(state, options);
}
BENCHMARK(BM_PhysicsFrameWithJointConfidences)->Unit(benchmark::kMillisecond);
// The same with Eq. 5 solved by the contact set search (optimizer.contact_set_search) instead of the
// paper's Levenberg-Marquardt from the kinematic state.
void BM_PhysicsFrameContactSetSearch(benchmark::State& state) {
  PipelineOptions options;
  options.optimizer.contact_set_search = true;
  runPhysicsFrames(state, options);
}
BENCHMARK(BM_PhysicsFrameContactSetSearch)->Unit(benchmark::kMillisecond);
// The same with the box given as its triangle mesh (as a recorded object is): every distance query
// goes through the face hierarchy of object/triangle_mesh_distance.
void BM_PhysicsFrameMeshObject(benchmark::State& state) { runPhysicsFrames(state, PipelineOptions(), PhysicsObject::kMesh); }
BENCHMARK(BM_PhysicsFrameMeshObject)->Unit(benchmark::kMillisecond);
// The same on the tracker's own model of the box (fusedBoxModel) as the physics queries it once the
// model is complete: through the distance grid (tracker.distance_grid_margin_m, object/distance_grid.h).
void BM_PhysicsFrameFusedModel(benchmark::State& state) {
  runPhysicsFrames(state, PipelineOptions(), PhysicsObject::kFusedGrid);
}
BENCHMARK(BM_PhysicsFrameFusedModel)->Unit(benchmark::kMillisecond);
// ... and with every query a k-d tree search of the fused surface (tracker.distance_grid_margin_m 0).
void BM_PhysicsFrameFusedModelKdTree(benchmark::State& state) {
  runPhysicsFrames(state, PipelineOptions(), PhysicsObject::kFusedKdTree);
}
BENCHMARK(BM_PhysicsFrameFusedModelKdTree)->Unit(benchmark::kMillisecond);
// ... and through a grid that each pass over the carry phase finds empty: the cost of sampling
// the nodes the hand reaches for the first time.
void BM_PhysicsFrameFusedModelColdGrid(benchmark::State& state) {
  runPhysicsFrames(state, PipelineOptions(), PhysicsObject::kFusedGridCold);
}
BENCHMARK(BM_PhysicsFrameFusedModelColdGrid)->Unit(benchmark::kMillisecond);

// One signed distance to a triangle mesh (the generated box's, 2 mm from its surface), through the
// face hierarchy (range(0) = 0), and the pass over every face that the winding number makes, which
// the sign of a mesh without a closed surface costs (range(0) = 1; the brute-force distance before
// the hierarchy cost about as much).
void BM_MeshSignedDistance(benchmark::State& state) {
  const std::unique_ptr<ObjectShape> box = makeObjectByName("box");
  const TriangleMeshDistance distance(box->mesh(), "box");
  std::vector<Eigen::Vector3d> queries;
  for (const Eigen::Vector3d& p : box->sampleSurface(256, 5)) queries.push_back(p + 0.002 * box->normal(p));
  size_t k = 0;
  for (auto _ : state) {
    const Eigen::Vector3d& p = queries[k++ % queries.size()];
    benchmark::DoNotOptimize(state.range(0) == 0 ? distance.signedDistance(p) : distance.windingNumber(p));
  }
  state.counters["faces"] = static_cast<double>(box->mesh().faces.size());
}
BENCHMARK(BM_MeshSignedDistance)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

// The first 60 frames of movebox as `hoi synth` writes them (SR300 noise), once per run.
const std::filesystem::path& benchSequence() {
  static const std::filesystem::path folder = [] {
    const std::filesystem::path out = std::filesystem::temp_directory_path() / "hoi-bench-movebox60";
    SynthesisOptions options;
    options.scenario = "movebox";
    options.first_frames = 60;
    options.overwrite = true;
    synthesizeScenario(options, out);
    return out;
  }();
  return folder;
}

// Stage I for one frame of `folder`: preprocessing, segmentation, object ICP, articulated hand
// ICP, and (fusing) TSDF fusion while the model is incomplete; not fusing: the model is complete
// (frozen), as for most of a sequence. Frames in order, then the tracker starts again.
// recover false: a frame the health check finds lost is not searched again (recovery costs 0.1-0.3 s).
void trackerFrames(benchmark::State& state, const std::filesystem::path& folder, bool fusing, bool recover = true) {
  TrackerInputs inputs = loadTrackerInputs(folder);
  std::vector<Frame> frames;
  for (int i = 0; i < inputs.source->info().frame_count; ++i) frames.push_back(inputs.source->read(i));
  PipelineOptions options;
  options.tracker.recover = recover;
  options.tracker.completion.complete_at_frame = fusing ? -1 : 0;
  options.tracker.completion.min_frames = 100000;  // keep fusing while measuring the fusing case
  KinematicTracker tracker(*inputs.hand, inputs.source->info().cameras, options.preprocess, options.tracker);
  tracker.initialise(inputs.initial_theta, inputs.initial_object_pose);
  const double scale = inputs.source->info().depth_scale_m;
  tracker.track(frames[0], scale);  // the first frame fits the table and builds the volume
  size_t i = 1;
  for (auto _ : state) {
    const KinematicEstimate e = tracker.track(frames[i], scale);
    benchmark::DoNotOptimize(e.theta.data());
    if (++i >= frames.size()) {
      state.PauseTiming();
      tracker.initialise(inputs.initial_theta, inputs.initial_object_pose);
      tracker.track(frames[0], scale);
      i = 1;
      state.ResumeTiming();
    }
  }
}

// movebox at 320x240 (range(0) = 1: fusing).
void BM_TrackerFrame(benchmark::State& state) { trackerFrames(state, benchSequence(), state.range(0) == 1); }
BENCHMARK(BM_TrackerFrame)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// The benchmark's first dev sequence (a box picked and placed, clutter around it, the independent
// generator of `hoi bench`), its first 60 frames rendered at 320x240 and again at 640x480: the same
// scene at both sizes. The tracker works at 320x240 (tracker.max_tracking_width_px) and keeps the
// full-resolution metres for the physics.
const std::filesystem::path& devSequenceAt(int depth_width) {
  static std::map<int, std::filesystem::path> folders;
  auto it = folders.find(depth_width);
  if (it != folders.end()) return it->second;
  BenchmarkSequenceSpec spec = benchmarkSplit("dev").front();
  spec.depth_width = depth_width;
  spec.depth_height = depth_width * 3 / 4;
  spec.interaction.frames = 60;
  const std::filesystem::path out =
      std::filesystem::temp_directory_path() / ("hoi-bench-" + spec.name + "-" + std::to_string(depth_width));
  std::filesystem::remove_all(out);
  writeBenchmarkSequence(spec, out);
  return folders.emplace(depth_width, out).first->second;
}

// range(0) = 1: with recovery, as `hoi run` tracks (the health check finds most of these frames
// lost, docs/benchmarks.md); 0: every frame tracked once, the cost of the tracking itself.
void BM_TrackerFrameComplete320(benchmark::State& state) {
  trackerFrames(state, devSequenceAt(320), false, state.range(0) == 1);
}
BENCHMARK(BM_TrackerFrameComplete320)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
void BM_TrackerFrameComplete640(benchmark::State& state) {
  trackerFrames(state, devSequenceAt(640), false, state.range(0) == 1);
}
BENCHMARK(BM_TrackerFrameComplete640)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// TSDF integration of one 320x240 frame into a 128^3 volume of 0.3 m: ours (with the per-pixel
// classes and the carving) against OpenCV's TSDF volume (rgbd module, kinfu), same frame, same run.
struct TsdfBenchFrame {
  cv::Mat raw, depth_m, classes;
  PinholeIntrinsics intrinsics;
  Eigen::Isometry3d object_pose;
};
const TsdfBenchFrame& tsdfBenchFrame() {
  static const TsdfBenchFrame frame = [] {
    TrackerInputs inputs = loadTrackerInputs(benchSequence());
    PipelineOptions options;
    KinematicTracker tracker(*inputs.hand, inputs.source->info().cameras, options.preprocess, options.tracker);
    tracker.initialise(inputs.initial_theta, inputs.initial_object_pose);
    const Frame first = inputs.source->read(0);
    tracker.track(first, inputs.source->info().depth_scale_m);
    TsdfBenchFrame f;
    f.raw = first.depth;
    f.depth_m = tracker.filteredDepthMetres().clone();
    f.classes = tracker.pixelClasses().clone();
    f.intrinsics = inputs.source->info().cameras.depth;
    f.object_pose = inputs.initial_object_pose;
    return f;
  }();
  return frame;
}

void BM_TsdfIntegrate128(benchmark::State& state) {
  const TsdfBenchFrame& f = tsdfBenchFrame();
  TsdfVolume volume(TsdfOptions{}, Eigen::Vector3d::Zero());
  for (auto _ : state) volume.integrate(f.depth_m, f.classes, f.intrinsics, f.object_pose);
  state.counters["voxels"] = 128.0 * 128 * 128;
}
BENCHMARK(BM_TsdfIntegrate128)->Unit(benchmark::kMillisecond);

void BM_OpenCvTsdfIntegrate128(benchmark::State& state) {
  const TsdfBenchFrame& f = tsdfBenchFrame();
  const float size = 0.3f, voxel = size / 128;
  // The volume's corner in the camera frame (the same cube about the object's origin as ours).
  const Eigen::Vector3d corner = f.object_pose * Eigen::Vector3d::Constant(-0.5 * voxel * 127);
  cv::Matx44f volume_pose = cv::Matx44f::eye();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) volume_pose(r, c) = static_cast<float>(f.object_pose.linear()(r, c));
    volume_pose(r, 3) = static_cast<float>(corner[r]);
  }
  cv::Ptr<cv::kinfu::Volume> volume = cv::kinfu::makeVolume(cv::kinfu::VolumeType::TSDF, voxel, volume_pose, 0.75f, 0.01f, 64,
                                                             0.0f, cv::Vec3i(128, 128, 128));
  const cv::kinfu::Intr intrinsics(static_cast<float>(f.intrinsics.fx), static_cast<float>(f.intrinsics.fy),
                                   static_cast<float>(f.intrinsics.cx), static_cast<float>(f.intrinsics.cy));
  const float units_per_metre = static_cast<float>(1.0 / kSr300DepthScaleM);
  cv::Mat raw_float;  // OpenCV's volume takes float depth in sensor units
  f.raw.convertTo(raw_float, CV_32F);
  for (auto _ : state) volume->integrate(raw_float, units_per_metre, cv::Matx44f::eye(), intrinsics);
  state.counters["voxels"] = 128.0 * 128 * 128;
}
BENCHMARK(BM_OpenCvTsdfIntegrate128)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace hoi

BENCHMARK_MAIN();
