#include "synth/scenario_writer.h"

#include <vector>

#include "io/error.h"
#include "io/sequence_folder.h"
#include "synth/demo_scenario.h"
#include "synth/sr300_cameras.h"

namespace hoi {

const std::vector<std::string>& knownScenarios() {
  static const std::vector<std::string> names = {"demo"};
  return names;
}

int synthesizeScenario(const SynthesisOptions& options, const std::filesystem::path& out,
                       const std::function<void(int, int)>& progress) {
  if (options.scenario != "demo")
    throw InputError("--scenario", "unknown scenario \"" + options.scenario + "\"",
                     "available: demo");
  if (options.frame_count < 0 || options.frame_count > 100000)
    throw InputError("--frames", "must be in 0..100000");
  DemoScenarioOptions demo;
  if (options.frame_count > 0) demo.frame_count = options.frame_count;

  SequenceInfo info;
  info.name = options.scenario;
  info.fps = 30.0;
  info.cameras = sr300CameraRig();
  info.depth_scale_m = kSr300DepthScaleM;
  info.color_extension = "png";
  SequenceFolderWriter writer(out, info, options.overwrite);
  const Eigen::Isometry3d color_from_depth = info.cameras.depth_to_color;
  for (int i = 0; i < demo.frame_count; ++i) {
    const auto scene = demoScene(i, demo);
    Frame frame;
    frame.index = i;
    frame.depth = quantizeDepth(renderDepth(scene, info.cameras.depth).depth_m, info.depth_scale_m);
    // The colour camera sits at depth_to_color^-1 in the depth-camera (scene) frame.
    frame.color = renderColor(scene, *info.cameras.color, color_from_depth.inverse()).color;
    writer.write(frame);
    if (progress) progress(i + 1, demo.frame_count);
  }
  writer.finish();
  return writer.framesWritten();
}

}  // namespace hoi
