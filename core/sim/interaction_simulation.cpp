#include "sim/interaction_simulation.h"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <iomanip>
#include <map>
#include <optional>
#include <sstream>

#include "geometry/rigid_transform.h"
#include "base/error.h"
#include "physics/tip_ik.h"

namespace hoi {
namespace {

using Vec3 = Eigen::Vector3d;
using Iso = Eigen::Isometry3d;
using Kind = ShapePrimitive::Kind;

constexpr int kSubstepsPerFrame = 20;
constexpr double kSettleSeconds = 0.3;  // the object settles on the table before frame 0

double smooth(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * x * (x * (6.0 * x - 15.0) + 10.0);
}

ShapePrimitive primitive(Kind kind, const Vec3& size, const Iso& pose = Iso::Identity()) {
  ShapePrimitive p;
  p.kind = kind;
  p.size_m = size;
  p.pose = pose;
  return p;
}

// A primitive frame at `centre` whose z axis runs from a to b.
Iso segmentFrame(const Vec3& a, const Vec3& b) {
  Iso pose = Iso::Identity();
  pose.translation() = 0.5 * (a + b);
  const Vec3 axis = (b - a).normalized();
  pose.linear() = Eigen::Quaterniond::FromTwoVectors(Vec3::UnitZ(), axis).toRotationMatrix();
  return pose;
}

double primitiveVolume(const ShapePrimitive& p) {
  const Vec3& s = p.size_m;
  switch (p.kind) {
    case Kind::kBox: return 8.0 * s.x() * s.y() * s.z();
    case Kind::kCylinder: return M_PI * s.x() * s.x() * 2.0 * s.y();
    case Kind::kSphere: return 4.0 / 3.0 * M_PI * std::pow(s.x(), 3);
    case Kind::kCapsule: return M_PI * s.x() * s.x() * 2.0 * s.y() + 4.0 / 3.0 * M_PI * std::pow(s.x(), 3);
  }
  return 0.0;
}

// --- MJCF text -----------------------------------------------------------------------------------

struct Xml {
  std::ostringstream out;
  Xml() { out << std::setprecision(12); }
  static std::string v(const Vec3& x) {
    std::ostringstream s;
    s << std::setprecision(12) << x.x() << ' ' << x.y() << ' ' << x.z();
    return s.str();
  }
  static std::string q(const Eigen::Matrix3d& r) {
    const Eigen::Quaterniond quat(r);
    std::ostringstream s;
    s << std::setprecision(12) << quat.w() << ' ' << quat.x() << ' ' << quat.y() << ' ' << quat.z();
    return s.str();
  }
};

// <geom> of a primitive. MuJoCo's cylinders and capsules run along their local z, as ours do.
std::string geomXml(const std::string& name, const ShapePrimitive& p, const std::string& extra) {
  std::ostringstream g;
  g << std::setprecision(12) << "<geom name=\"" << name << "\" pos=\"" << Xml::v(p.pose.translation()) << "\" quat=\""
    << Xml::q(p.pose.linear()) << "\" ";
  switch (p.kind) {
    case Kind::kBox: g << "type=\"box\" size=\"" << Xml::v(p.size_m) << "\" "; break;
    case Kind::kCylinder: g << "type=\"cylinder\" size=\"" << p.size_m.x() << ' ' << p.size_m.y() << "\" "; break;
    case Kind::kSphere: g << "type=\"sphere\" size=\"" << p.size_m.x() << "\" "; break;
    case Kind::kCapsule: g << "type=\"capsule\" size=\"" << p.size_m.x() << ' ' << p.size_m.y() << "\" "; break;
  }
  g << extra << "/>\n";
  return g.str();
}

// The object's body: geoms (or a mesh asset) carrying the spec's mass in proportion to volume.
struct ObjectXml {
  std::string assets, body_geoms;
};
ObjectXml objectXml(const SimObjectSpec& object, const TriangleMesh* mesh, double mu) {
  ObjectXml x;
  std::ostringstream friction;
  friction << "friction=\"" << mu << " 0.005 0.0001\" contype=\"1\" conaffinity=\"3\" condim=\"3\"";
  if (mesh) {
    std::ostringstream a;
    a << std::setprecision(12) << "<mesh name=\"object_mesh\" vertex=\"";
    for (const Vec3& p : mesh->vertices) a << p.x() << ' ' << p.y() << ' ' << p.z() << ' ';
    a << "\" face=\"";
    for (const auto& f : mesh->faces) a << f[0] << ' ' << f[1] << ' ' << f[2] << ' ';
    a << "\"/>\n";
    x.assets = a.str();
    std::ostringstream g;
    g << "<geom name=\"object_0\" type=\"mesh\" mesh=\"object_mesh\" mass=\"" << object.mass_kg << "\" "
      << friction.str() << "/>\n";
    x.body_geoms = g.str();
    return x;
  }
  double volume = 0.0;
  for (const ShapePrimitive& p : object.primitives) volume += primitiveVolume(p);
  for (size_t k = 0; k < object.primitives.size(); ++k) {
    std::ostringstream extra;
    extra << std::setprecision(12) << "mass=\"" << object.mass_kg * primitiveVolume(object.primitives[k]) / volume
          << "\" " << friction.str();
    x.body_geoms += geomXml("object_" + std::to_string(k), object.primitives[k], extra.str());
  }
  return x;
}

std::string tableXml(double table_y) {
  // A plane's normal is its local +z: turned to -y (up).
  const Eigen::Matrix3d r = Eigen::AngleAxisd(M_PI / 2, Vec3::UnitX()).toRotationMatrix();
  return "<geom name=\"table\" type=\"plane\" size=\"1 1 0.05\" pos=\"" + Xml::v(Vec3(0, table_y, 0)) + "\" quat=\"" +
         Xml::q(r) + "\" friction=\"0.3 0.005 0.0001\" contype=\"1\" conaffinity=\"3\"/>\n";
}

std::string optionXml(double timestep, const Vec3& gravity) {
  std::ostringstream o;
  o << std::setprecision(12) << "<option timestep=\"" << timestep << "\" gravity=\"" << Xml::v(gravity)
    << "\" cone=\"elliptic\" impratio=\"5\" iterations=\"100\" tolerance=\"1e-10\"/>\n";
  return o.str();
}

// A model from MJCF text, through MuJoCo's in-memory file system.
struct MjModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct MjDataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};
using ModelPtr = std::unique_ptr<mjModel, MjModelDeleter>;
using DataPtr = std::unique_ptr<mjData, MjDataDeleter>;

ModelPtr loadMjcf(const std::string& xml, const std::string& where) {
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  if (mj_makeEmptyFileVFS(vfs.get(), "model.xml", static_cast<int>(xml.size())) != 0)
    throw InputError(where, "MuJoCo's file system refused the model");
  const int file = mj_findFileVFS(vfs.get(), "model.xml");
  std::memcpy(vfs->filedata[file], xml.data(), xml.size());
  char error[1024] = "";
  mjModel* model = mj_loadXML("model.xml", vfs.get(), error, sizeof(error));
  mj_deleteVFS(vfs.get());
  if (!model) throw InputError(where, std::string("MuJoCo rejected the model: ") + error);
  return ModelPtr(model);
}

Iso bodyPose(const mjData* d, int body) {
  Iso pose = Iso::Identity();
  for (int r = 0; r < 3; ++r) {
    pose.translation()[r] = d->xpos[3 * body + r];
    for (int c = 0; c < 3; ++c) pose.linear()(r, c) = d->xmat[9 * body + 3 * r + c];
  }
  return pose;
}

Iso geomPose(const mjData* d, int geom) {
  Iso pose = Iso::Identity();
  for (int r = 0; r < 3; ++r) {
    pose.translation()[r] = d->geom_xpos[3 * geom + r];
    for (int c = 0; c < 3; ++c) pose.linear()(r, c) = d->geom_xmat[9 * geom + 3 * r + c];
  }
  return pose;
}

// World force of contact c on geom2 (MuJoCo's contact frame: the normal from geom1 to geom2).
Vec3 contactForceOnGeom2(const mjModel* m, const mjData* d, int c) {
  mjtNum f[6];
  mj_contactForce(m, d, c, f);
  const mjtNum* frame = d->contact[c].frame;
  return f[0] * Vec3(frame[0], frame[1], frame[2]) + f[1] * Vec3(frame[3], frame[4], frame[5]) +
         f[2] * Vec3(frame[6], frame[7], frame[8]);
}

Vec3 centreOfMass(const mjData* d, int body) { return Vec3(d->xipos[3 * body], d->xipos[3 * body + 1], d->xipos[3 * body + 2]); }

// World angular velocity and linear velocity of the centre of mass of a free body.
void freeBodyVelocity(const mjModel* m, const mjData* d, int body, Vec3* linear, Vec3* angular) {
  mjtNum v[6];
  mj_objectVelocity(m, d, mjOBJ_BODY, body, v, 0);  // at the centre of mass, world orientation: rot, lin
  *angular = Vec3(v[0], v[1], v[2]);
  *linear = Vec3(v[3], v[4], v[5]);
}

}  // namespace

