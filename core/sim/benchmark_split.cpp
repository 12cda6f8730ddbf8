#include "sim/benchmark_split.h"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "hand/hand_model.h"
#include "base/error.h"
#include "io/sequence_folder.h"
#include "io/ground_truth.h"
#include "sim/skinned_hand.h"
#include "synth/mesh_renderer.h"
#include "synth/sensor_noise.h"
#include "synth/sr300_cameras.h"

namespace hoi {
namespace {

using Vec3 = Eigen::Vector3d;
using Iso = Eigen::Isometry3d;

// SplitMix64: the same draws on every platform and standard library.
class Draw {
 public:
  explicit Draw(uint64_t seed) : state_(seed * 0x9E3779B97F4A7C15ull + 0x632BE59BD9B4E019ull) {}
  double uniform(double lo, double hi) {
    uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    z ^= z >> 31;
    return lo + (hi - lo) * (static_cast<double>(z >> 11) / 9007199254740992.0);
  }

 private:
  uint64_t state_;
};

struct BenchmarkObject {
  std::string id;
  std::string family;  // a sim family, or "mesh" (a bottle written as a PLY and read back)
  double scale;
  ObjectDeformationSpec::Kind deformation = ObjectDeformationSpec::Kind::kNone;
};

// Test objects never appear in dev: other sizes of each family. The deform splits' soft objects
// are their own (a bending foam bar and a denting bottle).
const std::vector<BenchmarkObject>& splitObjects(const std::string& split) {
  using Kind = ObjectDeformationSpec::Kind;
  static const std::vector<BenchmarkObject> dev = {{"box-a", "box", 0.85},       {"cylinder-a", "cylinder", 0.9},
                                                   {"sphere-a", "sphere", 0.85}, {"mug-a", "mug", 1.0},
                                                   {"plate-a", "plate", 0.9},    {"bottle-a", "mesh", 0.9}};
  static const std::vector<BenchmarkObject> test = {{"box-b", "box", 1.15},       {"cylinder-b", "cylinder", 1.1},
                                                    {"sphere-b", "sphere", 1.1},  {"mug-b", "mug", 0.9},
                                                    {"plate-b", "plate", 1.1},    {"bottle-b", "mesh", 1.05}};
  static const std::vector<BenchmarkObject> dev_deform = {{"foam-bar-a", "bar", 0.9, Kind::kBend},
                                                          {"soft-bottle-a", "mesh", 0.95, Kind::kDent}};
  static const std::vector<BenchmarkObject> test_deform = {{"foam-bar-b", "bar", 1.1, Kind::kBend},
                                                           {"soft-bottle-b", "mesh", 1.15, Kind::kDent}};
  if (split == "dev") return dev;
  if (split == "dev-deform") return dev_deform;
  if (split == "test-deform") return test_deform;
  return test;
}

// The mesh family's object: a bottle (a revolved profile) as a closed triangle mesh.
TriangleMesh bottleMesh(double scale) {
  return makeBottle(0.033 * scale, 0.09 * scale, 0.014 * scale, 0.035 * scale)->mesh();
}

// Canonical frames of the mesh family stand along -y, as the primitives' do.
TriangleMesh standingBottleMesh(double scale) {
  TriangleMesh mesh = bottleMesh(scale);
  const Eigen::Matrix3d r = Eigen::AngleAxisd(M_PI / 2, Vec3::UnitX()).toRotationMatrix();  // +z -> -y
  double centre = 0.0;
  for (Vec3& v : mesh.vertices) {
    v = r * v;
    centre += v.y() / mesh.vertices.size();
  }
  for (Vec3& v : mesh.vertices) v.y() -= centre;
  return mesh;
}

std::string twoDigits(int n) {
  std::ostringstream s;
  s << (n < 10 ? "0" : "") << n;
  return s.str();
}

// Look-at pose of a camera (x right, y down, z forward) in the world, image "down" along world +y.
Iso lookAt(const Vec3& eye, const Vec3& target) {
  const Vec3 z = (target - eye).normalized();
  const Vec3 down(0, 1, 0);
  const Vec3 y = (down - down.dot(z) * z).normalized();
  Iso pose = Iso::Identity();
  pose.linear().col(0) = y.cross(z);
  pose.linear().col(1) = y;
  pose.linear().col(2) = z;
  pose.translation() = eye;
  return pose;
}

// The quad a-b-c-d as a grid of 5 cm cells: the renderer drops a triangle with a corner behind
// the camera's near plane, so a large surface must not be a single pair of triangles.
TriangleMesh quad(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  const int n = std::max(1, static_cast<int>(std::ceil(std::max((b - a).norm(), (d - a).norm()) / 0.05)));
  TriangleMesh m;
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j) {
      const double s = static_cast<double>(i) / n, t = static_cast<double>(j) / n;
      m.vertices.push_back((1 - s) * ((1 - t) * a + t * d) + s * ((1 - t) * b + t * c));
    }
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const int v00 = i * (n + 1) + j, v10 = (i + 1) * (n + 1) + j;
      m.faces.push_back({v00, v10, v10 + 1});
      m.faces.push_back({v00, v10 + 1, v00 + 1});
    }
  return m;
}

