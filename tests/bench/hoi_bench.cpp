// hoi-bench: Google Benchmark targets. Figures and the commands that made them go in
// docs/benchmarks.md; compare ratios measured in the same run.
#include <benchmark/benchmark.h>

#include "synth/demo_scenario.h"
#include "synth/primitive_scene.h"
#include "synth/sr300_cameras.h"
#include "tracking/depth_preprocessing.h"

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

}  // namespace
}  // namespace hoi

BENCHMARK_MAIN();