// --- objects -------------------------------------------------------------------------------------

SimObjectSpec makeSimObject(const std::string& family, double scale, double mass_kg, double friction_mu) {
  SimObjectSpec spec;
  spec.family = family;
  spec.mass_kg = mass_kg;
  spec.friction_mu = friction_mu;
  const double s = scale;
  // Canonical frames with -y up, as the camera's: at the identity the object stands on its base.
  const Iso axis_up = Iso(Eigen::AngleAxisd(M_PI / 2, Vec3::UnitX()));  // local z -> world -y
  if (family == "box") {
    spec.primitives = {primitive(Kind::kBox, s * Vec3(0.035, 0.035, 0.03))};
  } else if (family == "cylinder") {
    spec.primitives = {primitive(Kind::kCylinder, s * Vec3(0.032, 0.055, 0), axis_up)};
  } else if (family == "sphere") {
    spec.primitives = {primitive(Kind::kSphere, s * Vec3(0.04, 0, 0))};
  } else if (family == "plate") {
    spec.primitives = {primitive(Kind::kBox, s * Vec3(0.065, 0.035, 0.008))};
  } else if (family == "bar") {
    // A tall bar, pinched across its depth (z) near its top: the benchmark's swinging foam bar.
    spec.primitives = {primitive(Kind::kBox, s * Vec3(0.025, 0.075, 0.02))};
  } else if (family == "mug") {
    // A body and a handle of three capsules on its +x side.
    const double r = 0.037 * s, h = 0.045 * s, t = 0.006 * s;
    spec.primitives = {primitive(Kind::kCylinder, Vec3(r, h, 0), axis_up)};
    const Vec3 top(r - t, -0.6 * h, 0), top_out(r + 0.025 * s, -0.6 * h, 0);
    const Vec3 bottom(r - t, 0.6 * h, 0), bottom_out(r + 0.025 * s, 0.6 * h, 0);
    for (const auto& [a, b] : {std::pair{top, top_out}, std::pair{top_out, bottom_out}, std::pair{bottom_out, bottom}})
      spec.primitives.push_back(primitive(Kind::kCapsule, Vec3(t, 0.5 * (b - a).norm(), 0), segmentFrame(a, b)));
  } else {
    throw InputError("object family \"" + family + "\"", "is unknown",
                     "use box, bar, cylinder, sphere, mug or plate, or give a PLY/OBJ mesh");
  }
  return spec;
}

