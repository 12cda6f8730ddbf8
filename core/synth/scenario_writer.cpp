#include "synth/scenario_writer.h"

#include <vector>

#include "hand/hand_mesh.h"
#include "base/error.h"
#include "io/sequence_folder.h"
#include "synth/demo_scenario.h"
#include "io/ground_truth.h"
#include "synth/mesh_renderer.h"
#include "synth/scenario.h"
#include "synth/sensor_noise.h"
#include "synth/sr300_cameras.h"

namespace hoi {
namespace {

SequenceInfo sr300SequenceInfo(const std::string& name) {
  SequenceInfo info;
  info.name = name;
  info.fps = 30.0;
  info.cameras = sr300CameraRig();
  info.depth_scale_m = kSr300DepthScaleM;
  info.color_extension = "png";
  return info;
}

int writeDemo(const SynthesisOptions& options, const std::filesystem::path& out,
              const std::function<void(int, int)>& progress) {
  DemoScenarioOptions demo;
  if (options.frame_count > 0) demo.frame_count = options.frame_count;
  const SequenceInfo info = sr300SequenceInfo("demo");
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

// A flat rectangle as two triangles (for the table and the wall).
TriangleMesh quad(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c, const Eigen::Vector3d& d) {
  TriangleMesh m;
  m.vertices = {a, b, c, d};
  m.faces = {{0, 1, 2}, {0, 2, 3}};
  return m;
}

Eigen::Vector3d objectAlbedo(const std::string& name) {
  if (name == "box") return {0.80, 0.45, 0.15};     // blue (BGR)
  if (name == "bottle") return {0.30, 0.70, 0.25};  // green
  return {0.15, 0.75, 0.90};                        // yellow toy
}

}  // namespace

const std::vector<std::string>& knownScenarios() {
  static const std::vector<std::string> names = {"demo", "movebox", "rotatebottle", "handletoy"};
  return names;
}

int synthesizeScenario(const SynthesisOptions& options, const std::filesystem::path& out,
                       const std::function<void(int, int)>& progress) {
  if (options.frame_count < 0 || options.frame_count > 100000) throw InputError("--frames", "must be in 0..100000");
  if (options.noise != "none" && options.noise != "sr300")
    throw InputError("--noise", "unknown noise model \"" + options.noise + "\"", "use none or sr300");
  if (options.scenario == "demo") return writeDemo(options, out, progress);
  const Scenario scenario = buildScenario(options.scenario, options.frame_count);  // throws for unknown names

  const SequenceInfo info = sr300SequenceInfo(options.scenario);
  SequenceFolderWriter writer(out, info, options.overwrite);
  const HandModel& hand = scenario.hand;
  scenario.hand.save(out / "hand.json");
  saveTriangleMeshPly(scenario.object->mesh(), out / "object.ply");
  const std::vector<Eigen::Vector3d> object_normals = scenario.object->mesh().vertexNormals();
  const double y = scenario.table_height_y_m;
  const TriangleMesh table = quad({-0.6, y, 0.2}, {-0.6, y, 1.0}, {0.6, y, 1.0}, {0.6, y, 0.2});
  const TriangleMesh wall = quad({-0.8, -0.6, 1.0}, {0.8, -0.6, 1.0}, {0.8, y, 1.0}, {-0.8, y, 1.0});
  SensorNoiseOptions noise;
  noise.validate();
  const bool noisy = options.noise == "sr300";
  const Eigen::Isometry3d color_camera_pose = info.cameras.depth_to_color.inverse();

  GroundTruth truth;
  truth.sequence = options.scenario;
  truth.object_name = scenario.object->name();
  truth.object_mesh_file = "object.ply";
  truth.hand_model_file = "hand.json";
  truth.object_mass_kg = scenario.object_mass_kg;
  truth.friction_mu = scenario.friction_mu;
  truth.gravity = scenario.gravity;
  const int total = options.first_frames > 0 ? std::min<int>(options.first_frames, scenario.frames.size())
                                             : static_cast<int>(scenario.frames.size());
  for (const ScenarioFrame& sf : scenario.frames) {
    if (sf.index >= total) break;
    const PosedHand posed = hand.pose(sf.theta);
    const HandSurfaceMesh hand_mesh = tessellateHand(hand, posed);
    std::vector<MeshInstance> instances;
    instances.push_back({&table, nullptr, Eigen::Isometry3d::Identity(), SceneLabel::kBackground, {0.55, 0.6, 0.65}});
    instances.push_back({&wall, nullptr, Eigen::Isometry3d::Identity(), SceneLabel::kBackground, {0.5, 0.5, 0.5}});
    instances.push_back({&scenario.object->mesh(), &object_normals, sf.object_pose, SceneLabel::kObject,
                         objectAlbedo(scenario.object->name())});
    instances.push_back({&hand_mesh.mesh, &hand_mesh.normals, Eigen::Isometry3d::Identity(), SceneLabel::kHand,
                         {0.55, 0.66, 0.88}});
    MeshRenderOptions depth_options;
    depth_options.with_color = false;
    const MeshRenderedView depth_view = renderMeshes(instances, info.cameras.depth, Eigen::Isometry3d::Identity(), depth_options);
    const MeshRenderedView color_view = renderMeshes(instances, *info.cameras.color, color_camera_pose, MeshRenderOptions());
    Frame frame;
    frame.index = sf.index;
    const cv::Mat depth_m = noisy ? applyDepthNoise(depth_view.depth_m, depth_view.normals, info.cameras.depth, noise, options.seed, sf.index)
                                  : depth_view.depth_m;
    frame.depth = quantizeDepth(depth_m, info.depth_scale_m);
    frame.color = noisy ? applyColorNoise(color_view.color, noise, options.seed, sf.index) : color_view.color;
    writer.write(frame);

    GroundTruthFrame gt;
    gt.index = sf.index;
    gt.has_theta = true;
    gt.theta = sf.theta;
    for (int f = 0; f < kFingerCount; ++f) {
      const int s = hand.fingertipSphere(f);
      const Eigen::Vector3d c = posed.centres[s];
      const double r = hand.spheres()[s].radius;
      gt.tips_m[f] = c;
      gt.tips_px[f] = info.cameras.projectToColor(c);
      // Visible when the exact depth at the tip's pixel is the tip's own front surface.
      const Eigen::Vector2d px = info.cameras.depth.project(c);
      const int u = static_cast<int>(std::lround(px.x())), v = static_cast<int>(std::lround(px.y()));
      bool visible = false;
      if (u >= 0 && v >= 0 && u < info.cameras.depth.width && v < info.cameras.depth.height) {
        const float z = depth_view.depth_m.at<float>(v, u);
        visible = depth_view.labels.at<uint8_t>(v, u) == static_cast<uint8_t>(SceneLabel::kHand) && z > c.z() - r - 0.003;
      }
      gt.tips_visible[f] = visible;
      gt.contacts[f] = sf.contacts[f];
    }
    gt.object_pose = sf.object_pose.matrix();
    gt.held = sf.held;
    gt.object_linear_acceleration = sf.object_linear_acceleration;
    gt.object_angular_velocity = sf.object_angular_velocity;
    gt.object_angular_acceleration = sf.object_angular_acceleration;
    truth.frames.push_back(gt);
    if (progress) progress(sf.index + 1, total);
  }
  writeGroundTruth(truth, out / "ground_truth.json");
  writer.finish();
  return writer.framesWritten();
}

}  // namespace hoi