Eigen::Vector3d familyAlbedo(const std::string& family) {
  if (family == "box") return {0.80, 0.45, 0.15};
  if (family == "cylinder") return {0.25, 0.25, 0.80};
  if (family == "sphere") return {0.15, 0.75, 0.90};
  if (family == "mug") return {0.85, 0.85, 0.85};
  if (family == "plate") return {0.12, 0.12, 0.14};  // dark: the sensor loses some of it
  if (family == "bar") return {0.90, 0.80, 0.25};
  return {0.30, 0.70, 0.25};
}

}  // namespace

const std::vector<std::string>& benchmarkSplitNames() {
  static const std::vector<std::string> names = {"dev", "test", "dev-deform", "test-deform"};
  return names;
}

std::string benchmarkGeneratorVersion() { return "hoi-bench-split/3"; }

namespace {

// The draws every sequence makes, in the order the first splits made them (their frames stay).
void drawInteraction(BenchmarkSequenceSpec& s, const BenchmarkObject& object, double mass_lo, double mass_hi) {
  Draw draw(s.seed);
  InteractionSpec& sim = s.interaction;
  const double mass = draw.uniform(mass_lo, mass_hi), mu = draw.uniform(0.3, 1.0);
  if (object.family == "mesh") {
    sim.object.family = "mesh";
    sim.object.mass_kg = mass;
    sim.object.friction_mu = mu;
    // The PLY is written beside the sequence by writeBenchmarkSequence.
    sim.object.mesh_file = "source-object.ply";
  } else {
    sim.object = makeSimObject(object.family, object.scale, mass, mu);
  }
  sim.hand.hand_length_m = 0.18 * draw.uniform(0.85, 1.15);
  sim.hand.palm_width_m = 0.085 * draw.uniform(0.85, 1.15);
  sim.hand.width_scale = draw.uniform(0.85, 1.15);
  sim.object_position_m = Vec3(draw.uniform(-0.03, 0.03), 0.0, draw.uniform(0.47, 0.53));
  sim.object_yaw_rad = draw.uniform(-0.35, 0.35);
  sim.lift_m = draw.uniform(0.07, 0.12);
  sim.turn_rad = draw.uniform(-0.6, 0.6);
  // The rendered skin's shape (drawn last, so that the draws above stay those of earlier splits).
  s.skin.finger_flatness = draw.uniform(0.05, 0.2);
  s.skin.forearm_flatness = draw.uniform(0.1, 0.25);
  s.skin.forearm_taper = draw.uniform(0.1, 0.35);
  sim.frames = 120;
  sim.seed = s.seed;
}

}  // namespace

