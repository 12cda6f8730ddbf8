#include "synth/scenario.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include "geometry/rigid_transform.h"
#include "base/error.h"
#include "physics/contact_wrench.h"
#include "physics/tip_ik.h"

namespace hoi {
namespace {

using Vec3 = Eigen::Vector3d;
using Iso = Eigen::Isometry3d;

double smooth(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * x * (x * (6.0 * x - 15.0) + 10.0);  // C2 smootherstep: accelerations stay finite
}

struct ObjectKey {
  double tau;
  Vec3 position;
  Vec3 axis_angle;
};

// A finger leaves its contact and lands on a new target (lift) or moves along the surface while
// touching it lightly (slide), during [tau0, tau1].
struct FingerEvent {
  enum class Kind { kLift, kSlide } kind;
  int finger;
  double tau0, tau1;
  Vec3 new_target;  // object frame, projected onto the surface
};

struct Script {
  std::string name;
  int default_frames;
  std::unique_ptr<ObjectShape> object;
  double table_y;
  std::vector<ObjectKey> keys;
  double tau_close_start, tau_attach, tau_release, tau_open_end;
  std::array<std::optional<Vec3>, kFingerCount> targets;  // object frame, near the surface
  Iso wrist_guess_in_object;                               // IK start for the grasp
  Vec3 approach_offset;                                    // object frame, from the grasp pose
  std::vector<FingerEvent> events;
};

Iso objectPoseAt(const Script& s, double tau) {
  const auto& k = s.keys;
  if (tau <= k.front().tau) return rigidFromAxisAngle(k.front().axis_angle, k.front().position);
  for (size_t i = 0; i + 1 < k.size(); ++i) {
    if (tau > k[i + 1].tau) continue;
    const double u = smooth((tau - k[i].tau) / (k[i + 1].tau - k[i].tau));
    const Iso a = rigidFromAxisAngle(k[i].axis_angle, k[i].position);
    const Iso b = rigidFromAxisAngle(k[i + 1].axis_angle, k[i + 1].position);
    return interpolateRigid(a, b, u);
  }
  return rigidFromAxisAngle(k.back().axis_angle, k.back().position);
}

Script makeScript(const std::string& name) {
  Script s;
  s.name = name;
  s.table_y = 0.10;
  const Iso from_above = rigidFromAxisAngle(Vec3(M_PI / 2, 0, 0), Vec3::Zero());
  if (name == "movebox") {
    s.default_frames = 480;
    const Vec3 half(0.04, 0.035, 0.035);
    s.object = makeBox(half);
    const double rest_y = s.table_y - half.y();
    const Vec3 turn0(0, 0.35, 0);
    s.keys = {{0.00, {-0.05, rest_y, 0.50}, turn0},   {0.27, {-0.05, rest_y, 0.50}, turn0},
              {0.42, {-0.05, rest_y - 0.10, 0.50}, turn0}, {0.62, {0.09, rest_y - 0.11, 0.48}, turn0},
              {0.77, {0.09, rest_y - 0.11, 0.48}, Vec3(0, -0.45, 0)}, {0.87, {0.09, rest_y, 0.48}, Vec3(0, -0.45, 0)},
              {1.00, {0.09, rest_y, 0.48}, Vec3(0, -0.45, 0)}};
    s.tau_close_start = 0.19;
    s.tau_attach = 0.26;
    s.tau_release = 0.88;
    s.tau_open_end = 0.94;
    // Box frame = camera frame at rest (y down, z away): thumb on the front face, three fingers on
    // the back face, the hand over the top. The thumb's contact is 3 mm below where it was first
    // scripted (y -0.005): the nearest point, in 1 mm steps, where the grasp reaches every contact with
    // the hand outside the box and no joint at its limit (the solve changes abruptly with the point:
    // at y 0.005 the thumb's distal joint is at its limit, at 0.003 the thumb falls 1.6 mm short).
    s.targets[0] = Vec3(-0.012, -0.002, -0.035);
    s.targets[1] = Vec3(-0.024, -0.004, 0.035);
    s.targets[2] = Vec3(-0.004, -0.004, 0.035);
    s.targets[3] = Vec3(0.016, -0.004, 0.035);
    s.wrist_guess_in_object = from_above;
    s.wrist_guess_in_object.translation() = Vec3(0.0, -0.06, -0.05);
    s.approach_offset = Vec3(0.03, -0.10, -0.06);
  } else if (name == "rotatebottle") {
    s.default_frames = 390;
    s.object = makeBottle();
    const Vec3 upright(M_PI / 2, 0, 0);  // bottle axis (+z) to camera up (-y)
    s.keys = {{0.00, {0.0, s.table_y, 0.50}, upright},
              {0.22, {0.0, s.table_y, 0.50}, upright},
              {0.34, {0.0, s.table_y - 0.08, 0.50}, upright},
              {0.52, {0.0, s.table_y - 0.09, 0.49}, upright},
              {0.70, {0.02, s.table_y - 0.09, 0.49}, Vec3(1.25, 0.0, 0.55)},
              {0.84, {0.0, s.table_y - 0.08, 0.50}, upright},
              {0.92, {0.0, s.table_y, 0.50}, upright},
              {1.00, {0.0, s.table_y, 0.50}, upright}};
    s.tau_close_start = 0.13;
    s.tau_attach = 0.20;
    s.tau_release = 0.93;
    s.tau_open_end = 0.98;
    // Bottle frame: z up its axis, -y towards the camera. Thumb in front, fingers behind.
    // The thumb opposes the fingers' centroid, so that any three tips can hold the bottle.
    s.targets[0] = Vec3(-0.002, -0.035, 0.076);
    s.targets[1] = Vec3(-0.012, 0.032, 0.090);
    s.targets[2] = Vec3(0.000, 0.035, 0.076);
    s.targets[3] = Vec3(0.010, 0.033, 0.062);
    // Hand over the bottle from above its shoulder, fingers down its back.
    s.wrist_guess_in_object = rigidFromAxisAngle(Vec3(0, 0, 0), Vec3(0.0, -0.05, 0.16));
    s.approach_offset = Vec3(0.04, -0.06, 0.08);
    using K = FingerEvent::Kind;
    s.events = {{K::kLift, 3, 0.40, 0.48, Vec3(0.012, 0.032, 0.056)},
                {K::kSlide, 2, 0.52, 0.62, Vec3(0.004, 0.035, 0.070)},
                {K::kLift, 1, 0.64, 0.72, Vec3(-0.010, 0.033, 0.094)},
                {K::kLift, 3, 0.74, 0.80, Vec3(0.010, 0.033, 0.062)}};
  } else if (name == "handletoy") {
    s.default_frames = 550;
    s.object = makeToy();
    const Vec3 upright(M_PI / 2, 0, 0);
    s.keys = {{0.00, {-0.02, s.table_y, 0.52}, upright},
              {0.20, {-0.02, s.table_y, 0.52}, upright},
              {0.32, {-0.02, s.table_y - 0.09, 0.52}, upright},
              {0.48, {0.06, s.table_y - 0.10, 0.50}, Vec3(M_PI / 2, 0, 0)},
              {0.62, {0.06, s.table_y - 0.10, 0.50}, Vec3(1.2, -0.9, -0.4)},
              {0.76, {0.00, s.table_y - 0.12, 0.55}, Vec3(1.4, 0.6, 0.3)},
              {0.88, {-0.02, s.table_y, 0.52}, upright},
              {1.00, {-0.02, s.table_y, 0.52}, upright}};
    s.tau_close_start = 0.12;
    s.tau_attach = 0.19;
    s.tau_release = 0.89;
    s.tau_open_end = 0.95;
    // Toy frame: z up, -y towards the camera; body sphere r 35 mm at z 35 mm.
    s.targets[0] = Vec3(-0.012, -0.032, 0.045);
    s.targets[1] = Vec3(-0.016, 0.030, 0.048);
    s.targets[2] = Vec3(0.002, 0.033, 0.045);
    s.targets[3] = Vec3(0.018, 0.029, 0.042);
    s.wrist_guess_in_object = rigidFromAxisAngle(Vec3(0, 0, 0), Vec3(0.0, -0.05, 0.13));
    s.approach_offset = Vec3(0.03, -0.06, 0.08);
    using K = FingerEvent::Kind;
    s.events = {{K::kLift, 1, 0.36, 0.44, Vec3(-0.020, 0.026, 0.060)},
                {K::kLift, 3, 0.50, 0.57, Vec3(0.022, 0.026, 0.030)},
                {K::kSlide, 2, 0.64, 0.72, Vec3(0.006, 0.031, 0.056)},
                {K::kLift, 1, 0.78, 0.85, Vec3(-0.016, 0.030, 0.048)}};
  } else {
    throw InputError("--scenario", "unknown scenario \"" + name + "\"", "available: movebox, rotatebottle, handletoy, demo");
  }
  for (auto& t : s.targets)
    if (t) t = s.object->closestPoint(*t);
  for (auto& e : s.events) e.new_target = s.object->closestPoint(e.new_target);
  return s;
}

// Tip-sphere centre target for a contact at surface point p: p + r n.
Vec3 centreTarget(const ObjectShape& object, const HandModel& hand, int finger, const Vec3& p) {
  return p + hand.spheres()[hand.fingertipSphere(finger)].radius * object.normal(p);
}

std::array<std::optional<Vec3>, kFingerCount> centreTargets(const ObjectShape& object, const HandModel& hand,
                                                            const std::array<std::optional<Vec3>, kFingerCount>& surface) {
  std::array<std::optional<Vec3>, kFingerCount> out;
  for (int f = 0; f < kFingerCount; ++f)
    if (surface[f]) out[f] = centreTarget(object, hand, f, *surface[f]);
  return out;
}

// The hand open before a grasp and after it: each fingertip the grasp places lies kPreGraspOffsetM
// off its contact along the contact normal, the wrist where the grasp has it and every sphere
// outside the object (the IK's best where a finger cannot reach that far). Closing the fingers
// from it moves the tips onto the object from outside, as a hand closes on what it grasps.
constexpr double kPreGraspOffsetM = 0.025;
constexpr int kFingerDofCount = kHandDofCount - fingerDofBase(0);  // theta's finger joints, its tail

HandPose preGraspPose(const HandModel& hand, const ObjectShape& object, const HandPose& grasp,
                      const std::array<std::optional<Vec3>, kFingerCount>& surface_targets,
                      const SphereClearance& clearance) {
  std::array<std::optional<Vec3>, kFingerCount> targets;
  for (int f = 0; f < kFingerCount; ++f)
    if (surface_targets[f])
      targets[f] = centreTarget(object, hand, f, *surface_targets[f]) +
                   kPreGraspOffsetM * object.normal(*surface_targets[f]);
  return solveTipIk(hand, grasp, grasp, targets, fingersOnlyIkOptions(100), nullptr, &clearance).theta;
}

// `pose` with its finger joints a fraction `amount` of the way to those of `open`.
HandPose withFingersBetween(const HandPose& pose, const HandPose& open, double amount) {
  HandPose out = pose;
  out.tail<kFingerDofCount>() = (1.0 - amount) * pose.tail<kFingerDofCount>() + amount * open.tail<kFingerDofCount>();
  return out;
}

// The free hand (approach, closing, release, opening) and a lifted finger move by script, not by the
// grasp IK. Where the scripted pose puts a sphere into the object, the finger joints keep it out,
// as near the script as they can (the wrist stays where the script put it). The solve starts from
// the previous frame's fingers, so that a finger the script sweeps through the object stays on the
// side it came from. object_pose: the object in the pose's frame.
HandPose keptOutside(const HandModel& hand, const ObjectShape& object, const Iso& object_pose, const HandPose& pose,
                     const HandPose& previous) {
  const Iso to_object = object_pose.inverse();
  const PosedHand posed = hand.pose(pose);
  double deepest = 0.0;
  for (size_t k = 0; k < posed.centres.size(); ++k)
    deepest = std::max(deepest, hand.spheres()[k].radius - object.signedDistance(to_object * posed.centres[k]));
  if (deepest < 1e-5) return pose;
  HandPose local = pose;
  setWristInTheta(local, to_object * wristFromTheta(pose), pose);
  HandPose start = local;
  start.tail<kHandDofCount - 6>() = previous.tail<kHandDofCount - 6>();  // its wrist joints too
  SphereClearance clearance;
  clearance.object = &object;
  const HandPose out = solveTipIk(hand, start, local, {}, fingersOnlyIkOptions(50), nullptr, &clearance).theta;
  HandPose result = pose;
  result.tail<kFingerDofCount>() = out.tail<kFingerDofCount>();
  return result;
}

// Object kinematics by central differences of the continuous trajectory (h = 0.1 ms).
void objectKinematics(const Script& s, double tau, double duration_s, Vec3* accel, Vec3* omega, Vec3* alpha) {
  const double h = 1e-4;
  auto poseAtTime = [&](double t) { return objectPoseAt(s, t / duration_s); };
  const double t = tau * duration_s;
  const Iso a = poseAtTime(t - h), b = poseAtTime(t), c = poseAtTime(t + h);
  *accel = (c.translation() - 2.0 * b.translation() + a.translation()) / (h * h);
  auto angularVelocity = [&](double time) {
    const Iso p = poseAtTime(time - h), q = poseAtTime(time + h);
    const Eigen::AngleAxisd delta(q.linear() * p.linear().transpose());
    return Vec3(delta.axis() * delta.angle() / (2.0 * h));
  };
  *omega = angularVelocity(t);
  *alpha = (angularVelocity(t + h) - angularVelocity(t - h)) / (2.0 * h);
}

}  // namespace

const std::vector<std::string>& benchmarkScenarioNames() {
  static const std::vector<std::string> names = {"movebox", "rotatebottle", "handletoy"};
  return names;
}

Scenario buildScenario(const std::string& name, int frame_count) {
  Script script = makeScript(name);
  if (frame_count < 0 || frame_count > 100000) throw InputError("--frames", "must be in 0..100000");
  const int n = frame_count > 0 ? frame_count : script.default_frames;
  Scenario scenario;
  scenario.name = name;
  scenario.hand = HandModel::makeDefaultRightHand();
  scenario.table_height_y_m = script.table_y;
  const HandModel& hand = scenario.hand;
  const ObjectShape& object = *script.object;
  const double duration = script.default_frames / scenario.fps;  // the script's time scale
  const MassProperties mass = hollowMassProperties(object.mesh().vertices, scenario.object_mass_kg);

  // The grasp, solved once in the object frame (object at the identity).
  HandPose guess = hand.restPose();
  setWristInTheta(guess, script.wrist_guess_in_object, guess);
  for (int f = 0; f < kFingerCount; ++f)
    for (int k = 1; k <= 3; ++k) guess[fingerDofBase(f) + k] = 0.6;
  const TipIkOptions loose = graspPlacementIkOptions();  // the grasp places the whole hand
  // Every grasp keeps the hand's spheres outside the object: the tips reach their targets on the
  // surface, and the other phalanges and the palm rest on or off it.
  SphereClearance clearance;
  clearance.object = &object;
  std::array<std::optional<Vec3>, kFingerCount> surface_targets = script.targets;
  TipIkResult grasp = solveTipIk(hand, guess, guess, centreTargets(object, hand, surface_targets), loose);
  // A second pass from the first solution, to settle, with the clearance.
  grasp = solveTipIk(hand, grasp.theta, grasp.theta, centreTargets(object, hand, surface_targets), loose, nullptr,
                     &clearance);
  // Where a scripted target cannot be reached with the hand outside (the thumb's interphalangeal
  // sphere would sink in), the contact moves to the surface point under the tip the hand reaches.
  for (int round = 0; round < 3 && grasp.max_target_error_m > 1e-5; ++round) {
    const PosedHand reached = hand.pose(grasp.theta);
    for (int f = 0; f < kFingerCount; ++f)
      if (surface_targets[f]) surface_targets[f] = object.closestPoint(reached.centres[hand.fingertipSphere(f)]);
    grasp = solveTipIk(hand, grasp.theta, grasp.theta, centreTargets(object, hand, surface_targets), loose, nullptr,
                       &clearance);
  }


  if (grasp.max_target_error_m > 5e-4)
    throw InputError("scenario " + name, "the grasp cannot be reached (tip error " +
                                             std::to_string(grasp.max_target_error_m * 1000.0) + " mm)");
  const Iso wrist_in_object = wristFromTheta(grasp.theta);
  const HandPose grasp_open = preGraspPose(hand, object, grasp.theta, surface_targets, clearance);

  TipIkOptions tight;  // per-frame IK: stay near the previous frame
  tight.regularization_rad_weight = 1e-6;
  tight.regularization_trans_weight = 1e-6;
  tight.regularization_wrist_rad_weight = 1e-6;
  tight.regularization_abduction_rad_weight = tight.regularization_rad_weight;
  tight.max_iterations = 150;
  tight.hold_wrist = false;

  HandPose theta_object = grasp.theta;  // hand in the object frame, evolving with regrasps
  std::optional<HandPose> release_open;  // the fingers open from the last grasp, solved at the release
  HandPose previous_world = hand.restPose();
  std::vector<bool> event_started(script.events.size(), false);
  std::vector<HandPose> event_start_pose(script.events.size()), event_end_pose(script.events.size());

  for (int i = 0; i < n; ++i) {
    const double tau = n > 1 ? static_cast<double>(i) / (n - 1) : 0.0;
    ScenarioFrame frame;
    frame.index = i;
    frame.object_pose = objectPoseAt(script, tau);
    const Iso& W = frame.object_pose;

    HandPose theta_local;  // in the object frame
    bool attached = tau >= script.tau_attach && tau < script.tau_release;
    std::array<bool, kFingerCount> lifted{};
    std::array<bool, kFingerCount> sliding{};
    if (attached) {
      // Regrasp events change the targets and the fingers' joints.
      std::array<std::optional<Vec3>, kFingerCount> targets = surface_targets;
      for (size_t e = 0; e < script.events.size(); ++e) {
        const FingerEvent& ev = script.events[e];
        if (tau < ev.tau0) continue;
        if (!event_started[e]) {
          event_started[e] = true;
          event_start_pose[e] = theta_object;
          auto after = surface_targets;
          after[ev.finger] = ev.new_target;
          event_end_pose[e] = solveTipIk(hand, theta_object, theta_object, centreTargets(object, hand, after), tight,
                                         nullptr, &clearance)
                                  .theta;
        }
        if (tau >= ev.tau1) {
          if (surface_targets[ev.finger] != std::optional<Vec3>(ev.new_target)) surface_targets[ev.finger] = ev.new_target;
          targets = surface_targets;
          continue;
        }
        const double u = smooth((tau - ev.tau0) / (ev.tau1 - ev.tau0));
        if (ev.kind == FingerEvent::Kind::kSlide) {
          targets[ev.finger] = object.closestPoint((1.0 - u) * *surface_targets[ev.finger] + u * ev.new_target);
          sliding[ev.finger] = true;
        } else {
          targets[ev.finger].reset();
          lifted[ev.finger] = true;
        }
      }
      theta_local =
          solveTipIk(hand, theta_object, theta_object, centreTargets(object, hand, targets), tight, nullptr, &clearance)
              .theta;
      for (size_t e = 0; e < script.events.size(); ++e) {
        const FingerEvent& ev = script.events[e];
        if (ev.kind != FingerEvent::Kind::kLift || tau < ev.tau0 || tau >= ev.tau1) continue;
        const double u = smooth((tau - ev.tau0) / (ev.tau1 - ev.tau0));
        const int d = fingerDofBase(ev.finger);
        for (int k = 0; k < 4; ++k)
          theta_local[d + k] = (1.0 - u) * event_start_pose[e][d + k] + u * event_end_pose[e][d + k];
        // Lift the finger off the surface in the middle of the move.
        const double lift = std::sin(M_PI * u);
        theta_local[d + 1] -= 0.30 * lift;
        theta_local[d + 2] -= 0.25 * lift;
        theta_local = hand.limits().clamp(theta_local);
      }
      theta_object = theta_local;
      setWristInTheta(frame.theta, W * wristFromTheta(theta_local), previous_world);
      frame.theta.tail<kHandDofCount - 6>() = theta_local.tail<kHandDofCount - 6>();
      // Ground-truth contacts.
      for (int f = 0; f < kFingerCount; ++f) {
        if (!targets[f]) continue;
        GroundTruthContact& c = frame.contacts[f];
        c.in_contact = true;
        c.loaded = !sliding[f];
        c.point = W * *targets[f];
        c.normal = W.linear() * object.normal(*targets[f]);
      }
    } else {
      // Free hand: approach before the grasp, retreat after; fingers close and open.
      const Iso grasp_world_start = objectPoseAt(script, script.tau_attach) * wrist_in_object;
      HandPose pose = grasp.theta;
      if (tau < script.tau_attach) {
        const double approach = 1.0 - smooth(tau / script.tau_close_start);
        Iso wrist = grasp_world_start;
        wrist.translation() += objectPoseAt(script, 0.0).linear() * (approach * script.approach_offset);
        setWristInTheta(pose, wrist, previous_world);
        const double open = 1.0 - smooth((tau - script.tau_close_start) / (script.tau_attach - script.tau_close_start));
        pose = withFingersBetween(pose, grasp_open, open);
      } else {
        pose = theta_object;
        const double leave = smooth((tau - script.tau_release) / (1.0 - script.tau_release));
        Iso wrist = objectPoseAt(script, script.tau_release) * wristFromTheta(theta_object);
        wrist.translation() += objectPoseAt(script, 1.0).linear() * (leave * script.approach_offset);
        setWristInTheta(pose, wrist, previous_world);
        if (!release_open) release_open = preGraspPose(hand, object, theta_object, surface_targets, clearance);
        const double open = smooth((tau - script.tau_release) / (script.tau_open_end - script.tau_release));
        pose = withFingersBetween(pose, *release_open, open);
      }
      frame.theta = pose;
    }
    frame.theta = keptOutside(hand, object, W, frame.theta, i > 0 ? previous_world : frame.theta);
    previous_world = frame.theta;

    // Held: the object's lowest point is above the table.
    double lowest = -1e9;
    for (const auto& v : object.mesh().vertices) lowest = std::max(lowest, (W * v).y());
    frame.held = lowest < script.table_y - 1e-3;

    objectKinematics(script, tau, duration, &frame.object_linear_acceleration, &frame.object_angular_velocity,
                     &frame.object_angular_acceleration);
    if (frame.held) {
      ContactWrenchProblem problem;
      std::vector<int> loaded;
      for (int f = 0; f < kFingerCount; ++f)
        if (frame.contacts[f].in_contact && frame.contacts[f].loaded) {
          loaded.push_back(f);
          problem.points.push_back(frame.contacts[f].point);
          problem.normals.push_back(-frame.contacts[f].normal);  // the tip pushes into the object
        }
      const Eigen::Matrix3d R = W.linear();
      const Eigen::Matrix3d inertia_world = R * mass.inertia * R.transpose();
      problem.centre_of_mass = W * mass.centre_of_mass;
      problem.required_force = scenario.object_mass_kg * (frame.object_linear_acceleration - scenario.gravity);
      problem.required_torque = inertia_world * frame.object_angular_acceleration +
                                frame.object_angular_velocity.cross(inertia_world * frame.object_angular_velocity);
      problem.friction_mu = scenario.friction_mu;
      const ContactWrenchSolution solution = solveMinimumNormContactForces(problem);
      for (size_t k = 0; k < loaded.size(); ++k) frame.contacts[loaded[k]].force = solution.forces[k];
      frame.force_residual_n = solution.force_residual_n;
      frame.torque_residual_nm = solution.torque_residual_nm;
      frame.forces_within_cones = solution.within_friction_cones;
    }
    scenario.frames.push_back(frame);
  }
  scenario.object = std::move(script.object);
  return scenario;
}

}  // namespace hoi
