#include "synth/ijcv16_import.h"

#include <array>
#include <fstream>
#include <limits>
#include <optional>
#include <sstream>

#include "geometry/rigid_transform.h"
#include "base/error.h"
#include "io/sequence_folder.h"
#include "object/object_shape.h"
#include "physics/contact_wrench.h"
#include "physics/physics_options.h"
#include "io/ground_truth.h"
#include "synth/mesh_renderer.h"
#include "synth/sensor_noise.h"
#include "synth/sphere_mesh_fit.h"
#include "synth/sr300_cameras.h"

namespace hoi {
namespace fs = std::filesystem;
namespace {

std::ifstream openRequired(const fs::path& path) {
  std::error_code ec;
  if (!fs::exists(path, ec))
    throw InputError(path.string(), "missing", "the ijcv16 folder needs the .OFF, .SKIN, .MOTION and .VOI files of each model");
  std::ifstream in(path);
  if (!in) throw InputError(path.string(), "cannot be opened");
  return in;
}

TriangleMesh readOff(const fs::path& path) {
  std::ifstream in = openRequired(path);
  std::string tag;
  int nv = 0, nf = 0, ne = 0;
  if (!(in >> tag >> nv >> nf >> ne) || tag != "OFF" || nv <= 0 || nf <= 0)
    throw InputError(path.string(), "not an OFF mesh (expected 'OFF' and vertex/face counts)");
  // A vertex takes at least 6 bytes ("0 0 0\n"), a face 8 ("3 0 1 2\n"): counts the file cannot
  // hold are refused before anything is allocated.
  std::error_code size_error;
  const std::uintmax_t bytes = fs::file_size(path, size_error);
  if (size_error || static_cast<std::uintmax_t>(nv) * 6 + static_cast<std::uintmax_t>(nf) * 8 > bytes)
    throw InputError(path.string(), "announces " + std::to_string(nv) + " vertices and " + std::to_string(nf) +
                                        " faces, more than its " + std::to_string(bytes) + " bytes can hold");
  TriangleMesh mesh;
  mesh.vertices.resize(nv);
  for (auto& v : mesh.vertices) {
    double x, y, z;
    if (!(in >> x >> y >> z)) throw InputError(path.string(), "truncated vertex list");
    v = Eigen::Vector3d(x, y, z) * 0.001;  // mm -> m
  }
  for (int f = 0; f < nf; ++f) {
    int count, a, b, c;
    if (!(in >> count >> a >> b >> c) || count != 3) throw InputError(path.string(), "face " + std::to_string(f) + " is not a triangle");
    mesh.faces.push_back({a, b, c});
  }
  mesh.validate(path.string());
  return mesh;
}

std::string trim(const std::string& s) {
  const size_t a = s.find_first_not_of(" \t\r\n"), b = s.find_last_not_of(" \t\r\n");
  return a == std::string::npos ? std::string() : s.substr(a, b - a + 1);
}

void readMotion(const fs::path& path, SkinnedModel& model) {
  std::ifstream in = openRequired(path);
  std::string line;
  int line_number = 0;
  while (std::getline(in, line)) {
    ++line_number;
    const std::string t = trim(line);
    if (t.empty()) continue;
    std::istringstream numbers(t);
    double v[12];
    int n = 0;
    while (n < 12 && numbers >> v[n]) ++n;
    if (n == 12) {
      if (model.motion.empty()) throw InputError(path.string() + ":" + std::to_string(line_number), "motion before a bone name");
      Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
      Eigen::Matrix3d r;
      r << v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7], v[8];  // row-major
      T.linear() = r;
      T.translation() = Eigen::Vector3d(v[9], v[10], v[11]) * 0.001;
      if (!T.matrix().allFinite()) throw InputError(path.string() + ":" + std::to_string(line_number), "NaN in the motion");
      model.motion.back().push_back(T);
    } else {
      model.bones.push_back(t);
      model.motion.emplace_back();
    }
  }
  if (model.bones.empty()) throw InputError(path.string(), "no bones");
  for (size_t b = 0; b < model.bones.size(); ++b)
    if (model.motion[b].size() != model.motion[0].size() || model.motion[b].size() < 2)
      throw InputError(path.string(), "bone \"" + model.bones[b] + "\" has " + std::to_string(model.motion[b].size()) +
                                          " frames, the first bone " + std::to_string(model.motion[0].size()));
}

void readSkin(const fs::path& path, SkinnedModel& model) {
  std::ifstream in = openRequired(path);
  std::string line;
  int bone_count = 0;
  if (!std::getline(in, line) || !(std::istringstream(line) >> bone_count) || bone_count != static_cast<int>(model.bones.size()))
    throw InputError(path.string(), "bone count differs from the .MOTION file (" + std::to_string(model.bones.size()) + ")");
  std::getline(in, line);  // bone names (they contain spaces): the .MOTION order is checked instead
  std::string expected;
  for (const auto& b : model.bones) expected += (expected.empty() ? "" : " ") + b;
  if (trim(line) != expected) throw InputError(path.string(), "bone names differ from the .MOTION file");
  model.weights.resize(model.rest_mesh.vertices.size());
  for (size_t v = 0; v < model.weights.size(); ++v) {
    if (!std::getline(in, line)) throw InputError(path.string(), "has weights for " + std::to_string(v) + " of " +
                                                                   std::to_string(model.weights.size()) + " vertices");
    std::istringstream row(line);
    double sum = 0.0;
    for (int b = 0; b < bone_count; ++b) {
      float w;
      if (!(row >> w)) throw InputError(path.string() + ":" + std::to_string(v + 3), "needs " + std::to_string(bone_count) + " weights");
      if (w > 0.0f) model.weights[v].push_back({b, w});
      sum += w;
    }
    if (std::abs(sum - 1.0) > 0.02) throw InputError(path.string() + ":" + std::to_string(v + 3), "weights do not sum to 1");
    for (auto& bw : model.weights[v]) bw.second = static_cast<float>(bw.second / sum);  // exact partition of unity
  }
}

std::vector<int> readFingertipVertices(const fs::path& path, int vertex_count) {
  std::ifstream in = openRequired(path);
  std::vector<int> first_group;
  int v;
  while (first_group.size() < 5 && in >> v) {
    if (v < 0 || v >= vertex_count) throw InputError(path.string(), "vertex " + std::to_string(v) + " out of range");
    first_group.push_back(v);
  }
  if (first_group.size() != 5) throw InputError(path.string(), "needs five fingertip vertices");
  // The file lists pinky .. thumb (bones RFing.0 .. RFing.4); the project is thumb-first.
  return {first_group[4], first_group[3], first_group[2], first_group[1], first_group[0]};
}

}  // namespace