std::vector<BenchmarkSequenceSpec> benchmarkSplit(const std::string& split) {
  const auto& names = benchmarkSplitNames();
  if (std::find(names.begin(), names.end(), split) == names.end())
    throw InputError("--split " + split, "is not a split",
                     "use dev (to choose parameters) or test (to report); dev-deform and test-deform for deforming objects");
  const bool deform = split == "dev-deform" || split == "test-deform";
  std::vector<BenchmarkSequenceSpec> out;
  const auto& objects = splitObjects(split);
  const unsigned base_seed = split == "dev" ? 1000 : split == "test" ? 2000 : split == "dev-deform" ? 3000 : 4000;
  static const char* kTasks[3] = {"pick-place", "slide", "drop"};
  int n = 0;
  for (size_t o = 0; o < objects.size(); ++o)
    for (int c = 0; c < 2; ++c, ++n) {
      BenchmarkSequenceSpec s;
      s.split = split;
      s.object = objects[o].id;
      s.camera = c == 0 ? "third-person" : "egocentric";
      s.seed = base_seed + static_cast<unsigned>(n);
      const bool high_resolution = n % 2 == 1;
      s.depth_width = high_resolution ? 640 : 320;
      s.depth_height = high_resolution ? 480 : 240;
      s.clutter = n % 2 == 0 || n % 3 == 0;
      s.other_hand = n % 3 == 1;
      if (deform) {
        // Soft objects are light (foam, thin plastic); each is carried (the field sets in as it is lifted).
        drawInteraction(s, objects[o], 0.03, 0.12);
        s.interaction.task = kTasks[0];
        s.deformation.kind = objects[o].deformation;
        if (s.deformation.kind == ObjectDeformationSpec::Kind::kBend) {
          s.deformation.amplitude = 0.3;  // 17 degrees each way
          s.deformation.width_m = 0.02;
        } else {
          s.deformation.amplitude = 0.009;
          s.deformation.width_m = 0.015;
        }
        s.name = split.substr(0, split.find('-')) + "-deform-" + twoDigits(n + 1) + "-" + s.object + "-" +
                 objectDeformationKindName(s.deformation.kind) + "-" + s.camera;
      } else {
        drawInteraction(s, objects[o], 0.05, 0.8);
        // A thin plate cannot be pinched off the table: it is slid.
        s.interaction.task =
            n % 6 == 2 || objects[o].family == "plate" ? kTasks[1] : (n % 6 == 5 ? kTasks[2] : kTasks[0]);
        s.name = split + "-" + twoDigits(n + 1) + "-" + s.object + "-" + s.camera;
      }
      s.interaction.name = s.name;
      out.push_back(std::move(s));
    }
  return out;
}

std::vector<BenchmarkSequenceSpec> filterBenchmarkSplit(const std::vector<BenchmarkSequenceSpec>& split,
                                                        const std::string& filter) {
  std::vector<BenchmarkSequenceSpec> kept;
  for (const auto& s : split)
    if (filter.empty() || s.name.find(filter) != std::string::npos) kept.push_back(s);
  if (kept.empty())
    throw InputError("--filter " + filter, "matches no sequence of the split", "see the names with --list");
  return kept;
}

nlohmann::json benchmarkListingJson(const std::vector<BenchmarkSequenceSpec>& split) {
  nlohmann::json list = nlohmann::json::array();
  for (const auto& s : split)
    list.push_back({{"name", s.name},
                    {"split", s.split},
                    {"object", s.object},
                    {"family", s.interaction.object.family},
                    {"camera", s.camera},
                    {"depth_size", {s.depth_width, s.depth_height}},
                    {"task", s.interaction.task},
                    {"clutter", s.clutter},
                    {"other_hand", s.other_hand},
                    {"mass_kg", s.interaction.object.mass_kg},
                    {"friction_mu", s.interaction.object.friction_mu},
                    {"seed", s.seed},
                    {"frames", s.interaction.frames}});
  for (size_t k = 0; k < split.size(); ++k)
    if (split[k].deformation.active())  // (the rigid splits' listings, and so their cache stamps, stay)
      list[k]["deformation"] = {{"kind", objectDeformationKindName(split[k].deformation.kind)},
                                {"amplitude", split[k].deformation.amplitude},
                                {"width_m", split[k].deformation.width_m}};
  return list;
}

void prepareBenchmarkObject(BenchmarkSequenceSpec& spec, const std::filesystem::path& folder) {
  if (spec.interaction.object.family != "mesh" || spec.interaction.object.mesh_file != "source-object.ply") return;
  double scale = 1.0;
  for (const auto& o : splitObjects(spec.split))
    if (o.id == spec.object) scale = o.scale;
  std::filesystem::create_directories(folder);
  saveTriangleMeshPly(standingBottleMesh(scale), folder / "source-object.ply");
  spec.interaction.object.mesh_file = folder / "source-object.ply";
}