void InteractionSpec::validate() const {
  const std::string where = "sequence " + name;
  if (object.mass_kg < 0.01 || object.mass_kg > 5.0 || !std::isfinite(object.mass_kg))
    throw InputError(where + ": object.mass_kg", "must be in 0.01..5 kg");
  if (object.friction_mu < 0.05 || object.friction_mu > 2.0 || !std::isfinite(object.friction_mu))
    throw InputError(where + ": object.friction_mu", "must be in 0.05..2");
  if (object.primitives.empty() && object.mesh_file.empty())
    throw InputError(where + ": object", "has neither primitives nor a mesh file");
  if (task != "pick-place" && task != "slide" && task != "drop")
    throw InputError(where + ": task", "is \"" + task + "\"", "use pick-place, slide or drop");
  if (frames < 30 || frames > 3000) throw InputError(where + ": frames", "must be in 30..3000");
  if (fps < 10 || fps > 120) throw InputError(where + ": fps", "must be in 10..120");
  if (hand.width_scale < 0.5 || hand.width_scale > 1.5) throw InputError(where + ": hand.width_scale", "must be in 0.5..1.5");
}

// --- the hand ------------------------------------------------------------------------------------

std::vector<SimHandGeom> buildSimHandGeoms(const HandModel& hand, double width_scale) {
  const PosedHand rest = hand.pose(HandPose::Zero());
  const auto& spheres = hand.spheres();
  int palm = spheres.front().joint;
  for (size_t j = 0; j < hand.joints().size(); ++j)
    if (hand.joints()[j].name == "wrist_flexion") palm = static_cast<int>(j);
  // Sphere s's centre in joint j's frame at theta = 0.
  const auto centreIn = [&](int s, int j) -> Vec3 {
    return rest.joint_frames[j].inverse() * (rest.joint_frames[spheres[s].joint] * spheres[s].centre);
  };
  std::vector<SimHandGeom> geoms;
  std::vector<int> palm_spheres;
  for (size_t s = 0; s < spheres.size(); ++s)
    if (spheres[s].joint == palm) palm_spheres.push_back(static_cast<int>(s));
  for (const HandBlock& block : hand.blocks()) {
    if (block.isWedge()) continue;  // the palm's wedges become its box; the thenar a sphere
    const int a = block.spheres[0], b = block.spheres[1];
    if (spheres[a].joint == palm && spheres[b].joint == palm) continue;  // the knuckle ridge: the box
    SimHandGeom g;
    g.joint = spheres[a].joint;
    const Vec3 pa = centreIn(a, g.joint), pb = centreIn(b, g.joint);
    const double radius = 0.5 * (spheres[a].radius + spheres[b].radius) * width_scale;
    g.shape = primitive(Kind::kCapsule, Vec3(radius, 0.5 * (pb - pa).norm(), 0), segmentFrame(pa, pb));
    for (int f = 0; f < kFingerCount; ++f)
      if (b == hand.fingertipSphere(f)) g.finger = f;
    geoms.push_back(g);
  }
  // The palm: the box around its spheres' centres, as thick as their mean radius.
  Vec3 lo = Vec3::Constant(1e9), hi = Vec3::Constant(-1e9);
  double mean_radius = 0.0;
  for (int s : palm_spheres) {
    lo = lo.cwiseMin(spheres[s].centre);
    hi = hi.cwiseMax(spheres[s].centre);
    mean_radius += spheres[s].radius / palm_spheres.size();
  }
  SimHandGeom palm_box;
  palm_box.joint = palm;
  Iso centre = Iso::Identity();
  centre.translation() = 0.5 * (lo + hi);
  palm_box.shape = primitive(Kind::kBox,
                             Vec3(0.5 * (hi.x() - lo.x()) + 0.8 * mean_radius, 0.5 * (hi.y() - lo.y()) + 0.5 * mean_radius,
                                  0.75 * mean_radius * width_scale),
                             centre);
  geoms.push_back(palm_box);
  // The thenar: a sphere at the thumb's first sphere (the first pill of the thumb starts there).
  for (const SimHandGeom& g : std::vector<SimHandGeom>(geoms))
    if (hand.joints()[g.joint].name == "thumb_flexion1") {
      SimHandGeom thenar = g;
      thenar.shape = primitive(Kind::kSphere, Vec3(1.1 * g.shape.size_m.x(), 0, 0),
                               Iso(Eigen::Translation3d(g.shape.pose * Vec3(0, 0, -g.shape.size_m.y()))));
      geoms.push_back(thenar);
      break;
    }
  // The forearm, from the wrist 0.35 m back (out of the image), drawn only.
  SimHandGeom forearm;
  forearm.joint = hand.joints()[palm].parent >= 0 ? hand.joints()[palm].parent : palm;
  forearm.collides = false;
  const double forearm_radius = 0.30 * hand.palmWidthM() * width_scale;
  forearm.shape = primitive(Kind::kCapsule, Vec3(forearm_radius, 0.175, 0),
                            segmentFrame(Vec3(0, 0.02, 0), Vec3(0, -0.33, 0)));
  geoms.push_back(forearm);
  return geoms;
}

std::array<Vec3, kFingerCount> SimulatedInteraction::clickedTips(const SimulatedFrame& frame) const {
  const PosedHand posed = hand.pose(frame.theta);
  std::array<Vec3, kFingerCount> tips;
  for (const SimHandGeom& g : hand_geoms) {
    if (g.finger < 0) continue;
    // The capsule's far end along its axis (towards the fingertip sphere), plus its radius.
    const Vec3 end = g.shape.pose * Vec3(0, 0, g.shape.size_m.y() + g.shape.size_m.x());
    tips[g.finger] = posed.joint_frames[g.joint] * end;
  }
  return tips;
}