std::vector<Eigen::Vector3d> SkinnedModel::posedVertices(int frame) const {
  std::vector<Eigen::Isometry3d> blend(bones.size());
  for (size_t b = 0; b < bones.size(); ++b) blend[b] = motion[b][frame] * motion[b][0].inverse();
  std::vector<Eigen::Vector3d> out(rest_mesh.vertices.size(), Eigen::Vector3d::Zero());
  for (size_t v = 0; v < out.size(); ++v)
    for (const auto& [b, w] : weights[v]) out[v] += w * (blend[b] * rest_mesh.vertices[v]);
  return out;
}

SkinnedModel loadSkinnedModel(const fs::path& folder, const std::string& prefix) {
  SkinnedModel model;
  model.name = prefix;
  model.rest_mesh = readOff(folder / (prefix + ".OFF"));
  readMotion(folder / (prefix + ".MOTION"), model);
  readSkin(folder / (prefix + ".SKIN"), model);
  return model;
}

namespace {

// The hand's surface without the forearm (the sphere-mesh ends at the wrist): what the sphere-mesh
// hand is fitted to. Bone 0 is the lower arm.
std::vector<int> handSurfaceWithoutForearm(const SkinnedModel& hand) {
  std::vector<int> surface;
  for (size_t v = 0; v < hand.weights.size(); ++v) {
    double forearm = 0.0;
    for (const auto& [bone, w] : hand.weights[v])
      if (bone == 0) forearm += w;
    if (forearm <= 0.5) surface.push_back(static_cast<int>(v));
  }
  return surface;
}

fs::path recordedSequenceFolder(const fs::path& dir, int sequence) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw InputError(dir.string(), "ijcv16 folder not found", "give the folder holding Models/");
  fs::path models = dir / "Models" / std::to_string(sequence);
  if (sequence >= 0 && sequence < 10 && !fs::is_directory(models, ec))
    models = dir / "Models" / ("0" + std::to_string(sequence));  // the hand-only sequences are named 08, 09
  if (!fs::is_directory(models, ec))
    throw InputError(models.string(), "sequence folder not found", "available: 8-14 (hand alone), 15 (ball), 20 (cube)");
  return models;
}

