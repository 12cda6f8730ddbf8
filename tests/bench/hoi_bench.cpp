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
    const std::vector<MeshInstance> instances = {
        {&scenario.object->mesh(), &object_normals, frame.object_pose, SceneLabel::kObject, {}},
        {&hand.mesh, &hand.normals, Eigen::Isometry3d::Identity(), SceneLabel::kHand, {}}};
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
  const std::vector<MeshInstance> instances = {
      {&scenario.object->mesh(), &object_normals, frame.object_pose, SceneLabel::kObject, {}},
      {&hand.mesh, &hand.normals, Eigen::Isometry3d::Identity(), SceneLabel::kHand, {}}};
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

// Stages II+III with IK for one frame of five fingertips (the paper: 8 ms on a Ryzen 5700G):
// perturbed-gt kinematics on movebox, frames of the carry phase, mode full, one thread.
void BM_PhysicsFrame(benchmark::State& state) {
  static const Scenario scenario = buildScenario("movebox", 480);
  const RgbdCameraRig rig = sr300CameraRig();
  PipelineOptions options;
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
  PhysicsRefiner refiner(scenario.hand, *scenario.object, options, RefinementMode::kFull, 30.0, rig);
  const cv::Mat depth(240, 320, CV_32FC1, cv::Scalar(0.0f));
  int i = 140;
  for (int warm = 130; warm < 140; ++warm) refiner.process(warm, thetas[warm], poses[warm], depth);
  for (auto _ : state) {
    const FrameResult r = refiner.process(i, thetas[i], poses[i], depth);
    benchmark::DoNotOptimize(r.theta.data());
    if (++i >= 300) {  // the held part of the sequence, in order
      i = 140;
      refiner.reset();
    }
  }
}
BENCHMARK(BM_PhysicsFrame)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace hoi

BENCHMARK_MAIN();