namespace {

// The hand's bodies, one per joint of the chain (one MuJoCo joint per theta DOF), with its geoms.
// Geoms collide with the object and the table (contype 2, conaffinity 1), never with each other.
std::string handBodiesXml(const HandModel& hand, const std::vector<SimHandGeom>& geoms, bool with_joints) {
  const auto& joints = hand.joints();
  const HandPoseLimits& limits = hand.limits();
  std::vector<std::vector<int>> children(joints.size());
  std::vector<int> roots;
  for (size_t j = 0; j < joints.size(); ++j)
    (joints[j].parent < 0 ? roots : children[joints[j].parent]).push_back(static_cast<int>(j));
  std::ostringstream x;
  x << std::setprecision(12);
  std::function<void(int)> body = [&](int j) {
    const HandJoint& joint = joints[j];
    x << "<body name=\"hand_" << joint.name << "\" pos=\"" << Xml::v(joint.offset.translation()) << "\" quat=\""
      << Xml::q(joint.offset.linear()) << "\">\n";
    x << "<inertial pos=\"0 0 0\" mass=\"0.01\" diaginertia=\"2e-6 2e-6 2e-6\"/>\n";
    if (with_joints) {
      const bool slide = joint.type == HandJoint::Type::kTranslation;
      const double lo = limits.lower[joint.dof], hi = limits.upper[joint.dof];
      x << "<joint name=\"" << joint.name << "\" type=\"" << (slide ? "slide" : "hinge") << "\" axis=\""
        << Xml::v(joint.axis) << "\" damping=\"" << (slide ? 40.0 : (joint.dof < 8 ? 1.0 : 0.02))
        << "\" armature=\"" << (slide ? 0.0 : 1e-4) << "\"";
      if (hi - lo < 50.0) x << " limited=\"true\" range=\"" << lo << ' ' << hi << "\"";
      x << "/>\n";
    }
    for (size_t g = 0; g < geoms.size(); ++g) {
      if (geoms[g].joint != j) continue;
      const std::string extra = geoms[g].collides
                                    ? "contype=\"2\" conaffinity=\"1\" condim=\"3\" friction=\"0.05 0.005 0.0001\" mass=\"0\""
                                    : "contype=\"0\" conaffinity=\"0\" mass=\"0\"";
      x << geomXml("hand_geom_" + std::to_string(g), geoms[g].shape, extra);
    }
    for (int c : children[j]) body(c);
    x << "</body>\n";
  };
  for (int r : roots) body(r);
  return x.str();
}

// Whether joint j is one of finger f's flexion joints (the phalanges that move with its curl).
bool jointMovesFinger(const HandModel& hand, int j, int f) {
  const HandJoint& joint = hand.joints()[j];
  return joint.dof > fingerDofBase(f) && joint.dof < fingerDofBase(f) + 4;
}

// How far finger f's colliding phalanges stay outside the object at theta (m; negative inside).
double fingerClearanceM(const HandModel& hand, const std::vector<SimHandGeom>& geoms, const HandPose& theta, int f,
                        const ObjectShape& object) {
  const PosedHand posed = hand.pose(theta);
  double clearance = 1e9;
  for (const SimHandGeom& g : geoms) {
    if (!g.collides || !jointMovesFinger(hand, g.joint, f)) continue;
    ShapePrimitive p = g.shape;
    p.pose = posed.joint_frames[g.joint] * p.pose;
    for (const Vec3& v : tessellatePrimitive(p, 12).vertices) clearance = std::min(clearance, object.signedDistance(v));
  }
  return clearance;
}

struct Grasp {
  HandPose closed = HandPose::Zero();  // the tips on their contacts
  HandPose open = HandPose::Zero();    // each tip 25 mm off its contact along the normal
  HandPose squeezed = HandPose::Zero();  // each tip's target inside the object: the fingers press
  std::array<bool, kFingerCount> grasping{};
};

// The grasp: the thumb on the face towards the camera (-z), index, middle and ring on the far face,
// the hand over the top, solved by the tip IK with the hand's spheres kept outside (as the
// generated scenarios solve theirs).
Grasp planGrasp(const HandModel& hand, const std::vector<SimHandGeom>& geoms, const ObjectShape& object_world,
                const Vec3& centre, double height, const std::array<double, kFingerCount>& tip_radius,
                double squeeze_depth_m) {
  Grasp grasp;
  const double reach = object_world.boundingRadius() + 0.2;  // from outside the object
  const double top_y = centre.y() - 0.5 * height;
  const double grip_y = std::min(top_y + 0.021, centre.y());  // 21 mm below the top
  std::array<std::optional<Vec3>, kFingerCount> surface;
  surface[0] = object_world.closestPoint(Vec3(centre.x() - 0.012, grip_y, centre.z() - reach));
  const double spread[3] = {-0.022, -0.002, 0.018};
  for (int f = 1; f <= 3; ++f)
    surface[f] = object_world.closestPoint(Vec3(centre.x() + spread[f - 1], grip_y, centre.z() + reach));
  std::array<std::optional<Vec3>, kFingerCount> targets;
  for (int f = 0; f < kFingerCount; ++f)
    if (surface[f]) {
      targets[f] = *surface[f] + tip_radius[f] * object_world.normal(*surface[f]);
      grasp.grasping[f] = true;
    }
  HandPose guess = hand.restPose();
  Iso wrist(Eigen::AngleAxisd(M_PI / 2, Vec3::UnitX()));
  wrist.translation() = Vec3(centre.x(), grip_y - 0.051, centre.z() - 0.05);
  setWristInTheta(guess, wrist, guess);
  for (int f = 0; f < kFingerCount; ++f)
    for (int k = 1; k <= 3; ++k) guess[fingerDofBase(f) + k] = 0.6;
  const TipIkOptions loose = graspPlacementIkOptions();
  SphereClearance clearance;
  clearance.object = &object_world;
  TipIkResult solved = solveTipIk(hand, guess, guess, targets, loose);
  solved = solveTipIk(hand, solved.theta, solved.theta, targets, loose, nullptr, &clearance);
  grasp.closed = solved.theta;
  std::array<std::optional<Vec3>, kFingerCount> open_targets;
  for (int f = 0; f < kFingerCount; ++f)
    if (targets[f]) open_targets[f] = *targets[f] + 0.025 * object_world.normal(*surface[f]);
  const TipIkOptions fingers = fingersOnlyIkOptions(100);
  grasp.open = solveTipIk(hand, grasp.closed, grasp.closed, open_targets, fingers, nullptr, &clearance).theta;
  std::array<std::optional<Vec3>, kFingerCount> inside;
  for (int f = 0; f < kFingerCount; ++f)
    if (targets[f]) inside[f] = *targets[f] - squeeze_depth_m * object_world.normal(*surface[f]);
  grasp.squeezed = solveTipIk(hand, grasp.closed, grasp.closed, inside, fingers).theta;
  // A finger the grasp does not use curls towards the palm, out of the way: as far as it can while
  // its phalanges stay 5 mm clear of the object (over a wide object it stays straighter).
  for (int f = 0; f < kFingerCount; ++f) {
    if (grasp.grasping[f]) continue;
    const double full_curl[3] = {1.2, 1.4, 0.9};
    double best_clearance = -1e9, best_u = 0.0;
    for (double u = 1.0; u >= -0.01 && best_clearance < 0.005; u -= 0.125) {
      HandPose trial = grasp.closed;
      for (int k = 1; k <= 3; ++k) trial[fingerDofBase(f) + k] = u * full_curl[k - 1];
      const double clearance_m = fingerClearanceM(hand, geoms, trial, f, object_world);
      if (clearance_m > best_clearance + 1e-4 || clearance_m >= 0.005) {
        best_clearance = clearance_m;
        best_u = u;
      }
    }
    for (int k = 1; k <= 3; ++k)
      grasp.open[fingerDofBase(f) + k] = grasp.closed[fingerDofBase(f) + k] = grasp.squeezed[fingerDofBase(f) + k] =
          best_u * full_curl[k - 1];
  }
  return grasp;
}

// An ObjectShape moved by a rigid transform (the grasp is planned with the object where it rests).
class PlacedShape : public ObjectShape {
 public:
  PlacedShape(const ObjectShape& shape, const Iso& pose) : shape_(shape), pose_(pose), inverse_(pose.inverse()) {
    mesh_ = shape.mesh();
    for (Vec3& v : mesh_.vertices) v = pose * v;
  }
  std::string name() const override { return shape_.name(); }
  double signedDistance(const Vec3& p) const override { return shape_.signedDistance(inverse_ * p); }
  const TriangleMesh& mesh() const override { return mesh_; }