// The sphere-mesh hand fitted to one posed frame of the recorded hand: its size and pose from the
// fingertip ends in the first frame (fit empty), then theta continued from the frame before.
void fitNextFrame(const std::vector<Eigen::Vector3d>& vertices, const std::vector<int>& hand_surface,
                  const std::vector<int>& tip_vertices, std::optional<SphereMeshFit>& fit) {
  std::vector<Eigen::Vector3f> surface;
  surface.reserve(hand_surface.size());
  for (int v : hand_surface) surface.push_back(vertices[v].cast<float>());
  if (!fit) {
    std::array<Eigen::Vector3d, kFingerCount> ends;
    for (int f = 0; f < kFingerCount; ++f) ends[f] = vertices[tip_vertices[f]];
    fit = fitSphereMeshHand(surface, ends);
  } else {
    fit = refitSphereMeshHand(fit->hand, fit->theta, surface);
  }
}

}  // namespace

std::vector<HandPose> fitRecordedHandMotion(const fs::path& dir, int sequence, int frame_count,
                                            const std::function<void(int, int)>& progress) {
  const fs::path models = recordedSequenceFolder(dir, sequence);
  const SkinnedModel hand = loadSkinnedModel(models, "Model_Hand_R");
  const std::vector<int> tip_vertices = readFingertipVertices(models / "Model_Hand_R.VOI", static_cast<int>(hand.rest_mesh.vertices.size()));
  const std::vector<int> hand_surface = handSurfaceWithoutForearm(hand);
  const int recorded = hand.frameCount() - 1;  // frame 0 is the rest pose
  const int frames = frame_count > 0 ? std::min(frame_count, recorded) : recorded;
  std::vector<HandPose> poses;
  std::optional<SphereMeshFit> fit;
  for (int i = 0; i < frames; ++i) {
    fitNextFrame(hand.posedVertices(i + 1), hand_surface, tip_vertices, fit);
    poses.push_back(fit->theta);
    if (progress) progress(i + 1, frames);
  }
  return poses;
}