Iso benchmarkCameraPoseInWorld(const BenchmarkSequenceSpec& spec, const SimulatedInteraction& sim) {
  if (spec.camera != "egocentric") return Iso::Identity();
  // The person's eyes: above the table on the hand's side, left of the right arm (which reaches
  // from the camera's side along -z), looking down past the forearm at the object.
  const Vec3 centre = sim.frames.front().object_pose.translation();
  return lookAt(centre + Vec3(-0.16, -0.40, -0.24), centre + Vec3(0.03, 0.0, 0.0));
}

ObjectDeformationField benchmarkDeformation(const BenchmarkSequenceSpec& spec, const SimulatedInteraction& sim) {
  return ObjectDeformationField(spec.deformation, sim, benchmarkCameraPoseInWorld(spec, sim).translation());
}

void writeBenchmarkSequence(const BenchmarkSequenceSpec& spec_in, const std::filesystem::path& out,
                            const std::function<void(int, int)>& progress) {
  BenchmarkSequenceSpec spec = spec_in;
  std::filesystem::create_directories(out);
  const std::string family = spec.interaction.object.family;
  prepareBenchmarkObject(spec, out);
  const SimulatedInteraction sim = simulateInteraction(spec.interaction);

  // Cameras: the SR300 rig, depth at the sequence's size; the depth camera's pose in the world.
  SequenceInfo info;
  info.name = spec.name;
  info.fps = spec.interaction.fps;
  info.cameras = sr300CameraRig();
  if (spec.depth_width == 640) {
    PinholeIntrinsics& k = info.cameras.depth;
    k = PinholeIntrinsics{640, 480, 2 * k.fx, 2 * k.fy, 2 * k.cx + 0.5, 2 * k.cy + 0.5};
  }
  info.depth_scale_m = kSr300DepthScaleM;
  info.color_extension = "png";
  const Iso world_from_camera = benchmarkCameraPoseInWorld(spec, sim);
  const Iso camera_from_world = world_from_camera.inverse();
  const Iso world_from_color = world_from_camera * info.cameras.depth_to_color.inverse();

  // The scene that does not move: the table, a wall behind it, clutter, the other hand.
  // The rendered hand: a skinned mesh on the simulated hand's chain (sim/skinned_hand.h).
  const SkinnedHand skin = buildSkinnedHand(sim.hand, sim.hand_geoms, spec.skin);
  const double y = spec.interaction.table_height_y_m;
  std::vector<TriangleMesh> props;
  std::vector<Eigen::Vector3d> prop_albedo;
  std::vector<SceneLabel> prop_label;
  const auto addProp = [&](TriangleMesh mesh, const Eigen::Vector3d& albedo, SceneLabel label) {
    props.push_back(std::move(mesh));
    prop_albedo.push_back(albedo);
    prop_label.push_back(label);
  };
  addProp(quad({-0.8, y, 0.0}, {-0.8, y, 1.2}, {0.8, y, 1.2}, {0.8, y, 0.0}), {0.55, 0.6, 0.65}, SceneLabel::kBackground);
  addProp(quad({-1.0, -0.8, 1.2}, {1.0, -0.8, 1.2}, {1.0, y, 1.2}, {-1.0, y, 1.2}), {0.5, 0.5, 0.5}, SceneLabel::kBackground);
  if (spec.clutter) {
    ShapePrimitive can;
    can.kind = ShapePrimitive::Kind::kCylinder;
    can.size_m = Vec3(0.03, 0.05, 0);
    can.pose = Iso(Eigen::Translation3d(0.21, y - 0.05, 0.60)) * Eigen::AngleAxisd(M_PI / 2, Vec3::UnitX());
    addProp(tessellatePrimitive(can), {0.2, 0.3, 0.7}, SceneLabel::kBackground);
    ShapePrimitive book;
    book.kind = ShapePrimitive::Kind::kBox;
    book.size_m = Vec3(0.07, 0.015, 0.05);
    book.pose = Iso(Eigen::Translation3d(-0.16, y - 0.015, 0.66)) * Eigen::AngleAxisd(0.4, Vec3::UnitY());
    addProp(tessellatePrimitive(book), {0.6, 0.2, 0.5}, SceneLabel::kBackground);
    ShapePrimitive ball;
    ball.kind = ShapePrimitive::Kind::kSphere;
    ball.size_m = Vec3(0.025, 0, 0);
    ball.pose = Iso(Eigen::Translation3d(0.14, y - 0.025, 0.40));
    addProp(tessellatePrimitive(ball), {0.3, 0.8, 0.8}, SceneLabel::kBackground);
  }
  if (spec.other_hand) {
    // The simulated right hand, palm down on the table with the fingers away, mirrored to a left hand.
    HandPose theta = sim.hand.restPose();
    Iso wrist = Iso::Identity();
    wrist.linear().col(0) = Vec3(1, 0, 0);
    wrist.linear().col(1) = Vec3(0, 0, 1);
    wrist.linear().col(2) = Vec3(0, -1, 0);
    wrist.translation() = Vec3(0.23, y - 0.025, 0.42);
    setWristInTheta(theta, wrist, theta);
    TriangleMesh left = skin.posed(sim.hand.pose(theta));
    for (Vec3& v : left.vertices) v.x() = -v.x();
    for (auto& f : left.faces) std::swap(f[1], f[2]);  // the mirror turns the winding inside out
    addProp(left, {0.5, 0.62, 0.85}, SceneLabel::kHand);
  }
  std::vector<std::vector<Eigen::Vector3d>> prop_normals;
  for (const TriangleMesh& p : props) prop_normals.push_back(p.vertexNormals());
  const TriangleMesh& object_mesh = sim.object->mesh();
  const std::vector<Eigen::Vector3d> object_normals = object_mesh.vertexNormals();
  // A deforming object is rendered through its field, frame by frame, from a finer rest mesh.
  const ObjectDeformationField deformation = benchmarkDeformation(spec, sim);
  const TriangleMesh deformable_rest = deformation.active() ? deformableRestMesh(object_mesh) : TriangleMesh();

  SequenceFolderWriter writer(out, info, true);
  HandModel::makeDefaultRightHand().save(out / "hand.json");  // the tracker's hand, not the truth's
  sim.hand.save(out / "true-hand.json");
  saveTriangleMeshPly(object_mesh, out / "object.ply");

  GroundTruth truth;
  truth.sequence = spec.name;
  truth.object_name = "bench-" + spec.object;  // not a generated scenario's analytic object
  truth.object_mesh_file = "object.ply";
  truth.hand_model_file = "hand.json";
  truth.true_hand_file = "true-hand.json";
  truth.tip_point = "distal surface";
  truth.simulator = sim.simulator;
  truth.camera = spec.camera;
  truth.object_mass_kg = sim.mass.mass_kg;
  truth.friction_mu = spec.interaction.object.friction_mu;
  truth.gravity = camera_from_world.linear() * sim.gravity;
  truth.object_centre_of_mass_m = sim.mass.centre_of_mass;
  truth.object_inertia_kg_m2 = sim.mass.inertia;

  SensorNoiseOptions noise;
  Sr300ArtefactOptions artefacts;
  noise.validate();
  artefacts.validate();
  cv::Mat previous_depth;
  const int total = static_cast<int>(sim.frames.size());
  for (const SimulatedFrame& sf : sim.frames) {
    const PosedHand posed = sim.hand.pose(sf.theta);
    const TriangleMesh hand_mesh = skin.posed(posed);
    const std::vector<Eigen::Vector3d> hand_normals = hand_mesh.vertexNormals();
    std::vector<MeshInstance> instances;
    for (size_t k = 0; k < props.size(); ++k)
      instances.push_back({&props[k], &prop_normals[k], Iso::Identity(), prop_label[k], prop_albedo[k]});
    const TriangleMesh deformed = deformation.active() ? deformation.deformedMesh(deformable_rest, sf.index) : TriangleMesh();
    const std::vector<Eigen::Vector3d> deformed_normals = deformed.vertexNormals();
    if (deformation.active())
      instances.push_back({&deformed, &deformed_normals, sf.object_pose, SceneLabel::kObject, familyAlbedo(family)});
    else
      instances.push_back({&object_mesh, &object_normals, sf.object_pose, SceneLabel::kObject, familyAlbedo(family)});
    instances.push_back({&hand_mesh, &hand_normals, Iso::Identity(), SceneLabel::kHand, {0.55, 0.66, 0.88}});
    MeshRenderOptions depth_options;  // with colour: the grey level at the depth camera (dark surfaces)
    const MeshRenderedView depth_view = renderMeshes(instances, info.cameras.depth, world_from_camera, depth_options);
    const MeshRenderedView color_view = renderMeshes(instances, *info.cameras.color, world_from_color, MeshRenderOptions());
    cv::Mat grey;
    cv::Mat grey8;
    cv::cvtColor(depth_view.color, grey8, cv::COLOR_BGR2GRAY);
    grey8.convertTo(grey, CV_32FC1, 1.0 / 255.0);
    const cv::Mat artefacted = applySr300Artefacts(depth_view.depth_m, previous_depth, grey, info.cameras.depth, artefacts,
                                                   spec.seed, sf.index);
    previous_depth = artefacted;
    Frame frame;
    frame.index = sf.index;
    frame.depth = quantizeDepth(applyDepthNoise(artefacted, depth_view.normals, info.cameras.depth, noise, spec.seed, sf.index),
                                info.depth_scale_m);
    frame.color = applyColorNoise(color_view.color, noise, spec.seed, sf.index);
    writer.write(frame);

    GroundTruthFrame gt;
    gt.index = sf.index;
    gt.has_theta = true;
    gt.theta = sf.theta;
    setWristInTheta(gt.theta, camera_from_world * wristFromTheta(sf.theta), sf.theta);
    const std::array<Vec3, kFingerCount> clicked = sim.clickedTips(sf);
    for (int f = 0; f < kFingerCount; ++f) {
      const Vec3 tip = camera_from_world * clicked[f];
      gt.tips_m[f] = tip;
      gt.tips_px[f] = info.cameras.projectToColor(tip);
      // Seen in depth: the exact depth at the pixel of the distal phalanx's end is its own surface.
      Vec3 inner = tip;
      for (size_t g = 0; g < sim.hand_geoms.size(); ++g)
        if (sim.hand_geoms[g].finger == f)
          inner = camera_from_world *
                  (posed.joint_frames[sim.hand_geoms[g].joint] * (sim.hand_geoms[g].shape.pose * Vec3(0, 0, sim.hand_geoms[g].shape.size_m.y())));
      const double radius = sim.tip_radius_m[f];
      const Eigen::Vector2d px = info.cameras.depth.project(inner);
      const int u = static_cast<int>(std::lround(px.x())), v = static_cast<int>(std::lround(px.y()));
      bool visible = false;
      if (u >= 0 && v >= 0 && u < info.cameras.depth.width && v < info.cameras.depth.height)
        visible = depth_view.labels.at<uint8_t>(v, u) == static_cast<uint8_t>(SceneLabel::kHand) &&
                  depth_view.depth_m.at<float>(v, u) > inner.z() - radius - 0.003;
      gt.tips_visible[f] = visible;
      GroundTruthContact& c = gt.contacts[f];
      c.in_contact = sf.tip_touching[f];
      c.force = camera_from_world.linear() * sf.tip_force_n[f];
      c.loaded = c.in_contact && c.force.norm() > 0.05;
      if (c.in_contact) {
        c.point = camera_from_world * sf.tip_contact_point_m[f];
        c.normal = camera_from_world.linear() * sf.tip_contact_normal[f];
      }
    }
    gt.object_pose = (camera_from_world * sf.object_pose).matrix();
    gt.held = sf.held;
    gt.object_on_support = sf.on_support;
    gt.object_linear_acceleration = camera_from_world.linear() * sf.object_linear_acceleration;
    gt.object_angular_velocity = camera_from_world.linear() * sf.object_angular_velocity;
    gt.object_angular_acceleration = camera_from_world.linear() * sf.object_angular_acceleration;
    truth.frames.push_back(gt);
    if (progress) progress(sf.index + 1, total);
  }
  writeGroundTruth(truth, out / "ground_truth.json");
  writer.finish();
}

}  // namespace hoi