 private:
  const ObjectShape& shape_;
  Iso pose_, inverse_;
  TriangleMesh mesh_;
};

// The scripted actuator targets at time fraction tau of the task, and the wrist's path.
struct Script {
  const InteractionSpec& spec;
  Grasp grasp;
  Vec3 object_centre;
  Iso grasp_wrist;

  HandPose fingersBetween(const HandPose& pose, const HandPose& other, double u) const {
    HandPose out = pose;
    const int n = kHandDofCount - fingerDofBase(0);
    out.tail(n) = (1.0 - u) * pose.tail(n) + u * other.tail(n);
    return out;
  }
  // The wrist at tau: approach, hold, lift, carry and turn, put down, retreat.
  Iso wristAt(double tau) const {
    const bool carries = spec.task != "drop" || tau < 0.62;
    const double lift = spec.task == "slide" ? 0.0 : spec.lift_m;
    const Vec3 up(0, -1, 0);
    const Vec3 approach = Vec3(0.0, -0.08, -0.06);
    double a = 1.0 - smooth(tau / 0.15);
    double h = smooth((tau - 0.30) / 0.18) - (carries ? smooth((tau - 0.66) / 0.14) : 0.0);
    double c = smooth((tau - 0.48) / 0.18);
    if (spec.task == "drop") c = smooth((tau - 0.48) / 0.12);
    const double carry_x = spec.task == "slide" ? 0.09 : 0.07;
    const double turn = spec.task == "pick-place" ? spec.turn_rad * c : 0.0;
    const double retreat = smooth((tau - (spec.task == "drop" ? 0.70 : 0.88)) / 0.10);
    Iso w = grasp_wrist;
    // Turn about the vertical through the object's centre, then move.
    const Iso turn_about = Eigen::Translation3d(object_centre) * Eigen::AngleAxisd(turn, up) *
                           Eigen::Translation3d(-object_centre);
    w = turn_about * w;
    w.translation() += (a + retreat) * approach + h * lift * up + Vec3(carry_x * c, 0, 0);
    // Put down 3 mm lower than picked up, so that the object lands before the hand opens.
    if (carries && spec.task != "slide") w.translation() += 0.003 * smooth((tau - 0.66) / 0.14) * Vec3(0, 1, 0);
    return w;
  }
  HandPose targetAt(double tau, const HandPose& previous) const {
    const double close = smooth((tau - 0.15) / 0.10);
    const double open_at = spec.task == "drop" ? 0.62 : 0.80;
    const double open = smooth((tau - open_at) / (spec.task == "drop" ? 0.03 : 0.08));
    HandPose target = fingersBetween(grasp.open, grasp.squeezed, close);
    target = fingersBetween(target, grasp.open, open);
    setWristInTheta(target, wristAt(tau), previous);
    return target;
  }
};

}  // namespace