int importIjcv16Sequence(const fs::path& dir, const Ijcv16ImportOptions& options, const fs::path& out,
                         const std::function<void(int, int)>& progress) {
  const fs::path models = recordedSequenceFolder(dir, options.sequence);
  std::string object_prefix;
  for (const auto& entry : fs::directory_iterator(models)) {
    const std::string file = entry.path().filename().string();
    if (file.rfind("Model_Object_", 0) == 0 && entry.path().extension() == ".OFF") object_prefix = entry.path().stem().string();
  }
  if (object_prefix.empty()) throw InputError(models.string(), "has no Model_Object_*.OFF");
  const SkinnedModel hand = loadSkinnedModel(models, "Model_Hand_R");
  const SkinnedModel object = loadSkinnedModel(models, object_prefix);
  const std::vector<int> tip_vertices = readFingertipVertices(models / "Model_Hand_R.VOI", static_cast<int>(hand.rest_mesh.vertices.size()));
  const int recorded = std::min(hand.frameCount(), object.frameCount()) - 1;  // frame 0 is the rest pose
  const int frames = options.frame_count > 0 ? std::min(options.frame_count, recorded) : recorded;
  if (options.noise != "none" && options.noise != "sr300") throw InputError("--noise", "use none or sr300");

  SequenceInfo info;
  info.name = "ijcv16-" + std::to_string(options.sequence);
  info.fps = 30.0;
  info.cameras = sr300CameraRig();
  info.depth_scale_m = kSr300DepthScaleM;
  SequenceFolderWriter writer(out, info, options.overwrite);
  saveTriangleMeshPly(object.rest_mesh, out / "object.ply");
  const auto object_shape = makeMeshShape(object.rest_mesh, object_prefix);
  const std::string object_name = object_prefix.substr(std::string("Model_Object_").size());
  const MassProperties mass = hollowMassProperties(object.rest_mesh.vertices, kPaperObjectMassKg);
  const std::vector<Eigen::Vector3d> object_normals = object.rest_mesh.vertexNormals();
  SensorNoiseOptions noise;
  const Eigen::Isometry3d color_camera_pose = info.cameras.depth_to_color.inverse();
  // The recorded rotations are written with float precision (orthonormal to ~1e-6): projected onto
  // SO(3), so that the ground truth's W passes the pipeline's rigidity check (perturbed-gt uses it).
  auto objectPose = [&](int model_frame) { return orthonormalized(object.motion[0][model_frame] * object.motion[0][0].inverse()); };

  // Each fingertip's pad: the rest-pose vertices within 12 mm of its tip vertex. Contact is decided
  // on the pad, since the tip vertex itself sits at the very end of the finger.
  std::array<std::vector<int>, 5> pads;
  for (int f = 0; f < 5; ++f)
    for (size_t v = 0; v < hand.rest_mesh.vertices.size(); ++v)
      if ((hand.rest_mesh.vertices[v] - hand.rest_mesh.vertices[tip_vertices[f]]).norm() < 0.012)
        pads[f].push_back(static_cast<int>(v));
  const double object_radius = object_shape->boundingRadius();

  const std::vector<int> hand_surface = handSurfaceWithoutForearm(hand);
  std::optional<SphereMeshFit> fit;

  GroundTruth truth;
  truth.sequence = info.name;
  truth.object_name = object_name;
  truth.object_mesh_file = "object.ply";
  for (int i = 0; i < frames; ++i) {
    const int model_frame = i + 1;
    TriangleMesh hand_mesh = hand.rest_mesh;
    hand_mesh.vertices = hand.posedVertices(model_frame);
    const std::vector<Eigen::Vector3d> hand_normals = hand_mesh.vertexNormals();
    const Eigen::Isometry3d W = objectPose(model_frame);
    const Eigen::Isometry3d to_object = W.inverse();
    std::vector<MeshInstance> instances = {
        {&object.rest_mesh, &object_normals, W, SceneLabel::kObject, {0.80, 0.45, 0.15}},
        {&hand_mesh, &hand_normals, Eigen::Isometry3d::Identity(), SceneLabel::kHand, {0.55, 0.66, 0.88}}};
    MeshRenderOptions depth_options;
    depth_options.with_color = false;
    const MeshRenderedView depth_view = renderMeshes(instances, info.cameras.depth, Eigen::Isometry3d::Identity(), depth_options);
    const MeshRenderedView color_view = renderMeshes(instances, *info.cameras.color, color_camera_pose, MeshRenderOptions());
    Frame frame;
    const bool noisy = options.noise == "sr300";
    frame.depth = quantizeDepth(noisy ? applyDepthNoise(depth_view.depth_m, depth_view.normals, info.cameras.depth, noise, options.seed, i)
                                      : depth_view.depth_m,
                                info.depth_scale_m);
    frame.color = noisy ? applyColorNoise(color_view.color, noise, options.seed, i) : color_view.color;
    writer.write(frame);

    GroundTruthFrame gt;
    gt.index = i;
    gt.object_pose = W.matrix();
    if (options.fit_hand) {
      const bool first = !fit;
      fitNextFrame(hand_mesh.vertices, hand_surface, tip_vertices, fit);
      if (first) {
        fit->hand.save(out / "hand.json");
        truth.hand_model_file = "hand.json";
      }
      gt.has_theta = true;
      gt.theta = fit->theta;
    }
    int contacts = 0;
    for (int f = 0; f < 5; ++f) {
      const Eigen::Vector3d tip = hand_mesh.vertices[tip_vertices[f]];
      gt.tips_m[f] = tip;
      gt.tips_px[f] = info.cameras.projectToColor(tip);
      const Eigen::Vector2d px = info.cameras.depth.project(tip);
      const int u = static_cast<int>(std::lround(px.x())), v = static_cast<int>(std::lround(px.y()));
      gt.tips_visible[f] = u >= 0 && v >= 0 && u < info.cameras.depth.width && v < info.cameras.depth.height &&
                           depth_view.depth_m.at<float>(v, u) > tip.z() - 0.004;
      double nearest = std::numeric_limits<double>::infinity();
      Eigen::Vector3d nearest_local = Eigen::Vector3d::Zero();
      for (int pad_vertex : pads[f]) {
        const Eigen::Vector3d local = to_object * hand_mesh.vertices[pad_vertex];
        if (local.norm() > object_radius + options.contact_distance_m) continue;  // cheap rejection
        const double d = object_shape->signedDistance(local);
        if (d < nearest) {
          nearest = d;
          nearest_local = local;
        }
      }
      if (nearest <= options.contact_distance_m) {
        ++contacts;
        GroundTruthContact& c = gt.contacts[f];
        c.in_contact = true;
        c.loaded = true;
        c.point = W * object_shape->closestPoint(nearest_local);
        c.normal = W.linear() * object_shape->normal(nearest_local);
      }
    }
    // Held: two or more tips touch the object and it has left its first pose by 5 mm.
    gt.held = contacts >= 2 && (W.translation() - objectPose(1).translation()).norm() > 0.005;
    // Object motion by central differences of the recorded poses (one-sided at the ends).
    const double dt = 1.0 / info.fps;
    const int a = std::max(1, model_frame - 1), b = std::min(recorded, model_frame + 1);
    const Eigen::Isometry3d Wa = objectPose(a), Wb = objectPose(b);
    if (b - a == 2) gt.object_linear_acceleration = (Wb.translation() - 2.0 * W.translation() + Wa.translation()) / (dt * dt);
    const Eigen::AngleAxisd spin(Wb.linear() * Wa.linear().transpose());
    gt.object_angular_velocity = spin.axis() * spin.angle() / ((b - a) * dt);
    if (gt.held) {
      ContactWrenchProblem problem;
      std::vector<int> used;
      for (int f = 0; f < 5; ++f)
        if (gt.contacts[f].in_contact) {
          used.push_back(f);
          problem.points.push_back(gt.contacts[f].point);
          problem.normals.push_back(-gt.contacts[f].normal);
        }
      problem.centre_of_mass = W * mass.centre_of_mass;
      problem.required_force = 0.2 * (gt.object_linear_acceleration - truth.gravity);
      const ContactWrenchSolution solution = solveMinimumNormContactForces(problem);
      for (size_t k = 0; k < used.size(); ++k) gt.contacts[used[k]].force = solution.forces[k];
    }
    truth.frames.push_back(gt);
    if (progress) progress(i + 1, frames);
  }
  writeGroundTruth(truth, out / "ground_truth.json");
  writer.finish();
  return writer.framesWritten();
}

}  // namespace hoi