SimulatedInteraction simulateInteraction(const InteractionSpec& spec) {
  spec.validate();
  const std::string where = "sequence " + spec.name;
  SimulatedInteraction sim;
  sim.spec = spec;
  sim.simulator = std::string("mujoco ") + mj_versionString();
  sim.hand = HandModel::makeDefaultRightHand(spec.hand.hand_length_m, spec.hand.palm_width_m);
  sim.hand_geoms = buildSimHandGeoms(sim.hand, spec.hand.width_scale);
  for (const SimHandGeom& g : sim.hand_geoms)
    if (g.finger >= 0) sim.tip_radius_m[g.finger] = g.shape.size_m.x();

  std::optional<TriangleMesh> mesh;
  if (!spec.object.mesh_file.empty()) {
    mesh = loadTriangleMesh(spec.object.mesh_file);
    mesh->validate(spec.object.mesh_file.string());
    TriangleMesh closed_copy = *mesh;
    sim.object = makeClosedMeshShape(closed_copy, spec.object.mesh_file.stem().string());
    if (!sim.object)
      throw InputError(where + ": " + spec.object.mesh_file.string(), "the mesh is not closed",
                       "give a watertight, consistently wound mesh");
  } else {
    sim.object = makePrimitiveUnionShape(spec.object.primitives, spec.object.family);
  }

  // Where the object rests: its lowest point on the table, turned by the yaw about the vertical.
  Iso rest = Iso(Eigen::AngleAxisd(spec.object_yaw_rad, Vec3(0, -1, 0)));
  double lowest = -1e9, highest = 1e9;
  for (const Vec3& v : sim.object->mesh().vertices) {
    lowest = std::max(lowest, (rest.linear() * v).y());
    highest = std::min(highest, (rest.linear() * v).y());
  }
  rest.translation() = Vec3(spec.object_position_m.x(), spec.table_height_y_m - lowest - 0.0005, spec.object_position_m.z());
  const double height = lowest - highest;
  if (!(height > 0.005)) throw InputError(where + ": object", "has no volume", "give an object at least 5 mm tall");

  // The MJCF.
  const double dt = 1.0 / (spec.fps * kSubstepsPerFrame);
  const ObjectXml object_xml = objectXml(spec.object, mesh ? &*mesh : nullptr, spec.object.friction_mu);
  std::ostringstream xml;
  xml << std::setprecision(12) << "<mujoco model=\"" << spec.name << "\">\n<compiler angle=\"radian\"/>\n"
      << optionXml(dt, sim.gravity) << "<asset>\n" << object_xml.assets << "</asset>\n<worldbody>\n"
      << tableXml(spec.table_height_y_m) << handBodiesXml(sim.hand, sim.hand_geoms, true)
      << "<body name=\"object\" pos=\"" << Xml::v(rest.translation()) << "\" quat=\"" << Xml::q(rest.linear())
      << "\">\n<freejoint name=\"object_free\"/>\n" << object_xml.body_geoms << "</body>\n</worldbody>\n<actuator>\n";
  // Position actuators. The fingers squeeze harder for a heavier, more slippery object: a joint
  // stiffness (N m/rad) of 3 mg/mu puts a few newtons on each tip of a 15 mm squeeze.
  const double weight_n = spec.object.mass_kg * sim.gravity.norm();
  const double finger_kp = std::clamp(3.0 * weight_n / spec.object.friction_mu, 2.0, 30.0);
  for (const HandJoint& joint : sim.hand.joints()) {
    const double kp = joint.type == HandJoint::Type::kTranslation ? 3000.0 : (joint.dof < 8 ? 60.0 : finger_kp);
    xml << "<position name=\"act_" << joint.name << "\" joint=\"" << joint.name << "\" kp=\"" << kp << "\"/>\n";
  }
  xml << "</actuator>\n</mujoco>\n";
  const ModelPtr model = loadMjcf(xml.str(), where);
  mjModel* m = model.get();
  const DataPtr data(mj_makeData(m));
  mjData* d = data.get();

  const int object_body = mj_name2id(m, mjOBJ_BODY, "object");
  const int object_joint = mj_name2id(m, mjOBJ_JOINT, "object_free");
  std::vector<int> hand_qpos(kHandDofCount, -1);
  for (const HandJoint& joint : sim.hand.joints())
    hand_qpos[joint.dof] = m->jnt_qposadr[mj_name2id(m, mjOBJ_JOINT, joint.name.c_str())];
  std::vector<int> geom_finger(m->ngeom, -2);  // -2: not the hand, -1: the hand elsewhere, f: fingertip f
  std::vector<bool> geom_object(m->ngeom, false);
  std::vector<int> hand_geom_ids(sim.hand_geoms.size());
  for (size_t g = 0; g < sim.hand_geoms.size(); ++g) {
    hand_geom_ids[g] = mj_name2id(m, mjOBJ_GEOM, ("hand_geom_" + std::to_string(g)).c_str());
    geom_finger[hand_geom_ids[g]] = sim.hand_geoms[g].finger;
  }
  for (int g = 0; g < m->ngeom; ++g) geom_object[g] = m->geom_bodyid[g] == object_body;
  const int table_geom = mj_name2id(m, mjOBJ_GEOM, "table");

  sim.mass.mass_kg = m->body_mass[object_body];
  sim.mass.centre_of_mass = Vec3(m->body_ipos[3 * object_body], m->body_ipos[3 * object_body + 1], m->body_ipos[3 * object_body + 2]);
  const Eigen::Quaterniond iq(m->body_iquat[4 * object_body], m->body_iquat[4 * object_body + 1],
                              m->body_iquat[4 * object_body + 2], m->body_iquat[4 * object_body + 3]);
  const Vec3 principal(m->body_inertia[3 * object_body], m->body_inertia[3 * object_body + 1], m->body_inertia[3 * object_body + 2]);
  sim.mass.inertia = iq.toRotationMatrix() * principal.asDiagonal() * iq.toRotationMatrix().transpose();

  // The grasp, planned with the object where it rests.
  const PlacedShape object_at_rest(*sim.object, rest);
  Vec3 lo = Vec3::Constant(1e9), hi = Vec3::Constant(-1e9);
  for (const Vec3& v : object_at_rest.mesh().vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  const Vec3 box_centre = 0.5 * (lo + hi);
  Script script{spec, planGrasp(sim.hand, sim.hand_geoms, object_at_rest, box_centre, height, sim.tip_radius_m, 0.015), box_centre, Iso()};
  script.grasp_wrist = wristFromTheta(script.grasp.closed);

  // Start: the hand at the approach pose, the object settling on the table.
  HandPose previous = script.targetAt(0.0, script.grasp.closed);
  for (int dof = 0; dof < kHandDofCount; ++dof) d->qpos[hand_qpos[dof]] = previous[dof];
  const auto setTargets = [&](const HandPose& target) {
    for (const HandJoint& joint : sim.hand.joints())
      d->ctrl[mj_name2id(m, mjOBJ_ACTUATOR, ("act_" + joint.name).c_str())] = target[joint.dof];
  };
  setTargets(previous);
  mj_forward(m, d);
  const int settle_steps = static_cast<int>(kSettleSeconds / dt);
  for (int k = 0; k < settle_steps; ++k) mj_step(m, d);

  const Vec3 start_com = centreOfMass(d, object_body);
  Vec3 previous_velocity, previous_omega;
  freeBodyVelocity(m, d, object_body, &previous_velocity, &previous_omega);
  const double frame_time = 1.0 / spec.fps;
  for (int i = 0; i < spec.frames; ++i) {
    SimulatedFrame frame;
    frame.index = i;
    std::array<Vec3, kFingerCount> impulse;
    for (auto& v : impulse) v.setZero();
    Vec3 tip_torque = Vec3::Zero(), other_force = Vec3::Zero(), other_torque = Vec3::Zero();
    Vec3 support_force = Vec3::Zero(), support_torque = Vec3::Zero();
    for (int k = 1; k <= kSubstepsPerFrame; ++k) {
      const double tau = (i - 1 + static_cast<double>(k) / kSubstepsPerFrame) / std::max(1, spec.frames - 1);
      const HandPose target = script.targetAt(std::max(0.0, tau), previous);
      previous = target;
      setTargets(target);
      mj_step(m, d);
      // The forces of this step on the object, by where they come from.
      const Vec3 com = centreOfMass(d, object_body);
      for (int c = 0; c < d->ncon; ++c) {
        const mjContact& contact = d->contact[c];
        const bool object1 = geom_object[contact.geom1], object2 = geom_object[contact.geom2];
        if (object1 == object2) continue;
        Vec3 force = contactForceOnGeom2(m, d, c);
        if (object1) force = -force;
        const int other = object1 ? contact.geom2 : contact.geom1;
        const Vec3 point(contact.pos[0], contact.pos[1], contact.pos[2]);
        const Vec3 torque = (point - com).cross(force);
        if (other == table_geom) {
          support_force += force / kSubstepsPerFrame;
          support_torque += torque / kSubstepsPerFrame;
        } else if (geom_finger[other] >= 0) {
          impulse[geom_finger[other]] += force / kSubstepsPerFrame;
          tip_torque += torque / kSubstepsPerFrame;
        } else if (geom_finger[other] == -1) {
          other_force += force / kSubstepsPerFrame;
          other_torque += torque / kSubstepsPerFrame;
        }
      }
    }
    mj_forward(m, d);  // positions and velocities of the state the step reached (mj_step computes those of the state before)
    for (int dof = 0; dof < kHandDofCount; ++dof) frame.theta[dof] = d->qpos[hand_qpos[dof]];
    frame.object_pose = bodyPose(d, object_body);
    const int adr = m->jnt_qposadr[object_joint];
    bool finite = frame.theta.allFinite();
    for (int k = 0; k < 7; ++k) finite = finite && std::isfinite(d->qpos[adr + k]);
    if (!finite || (centreOfMass(d, object_body) - start_com).norm() > 1.0)
      throw InputError(where, "the simulation diverged at frame " + std::to_string(i) +
                                  (finite ? " (the object left the scene)" : " (NaN)"),
                       "choose another seed, mass or friction for this sequence");
    freeBodyVelocity(m, d, object_body, &frame.object_linear_velocity, &frame.object_angular_velocity);
    frame.object_linear_acceleration = (frame.object_linear_velocity - previous_velocity) / frame_time;
    frame.object_angular_acceleration = (frame.object_angular_velocity - previous_omega) / frame_time;
    previous_velocity = frame.object_linear_velocity;
    previous_omega = frame.object_angular_velocity;
    frame.tip_force_n = impulse;
    frame.tip_torque_nm = tip_torque;
    frame.other_hand_force_n = other_force;
    frame.other_hand_torque_nm = other_torque;
    frame.support_force_n = support_force;
    frame.support_torque_nm = support_torque;
    // Touching at the frame: the mean point and normal of each fingertip's contacts with the object.
    std::array<int, kFingerCount> count{};
    for (int f = 0; f < kFingerCount; ++f) {
      frame.tip_contact_point_m[f].setZero();
      frame.tip_contact_normal[f].setZero();
    }
    bool hand_touches = false;
    for (int c = 0; c < d->ncon; ++c) {
      const mjContact& contact = d->contact[c];
      const bool object1 = geom_object[contact.geom1], object2 = geom_object[contact.geom2];
      if (object1 == object2) continue;
      const int other = object1 ? contact.geom2 : contact.geom1;
      if (other == table_geom) {
        frame.on_support = true;
        continue;
      }
      if (geom_finger[other] == -2) continue;
      hand_touches = true;
      const int f = geom_finger[other];
      if (f < 0) continue;
      // The frame's normal runs from geom1 to geom2: outward from the object when it is geom1.
      Vec3 normal(contact.frame[0], contact.frame[1], contact.frame[2]);
      if (!object1) normal = -normal;
      frame.tip_contact_point_m[f] += Vec3(contact.pos[0], contact.pos[1], contact.pos[2]);
      frame.tip_contact_normal[f] += normal;
      ++count[f];
    }
    for (int f = 0; f < kFingerCount; ++f) {
      frame.tip_touching[f] = count[f] > 0;
      if (count[f] > 0) {
        frame.tip_contact_point_m[f] /= count[f];
        frame.tip_contact_normal[f].normalize();
      }
    }
    frame.held = hand_touches && !frame.on_support;
    frame.hand_geom_poses.resize(sim.hand_geoms.size());
    for (size_t g = 0; g < sim.hand_geoms.size(); ++g) frame.hand_geom_poses[g] = geomPose(d, hand_geom_ids[g]);
    sim.frames.push_back(std::move(frame));
  }
  return sim;
}

namespace {

// The object alone (and the table), optionally with a static hand, for replay and displacement.
ModelPtr objectOnlyModel(const SimulatedInteraction& sim, const std::string& static_hand_xml) {
  const double dt = 1.0 / (sim.spec.fps * kSubstepsPerFrame);
  std::optional<TriangleMesh> mesh;
  if (!sim.spec.object.mesh_file.empty()) mesh = loadTriangleMesh(sim.spec.object.mesh_file);
  const ObjectXml object_xml = objectXml(sim.spec.object, mesh ? &*mesh : nullptr, sim.spec.object.friction_mu);
  std::ostringstream xml;
  xml << "<mujoco>\n<compiler angle=\"radian\"/>\n" << optionXml(dt, sim.gravity) << "<asset>\n" << object_xml.assets
      << "</asset>\n<worldbody>\n" << tableXml(sim.spec.table_height_y_m) << static_hand_xml
      << "<body name=\"object\">\n<freejoint name=\"object_free\"/>\n" << object_xml.body_geoms
      << "</body>\n</worldbody>\n</mujoco>\n";
  return loadMjcf(xml.str(), "sequence " + sim.spec.name);
}

void placeFreeBody(const mjModel* m, mjData* d, const Iso& pose) {
  const int adr = m->jnt_qposadr[mj_name2id(m, mjOBJ_JOINT, "object_free")];
  const Eigen::Quaterniond q(pose.linear());
  for (int k = 0; k < 3; ++k) d->qpos[adr + k] = pose.translation()[k];
  d->qpos[adr + 3] = q.w();
  d->qpos[adr + 4] = q.x();
  d->qpos[adr + 5] = q.y();
  d->qpos[adr + 6] = q.z();
}

}  // namespace

std::vector<Iso> replayObjectForces(const SimulatedInteraction& sim, const Iso& start_pose, const Vec3& linear_velocity,
                                    const Vec3& angular_velocity, const std::vector<ReplayInterval>& intervals) {
  const ModelPtr model = objectOnlyModel(sim, "");
  mjModel* m = model.get();
  const DataPtr data(mj_makeData(m));
  mjData* d = data.get();
  const int body = mj_name2id(m, mjOBJ_BODY, "object");
  const int joint = mj_name2id(m, mjOBJ_JOINT, "object_free");
  placeFreeBody(m, d, start_pose);
  mj_forward(m, d);
  // The free joint's velocity: the body origin's linear velocity (world) and the angular velocity
  // in the body frame. The centre of mass's velocity v_c = v_o + w x (c - o).
  const int vadr = m->jnt_dofadr[joint];
  const Vec3 lever = centreOfMass(d, body) - start_pose.translation();
  const Vec3 origin_velocity = linear_velocity - angular_velocity.cross(lever);
  const Vec3 local_omega = start_pose.linear().transpose() * angular_velocity;
  for (int k = 0; k < 3; ++k) {
    d->qvel[vadr + k] = origin_velocity[k];
    d->qvel[vadr + 3 + k] = local_omega[k];
  }
  std::vector<Iso> poses;
  for (const ReplayInterval& interval : intervals) {
    for (int k = 0; k < kSubstepsPerFrame; ++k) {
      mj_forward(m, d);  // the centre of mass where the body is now
      const Vec3 com = centreOfMass(d, body);
      Vec3 force = Vec3::Zero(), torque = Vec3::Zero();
      for (size_t c = 0; c < interval.forces_n.size(); ++c) {
        force += interval.forces_n[c];
        torque += (interval.points_m[c] - com).cross(interval.forces_n[c]);
      }
      for (int a = 0; a < 3; ++a) {
        d->xfrc_applied[6 * body + a] = force[a];
        d->xfrc_applied[6 * body + 3 + a] = torque[a];
      }
      mj_step(m, d);
    }
    poses.push_back(bodyPose(d, body));
  }
  return poses;
}

double simulationDisplacementM(const SimulatedInteraction& sim, const HandModel& hand, const HandPose& theta,
                               const Iso& object_pose, double seconds) {
  // The hand's geoms as static world geoms at theta.
  const std::vector<SimHandGeom> geoms = buildSimHandGeoms(hand, 1.0);
  const PosedHand posed = hand.pose(theta);
  std::ostringstream hand_xml;
  for (size_t g = 0; g < geoms.size(); ++g) {
    if (!geoms[g].collides) continue;
    ShapePrimitive world = geoms[g].shape;
    world.pose = posed.joint_frames[geoms[g].joint] * world.pose;
    hand_xml << geomXml("hand_geom_" + std::to_string(g), world,
                        "contype=\"2\" conaffinity=\"1\" condim=\"3\" friction=\"0.05 0.005 0.0001\"");
  }
  const ModelPtr model = objectOnlyModel(sim, hand_xml.str());
  mjModel* m = model.get();
  const DataPtr data(mj_makeData(m));
  mjData* d = data.get();
  const int body = mj_name2id(m, mjOBJ_BODY, "object");
  placeFreeBody(m, d, object_pose);
  mj_forward(m, d);
  const Vec3 start = centreOfMass(d, body);
  const int steps = static_cast<int>(seconds * sim.spec.fps * kSubstepsPerFrame);
  for (int k = 0; k < steps; ++k) {
    mj_step(m, d);
    if (!std::isfinite(d->qpos[0])) break;
  }
  const Vec3 end = centreOfMass(d, body);
  return end.allFinite() ? (end - start).norm() : std::numeric_limits<double>::infinity();
}

}  // namespace hoi
