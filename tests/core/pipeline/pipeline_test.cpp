#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <optional>
#include <random>

#include "geometry/rigid_transform.h"
#include "base/error.h"
#include "pipeline/perturbed_ground_truth.h"
#include "pipeline/physics_refiner.h"
#include "pipeline/results_io.h"
#include "synth/scenario.h"
#include "synth/sr300_cameras.h"

namespace hoi {
namespace {

// Ground truth of a scenario frame as a generated sequence stores it.
GroundTruthFrame truthOf(const Scenario& s, int index, std::array<bool, kFingerCount> tips_visible) {
  GroundTruthFrame frame;
  frame.has_theta = true;
  frame.theta = s.frames[index].theta;
  frame.object_pose = s.frames[index].object_pose.matrix();
  frame.tips_visible = tips_visible;
  return frame;
}

TEST(ParameterRegistry, SetValidatesAndRoundTripsThroughJson) {
  PipelineOptions options;
  ParameterRegistry registry = makeParameterRegistry(options);
  EXPECT_DOUBLE_EQ(registry.get("optimizer.friction_mu"), 0.7);
  EXPECT_DOUBLE_EQ(registry.get("slide.beta_m"), 0.005);
  EXPECT_DOUBLE_EQ(registry.get("confidence.saturation_points"), 75);
  registry.applyAssignment("slide.alpha=0.4");
  EXPECT_DOUBLE_EQ(options.slide.alpha, 0.4);
  EXPECT_THROW(registry.applyAssignment("slide.alpha=-1"), InputError);
  EXPECT_THROW(registry.applyAssignment("slide.nothing=1"), InputError);
  EXPECT_THROW(registry.applyAssignment("slide.alpha=abc"), InputError);
  EXPECT_THROW(registry.applyAssignment("noequals"), InputError);
  const nlohmann::json saved = registry.toJson();
  registry.resetToDefaults();
  EXPECT_DOUBLE_EQ(options.slide.alpha, 0.3);
  registry.applyJson(saved, "saved.json");
  EXPECT_DOUBLE_EQ(options.slide.alpha, 0.4);
  EXPECT_THROW(registry.applyJson(nlohmann::json{{"slide", {{"alpha", "x"}}}}, "bad.json"), InputError);
}

// Each options struct describes its fields once (describe: base/option_fields.h): the registry's range
// is the one validate() enforces. Every parameter set to either end of its registered range passes
// the range checks of validate() (only a cross-field rule, such as max_depth_m > min_depth_m, may
// refuse it), and a value past the end is refused by both, naming the parameter.
TEST(ParameterRegistry, TheRegistryAndValidateShareEachRange) {
  PipelineOptions defaults;
  const ParameterRegistry listing = makeParameterRegistry(defaults);
  EXPECT_GT(listing.parameters().size(), 120u);
  for (const ParameterInfo& p : listing.parameters()) {
    if (p.is_bool) continue;
    for (double value : {p.min_value, p.max_value}) {
      PipelineOptions options;
      ParameterRegistry registry = makeParameterRegistry(options);
      registry.set(p.name, value);
      try {
        options.validate();
      } catch (const InputError& e) {
        EXPECT_EQ(std::string(e.what()).find("must be in ["), std::string::npos) << p.name << " = " << value << ": " << e.what();
      }
    }
    PipelineOptions options;
    ParameterRegistry registry = makeParameterRegistry(options);
    EXPECT_THROW(registry.set(p.name, p.max_value + 1.0), InputError) << p.name;
  }
  TipIkOptions ik;
  ik.seen_joint_rad_weight = 2e3;  // beyond [0, 1e3]
  try {
    ik.validate();
    ADD_FAILURE() << "validate() took a weight beyond the registry's range";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("ik.seen_joint_rad_weight"), std::string::npos) << e.what();
  }
}

TEST(PhysicsRefiner, ExactKinematicsStayExactAndContactsArePlausible) {
  const Scenario s = buildScenario("movebox");
  PipelineOptions options;
  PhysicsRefiner refiner(s.hand, *s.object, options, RefinementMode::kFull, 30.0, sr300CameraRig());
  int held = 0, implausible = 0;
  double worst_px = 0.0;
  for (const auto& f : s.frames) {
    const FrameResult r = refiner.process(f.index, f.theta, f.object_pose, cv::Mat());
    const PosedHand truth = s.hand.pose(f.theta);
    for (int t = 0; t < kFingerCount; ++t) {
      const double e = (r.tips_px[t] - sr300CameraRig().projectToColor(truth.centres[s.hand.fingertipSphere(t)])).norm();
      if (e > 6.0)
        ADD_FAILURE() << "frame " << f.index << " tip " << t << ": " << e << " px, branch "
                      << slideBranchName(r.tips[t].slide.branch);
      worst_px = std::max(worst_px, e);
    }
    if (f.held) {
      ++held;
      implausible += r.contactCount() < 2;
    }
    for (const auto& tip : r.tips) EXPECT_TRUE(tip.optimized.force.allFinite());
  }
  EXPECT_GT(held, 30);
  EXPECT_EQ(implausible, 0);
  EXPECT_LT(worst_px, 6.0);  // exact kinematics: the refinement moves no tip by more than 6 px
}

TEST(PhysicsRefiner, NaNInputIsAClearError) {
  const Scenario s = buildScenario("movebox", 10);
  PhysicsRefiner refiner(s.hand, *s.object, PipelineOptions(), RefinementMode::kFull, 30.0, sr300CameraRig());
  HandPose bad = s.frames[0].theta;
  bad[12] = std::nan("");
  EXPECT_THROW(refiner.process(0, bad, s.frames[0].object_pose, cv::Mat()), InputError);
  Eigen::Isometry3d bad_pose = s.frames[0].object_pose;
  bad_pose.translation().z() = std::nan("");
  EXPECT_THROW(refiner.process(0, s.frames[0].theta, bad_pose, cv::Mat()), InputError);
  EXPECT_THROW(parseRefinementMode("magic"), InputError);
}

TEST(PerturbedGroundTruth, SeededAndDriftsOccludedFingers) {
  const Scenario s = buildScenario("movebox", 60);
  const GroundTruthFrame frame = truthOf(s, 30, {true, false, false, false, false});
  PerturbationOptions options;
  PerturbedGroundTruth a(s.hand, options), b(s.hand, options);
  HandPose ta, tb;
  Eigen::Isometry3d wa, wb;
  double hidden = 0.0, seen = 0.0;
  for (int i = 0; i < 60; ++i) {
    a.next(frame, &ta, &wa);
    b.next(frame, &tb, &wb);
    EXPECT_EQ(ta, tb);
  }
  for (int k = 1; k < 4; ++k) {
    seen += std::abs(ta[fingerDofBase(0) + k] - frame.theta[fingerDofBase(0) + k]);
    hidden += std::abs(ta[fingerDofBase(2) + k] - frame.theta[fingerDofBase(2) + k]);
  }
  EXPECT_GT(hidden, seen);  // the hidden finger has opened towards the prior
  GroundTruthFrame no_theta = frame;
  no_theta.has_theta = false;
  EXPECT_THROW(a.next(no_theta, &ta, &wa), InputError);
}

}  // namespace
}  // namespace hoi

namespace hoi {
namespace {

// A finger joint is seen when a sphere it moves is seen: hiding the distal phalanx hides the last
// flexion only, while the finger's base keeps the abduction and the first flexion on the data.
TEST(PerturbedGroundTruth, JointsAreSeenWhenASphereTheyMoveIsSeen) {
  const Scenario s = buildScenario("movebox", 40);
  const PinholeIntrinsics camera = sr300CameraRig().depth;
  GroundTruthFrame truth;
  truth.has_theta = true;
  truth.theta = s.frames[30].theta;
  truth.tips_visible = {false, false, false, false, false};
  const int middle = 2, base = fingerDofBase(middle);
  const cv::Mat far(camera.height, camera.width, CV_32FC1, cv::Scalar(2.0f));  // nothing nearer than the hand
  const auto all = seenHandDofs(s.hand, truth, far, camera, 0.006);
  for (int i = 0; i < kHandDofCount; ++i) EXPECT_TRUE(all[i]) << "theta[" << i << "]";
  const cv::Mat near(camera.height, camera.width, CV_32FC1, cv::Scalar(0.05f));  // something hides everything
  const auto none = seenHandDofs(s.hand, truth, near, camera, 0.006);
  for (int i = 0; i < kHandDofCount; ++i) EXPECT_EQ(none[i], i < fingerDofBase(0)) << "theta[" << i << "]";

  // Hide the spheres the middle finger's last flexion moves.
  cv::Mat partly = far.clone();
  const PosedHand posed = s.hand.pose(truth.theta);
  for (size_t k = 0; k < s.hand.spheres().size(); ++k) {
    if (s.hand.joints()[s.hand.spheres()[k].joint].dof != base + 3) continue;
    const Eigen::Vector2d px = camera.project(posed.centres[k]);
    const int half = static_cast<int>(std::ceil(camera.fx * s.hand.spheres()[k].radius / posed.centres[k].z())) + 1;
    const cv::Rect box = cv::Rect(static_cast<int>(px.x()) - half, static_cast<int>(px.y()) - half, 2 * half + 1, 2 * half + 1) &
                         cv::Rect(0, 0, camera.width, camera.height);
    partly(box).setTo(cv::Scalar(0.05f));
  }
  const auto some = seenHandDofs(s.hand, truth, partly, camera, 0.006);
  EXPECT_TRUE(some[base]);
  EXPECT_TRUE(some[base + 1]);
  EXPECT_FALSE(some[base + 3]);
  EXPECT_TRUE(some[fingerDofBase(1) + 3]);  // the index finger's tip is still seen

  // Without depth, a finger is seen exactly when the ground truth sees its tip.
  truth.tips_visible[middle] = true;
  const auto tips = seenHandDofs(s.hand, truth, cv::Mat(), camera, 0.006);
  for (int i = fingerDofBase(0); i < kHandDofCount; ++i)
    EXPECT_EQ(tips[i], i >= base && i < base + 4) << "theta[" << i << "]";
  EXPECT_THROW(seenHandDofs(s.hand, truth, cv::Mat(10, 10, CV_32FC1, cv::Scalar(1.0f)), camera, 0.006), InputError);
}

TEST(PerturbedGroundTruth, ObjectNoiseTurnsAboutTheObjectNotTheCamera) {
  const Scenario s = buildScenario("movebox", 5);
  const GroundTruthFrame frame = truthOf(s, 0, {false, false, false, false, false});
  PerturbationOptions options;
  options.object_noise_m = 0.0;
  options.object_rotation_noise_rad = 0.05;
  PerturbedGroundTruth perturbed(s.hand, options);
  HandPose theta;
  Eigen::Isometry3d pose;
  perturbed.next(frame, &theta, &pose);
  // The object sits about half a metre from the camera: a rotation about the camera would move it
  // by centimetres. About its own origin, the translation stays.
  EXPECT_LT((pose.translation() - s.frames[0].object_pose.translation()).norm(), 1e-12);
  EXPECT_GT(Eigen::AngleAxisd(pose.linear() * s.frames[0].object_pose.linear().transpose()).angle(), 1e-3);
}

// A tracker's pose error lingers from frame to frame (our depth tracker's wrist error has a lag-1
// autocorrelation of 0.97-1.00): perturbed-gt's noise is correlated like that, with the same spread
// as white noise of the same magnitude.
TEST(PerturbedGroundTruth, PoseNoiseLingersLikeATrackersWithTheSameSpread) {
  const Scenario s = buildScenario("movebox", 5);
  const GroundTruthFrame frame = truthOf(s, 0, {true, true, true, true, true});
  const int seen_joint = fingerDofBase(1) + 1;
  struct Statistics {
    double deviation, lag1;
  };
  const auto statistics = [](const std::vector<double>& x) {
    double mean = 0.0, variance = 0.0, covariance = 0.0;
    for (double v : x) mean += v / x.size();
    for (size_t i = 0; i < x.size(); ++i) {
      variance += (x[i] - mean) * (x[i] - mean) / x.size();
      if (i > 0) covariance += (x[i] - mean) * (x[i - 1] - mean) / x.size();
    }
    return Statistics{std::sqrt(variance), covariance / variance};
  };
  const auto run = [&](double pose_correlation, double joint_correlation) {
    PerturbationOptions options;
    options.jump_probability = 0.0;
    options.pose_noise_correlation = pose_correlation;
    options.joint_noise_correlation = joint_correlation;
    PerturbedGroundTruth perturbed(s.hand, options);
    std::vector<double> wrist, object, joint;
    HandPose theta;
    Eigen::Isometry3d pose;
    for (int i = 0; i < 20000; ++i) {
      perturbed.next(frame, &theta, &pose);
      wrist.push_back(theta[0] - frame.theta[0]);
      object.push_back(pose.translation().x() - s.frames[0].object_pose.translation().x());
      joint.push_back(theta[seen_joint] - frame.theta[seen_joint]);
    }
    return std::array<Statistics, 3>{statistics(wrist), statistics(object), statistics(joint)};
  };
  const auto white = run(0.0, 0.0), lingering = run(0.99, 0.95);
  const PerturbationOptions defaults;
  EXPECT_NEAR(white[0].deviation, defaults.wrist_noise_m, 0.05 * defaults.wrist_noise_m);
  EXPECT_NEAR(lingering[0].deviation, defaults.wrist_noise_m, 0.25 * defaults.wrist_noise_m);
  EXPECT_NEAR(lingering[1].deviation, defaults.object_noise_m, 0.25 * defaults.object_noise_m);
  EXPECT_NEAR(lingering[2].deviation, white[2].deviation, 0.15 * white[2].deviation);
  EXPECT_LT(std::abs(white[0].lag1), 0.05);
  EXPECT_LT(std::abs(white[1].lag1), 0.05);
  EXPECT_NEAR(white[2].lag1, 1.0 - defaults.visible_convergence, 0.05);  // the convergence alone
  EXPECT_NEAR(lingering[0].lag1, 0.99, 0.01);
  EXPECT_NEAR(lingering[1].lag1, 0.99, 0.01);
  EXPECT_GT(lingering[2].lag1, 0.95);
}

// Where the object rests on its support it needs no hand (physics off) even under pose noise;
// lifted and held still in the air it does (physics on).
TEST(PhysicsRefiner, ActivationFollowsSupportAndMotionNotPoseNoise) {
  const Scenario s = buildScenario("movebox", 5);
  PipelineOptions options;
  PhysicsRefiner refiner(s.hand, *s.object, options, RefinementMode::kFull, 30.0, sr300CameraRig());
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 0.0008);
  const Eigen::Isometry3d rest = s.frames[0].object_pose;
  const HandPose open = s.frames[0].theta;
  int carried_at_rest = 0;
  for (int k = 0; k < 60; ++k) {
    Eigen::Isometry3d W = rest;
    W.translation() += Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
    carried_at_rest += refiner.process(k, open, W, cv::Mat()).object_carried;
  }
  EXPECT_LE(carried_at_rest, 1) << "0.8 mm pose noise switched the physics on";
  Eigen::Isometry3d lifted = rest;
  lifted.translation().y() -= 0.02;  // 2 cm up (gravity is +y)
  int carried_in_air = 0;
  for (int k = 60; k < 80; ++k) carried_in_air += refiner.process(k, open, lifted, cv::Mat()).object_carried;
  EXPECT_EQ(carried_in_air, 20);
}

// A head-mounted camera looks down: gravity is not +y of the camera. Sliding the object along the
// table moves it "up" in the camera's y, and lifting it moves it against gravity.
TEST(PhysicsRefiner, SupportAndWeightFollowTheGravityDirection) {
  const Scenario s = buildScenario("movebox", 5);
  const Eigen::Vector3d down(0.0, 0.6, 0.8), along_table(0.0, -0.8, 0.6);
  const Eigen::Isometry3d rest = s.frames[0].object_pose;
  const HandPose open = s.frames[0].theta;
  const auto carriedFrames = [&](const Eigen::Vector3d& shift, std::optional<Eigen::Vector3d> gravity) {
    PhysicsRefiner refiner(s.hand, *s.object, PipelineOptions(), RefinementMode::kFull, 30.0, sr300CameraRig());
    if (gravity) refiner.setGravityDirection(*gravity);
    for (int k = 0; k < 10; ++k) refiner.process(k, open, rest, cv::Mat());
    Eigen::Isometry3d moved = rest;
    moved.translation() += shift;
    int carried = 0;
    for (int k = 10; k < 30; ++k) {
      const FrameResult r = refiner.process(k, open, moved, cv::Mat());
      if (k >= 20) carried += r.object_carried;  // after the window has settled
      if (gravity) {
        EXPECT_LT((r.gravity_direction - *gravity).norm(), 1e-12);
      }
      if (r.physics_active && k >= 20) {
        EXPECT_LT((r.required_force_n + 0.2 * 9.81 * r.gravity_direction).norm(), 1e-6);  // held still
      }
    }
    return carried;
  };
  EXPECT_EQ(carriedFrames(0.02 * along_table, down), 0);  // slid along the table: it rests
  EXPECT_EQ(carriedFrames(-0.02 * down, down), 10);       // lifted 2 cm
  EXPECT_EQ(carriedFrames(0.02 * along_table, std::nullopt), 10) << "+y as gravity takes the slide for a lift";
  PhysicsRefiner refiner(s.hand, *s.object, PipelineOptions(), RefinementMode::kFull, 30.0, sr300CameraRig());
  EXPECT_THROW(refiner.setGravityDirection(Eigen::Vector3d::Zero()), InputError);
}

// With support contacts the physics runs in every frame: while the box rests the table carries its
// weight (with the tips that touch it) and a hand away from it does not move; lifted, the box has no support and the tips hold it. The supports go
// through results.json unchanged.
TEST(PhysicsRefiner, SupportContactsCarryARestingObjectAndVanishWhenItIsLifted) {
  const Scenario s = buildScenario("movebox");
  PipelineOptions options;
  options.dynamics.support_contacts = true;
  options.dynamics.activation_motion_m = 0.0;  // the physics in every frame
  PhysicsRefiner refiner(s.hand, *s.object, options, RefinementMode::kFull, 30.0, sr300CameraRig());
  const double weight_n = options.dynamics.object_mass_kg * options.dynamics.gravity_m_s2;
  int resting = 0, untouched = 0, lifted = 0;
  for (const auto& f : s.frames) {
    const FrameResult r = refiner.process(f.index, f.theta, f.object_pose, cv::Mat());
    EXPECT_TRUE(r.physics_active) << "frame " << f.index;
    const double height_m = s.frames[0].object_pose.translation().y() - f.object_pose.translation().y();
    if (!f.held && height_m < 1e-4 && f.index > 2) {
      ++resting;
      ASSERT_FALSE(r.supports.empty()) << "frame " << f.index;
      EXPECT_LT(r.residual_force_n.norm(), 0.05 * weight_n) << "frame " << f.index;
      double push_n = 0.0, nearest_tip_m = 1.0;
      for (const SupportResult& support : r.supports) push_n += support.optimized.normal_force_n;
      for (const TipResult& t : r.tips) nearest_tip_m = std::min(nearest_tip_m, t.candidate.distance_m);
      if (nearest_tip_m > 0.005) {  // no tip near: the table alone, and the hand stays where it is
        ++untouched;
        EXPECT_NEAR(push_n, weight_n, 0.05 * weight_n) << "frame " << f.index;
        EXPECT_LT((r.theta - r.theta_kinematic).cwiseAbs().maxCoeff(), 1e-4) << "frame " << f.index;
      }
      const FrameResult back = frameResultFromJson(frameResultToJson(r), options.optimizer.friction_mu, "frame");
      ASSERT_EQ(back.supports.size(), r.supports.size());
      for (size_t k = 0; k < r.supports.size(); ++k) {
        EXPECT_LT((back.supports[k].contact.point_m - r.supports[k].contact.point_m).norm(), 1e-12);
        EXPECT_LT((back.supports[k].optimized.force - r.supports[k].optimized.force).norm(), 1e-12);
      }
    }
    if (height_m > 0.01) {
      ++lifted;
      EXPECT_TRUE(r.supports.empty()) << "frame " << f.index;
    }
  }
  EXPECT_GT(resting, 10);
  EXPECT_GT(untouched, 10);
  EXPECT_GT(lifted, 10);
}

// A tracked object's rotation jitters too: about a symmetry axis the depth cannot see it turns by a
// degree or two from frame to frame (rotatebottle, fused model: the physics switched on in single
// frames before the hand held the bottle). Like the motion, the turn is measured between the means of
// the window's halves, so jitter at rest leaves the physics off and a real turn still switches it on.
TEST(PhysicsRefiner, RotationJitterAtRestLeavesThePhysicsOffAndARealTurnSwitchesItOn) {
  const Scenario s = buildScenario("movebox", 5);
  PipelineOptions options;
  options.dynamics.support_tolerance_m = 0.0;  // the turn alone decides
  PhysicsRefiner refiner(s.hand, *s.object, options, RefinementMode::kFull, 30.0, sr300CameraRig());
  std::mt19937 rng(5);
  std::normal_distribution<double> jitter(0.0, 0.012);  // rad about each axis, 1.2 degrees in all
  const Eigen::Isometry3d rest = s.frames[0].object_pose;
  const HandPose open = s.frames[0].theta;
  int carried_at_rest = 0;
  for (int k = 0; k < 200; ++k) {
    const Eigen::Isometry3d turn = rigidFromAxisAngle(Eigen::Vector3d(jitter(rng), jitter(rng), jitter(rng)), Eigen::Vector3d::Zero());
    Eigen::Isometry3d W = rest;
    W.linear() = turn.linear() * rest.linear();
    carried_at_rest += refiner.process(k, open, W, cv::Mat()).object_carried;
  }
  EXPECT_LE(carried_at_rest, 2) << "rotation jitter switched the physics on";
  // Turned about its vertical axis at 0.02 rad a frame (a hand turning a bottle): on within the window.
  int carried_turning = 0;
  for (int k = 0; k < 20; ++k) {
    Eigen::Isometry3d W = rest;
    W.linear() = rigidFromAxisAngle(Eigen::Vector3d(0, 0.02 * (k + 1), 0), Eigen::Vector3d::Zero()).linear() * rest.linear();
    carried_turning += refiner.process(200 + k, open, W, cv::Mat()).object_carried;
  }
  EXPECT_GE(carried_turning, 14);
}

// A finger the optimiser cannot reach (beyond max_candidate_distance_m) keeps its kinematic joints.
TEST(PhysicsRefiner, FarFingersKeepTheirKinematicPose) {
  const Scenario s = buildScenario("movebox");
  PipelineOptions options;
  options.dynamics.activation_motion_m = 0.0;  // physics on in every frame
  PhysicsRefiner refiner(s.hand, *s.object, options, RefinementMode::kFull, 30.0, sr300CameraRig());
  int far_checked = 0;
  for (const auto& f : s.frames) {
    const FrameResult r = refiner.process(f.index, f.theta, f.object_pose, cv::Mat());
    for (int t = 0; t < kFingerCount; ++t) {
      if (r.tips[t].candidate.distance_m <= options.optimizer.max_candidate_distance_m) continue;
      const int d = fingerDofBase(t);
      for (int k = 0; k < 4; ++k) ASSERT_NEAR(r.theta[d + k], r.theta_kinematic[d + k], 1e-9) << "frame " << f.index;
      ++far_checked;
    }
  }
  EXPECT_GT(far_checked, 100);
}

// Full mode: finger joints the frame's depth sees (Eq. 12 per sphere) are held near theta_kin by
// ik.seen_joint_rad_weight, so the IK reaches with the others. A held movebox frame whose depth
// shows every finger sphere (a wall at each sphere's front), with the fingers bent off the truth.
TEST(PhysicsRefiner, SeenFingerJointsMoveLessInTheIk) {
  const Scenario s = buildScenario("movebox");
  const RgbdCameraRig rig = sr300CameraRig();
  auto run = [&](double seen_weight) {
    PipelineOptions options;
    options.ik.seen_joint_rad_weight = seen_weight;
    options.dynamics.activation_motion_m = 0.0;  // physics on in every frame
    PhysicsRefiner refiner(s.hand, *s.object, options, RefinementMode::kFull, 30.0, rig);
    for (int i = 190; i < 200; ++i) refiner.process(i, s.frames[i].theta, s.frames[i].object_pose, cv::Mat());
    HandPose theta_kin = s.frames[200].theta;
    for (int f = 1; f < kFingerCount; ++f) theta_kin[fingerDofBase(f) + 2] -= 0.15;
    const PosedHand posed = s.hand.pose(theta_kin);
    cv::Mat depth(rig.depth.height, rig.depth.width, CV_32FC1, cv::Scalar(0.0f));
    for (size_t k = 0; k < s.hand.spheres().size(); ++k) {
      const Eigen::Vector2d px = rig.depth.project(posed.centres[k]);
      const int u = static_cast<int>(px.x()), v = static_cast<int>(px.y());
      if (u >= 1 && v >= 1 && u + 1 < depth.cols && v + 1 < depth.rows)
        depth(cv::Rect(u - 1, v - 1, 3, 3)) = static_cast<float>(posed.centres[k].z() - s.hand.spheres()[k].radius);
    }
    const FrameResult r = refiner.process(200, theta_kin, s.frames[200].object_pose, depth);
    EXPECT_TRUE(r.physics_active);
    double moved = 0.0;
    for (int i = fingerDofBase(0); i < kHandDofCount; ++i) moved += std::abs(r.theta[i] - theta_kin[i]);
    return moved;
  };
  const double free_joints = run(0.0), seen_joints = run(0.1);
  EXPECT_GT(free_joints, 0.05);
  EXPECT_LT(seen_joints, 0.5 * free_joints);
}

}  // namespace
}  // namespace hoi

#include "pipeline/sequence_run.h"
#include "core/test_support.h"
#include "object/object_shape.h"
#include "object/deformation_graph.h"

namespace hoi {
namespace {

// A frame re-solved from a run's results with the run's parameters is the frame of the run; other
// parameters give another solution.
TEST(SequenceRun, ResolvingAFrameFromResultsReproducesTheRun) {
  const Scenario s = buildScenario("movebox", 220);
  PipelineOptions options;
  PhysicsRefiner refiner(s.hand, *s.object, options, RefinementMode::kFull, 30.0, sr300CameraRig());
  PerturbedGroundTruth kinematics(s.hand, options.perturb);
  LoadedResults run;
  run.mode = "full";
  for (const auto& f : s.frames) {
    GroundTruthFrame gt;
    gt.index = f.index;
    gt.has_theta = true;
    gt.theta = f.theta;
    gt.object_pose = f.object_pose.matrix();
    gt.tips_visible = {true, false, false, false, false};
    HandPose theta;
    Eigen::Isometry3d W;
    kinematics.next(gt, &theta, &W);
    const FrameResult r = refiner.process(f.index, theta, W, cv::Mat());
    kinematics.feedback(r.theta);
    // Through JSON, as the workbench reads it.
    run.frames.push_back(frameResultFromJson(frameResultToJson(r), options.optimizer.friction_mu, "frame"));
  }
  int compared = 0;
  for (int index : {150, 180, 210}) {
    const FrameResult& original = run.frames[index];
    if (!original.physics_active) continue;
    const FrameResult again = resolveFrame(run, index, s.hand, *s.object, options, 30.0, sr300CameraRig(), cv::Mat());
    EXPECT_LT((again.theta - original.theta).cwiseAbs().maxCoeff(), 1e-6) << "frame " << index;
    for (int t = 0; t < kFingerCount; ++t)
      EXPECT_NEAR(again.tips[t].optimized.normal_force_n, original.tips[t].optimized.normal_force_n, 1e-6);
    PipelineOptions slippery = options;
    slippery.optimizer.friction_mu = 0.2;
    const FrameResult other = resolveFrame(run, index, s.hand, *s.object, slippery, 30.0, sr300CameraRig(), cv::Mat());
    double change = 0;
    for (int t = 0; t < kFingerCount; ++t) change += (other.tips[t].optimized.force - original.tips[t].optimized.force).norm();
    EXPECT_GT(change, 1e-3) << "mu 0.2 left the forces of frame " << index << " unchanged";
    ++compared;
  }
  EXPECT_GE(compared, 2);
  EXPECT_THROW(resolveFrame(run, 5000, s.hand, *s.object, options, 30.0, sr300CameraRig(), cv::Mat()), InputError);
}

// A known model from a closed mesh (a 12-face CAD cube) takes the exact distance, right at its
// sharp edges; the same cube with a face missing (as a scan may be) the fused model's k-d tree,
// which still gives the inside and the outside.
TEST(SequenceRun, KnownObjectModelsAreExactWhenTheirSurfaceIsClosed) {
  const test::TempDir dir;
  TriangleMesh cube;
  for (int i = 0; i < 8; ++i) cube.vertices.emplace_back(i & 1 ? 0.02 : -0.02, i & 2 ? 0.02 : -0.02, i & 4 ? 0.02 : -0.02);
  cube.faces = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  saveTriangleMeshPly(cube, dir / "closed.ply");
  TriangleMesh open = cube;
  open.faces.pop_back();
  saveTriangleMeshPly(open, dir / "open.ply");
  const auto box = makeBox(Eigen::Vector3d(0.02, 0.02, 0.02), 0.0);
  const auto closed_model = loadKnownObjectModel(dir / "closed.ply", 0.003);
  const auto open_model = loadKnownObjectModel(dir / "open.ply", 0.003);
  for (const Eigen::Vector3d& p : {Eigen::Vector3d(0.0215, 0.0212, 0.0), Eigen::Vector3d(0.019, 0.0195, 0.005),
                                   Eigen::Vector3d(0.0, 0.0, 0.0), Eigen::Vector3d(0.03, 0.0, 0.01)}) {
    EXPECT_NEAR(closed_model->signedDistance(p), box->signedDistance(p), 1e-6) << p.transpose();
    EXPECT_EQ(open_model->signedDistance(p) < 0, box->signedDistance(p) < 0) << p.transpose();
  }
  // The k-d tree reads the distance to the nearest vertex's tangent plane: off by a millimetre or
  // so beside an edge, where the exact model is exact.
  EXPECT_GT(std::abs(open_model->signedDistance(Eigen::Vector3d(0.0215, 0.0212, 0.0)) -
                     box->signedDistance(Eigen::Vector3d(0.0215, 0.0212, 0.0))), 1e-4);
  EXPECT_TRUE(closed_model->distanceIsExact());
  EXPECT_FALSE(open_model->distanceIsExact());

  // A run's results name the model and how it was queried; the re-solve queries it the same way.
  const Eigen::Vector3d beside_edge(0.0215, 0.0212, 0.0);
  for (const DistanceQuery& query : {DistanceQuery{DistanceQuery::kExact}, DistanceQuery{DistanceQuery::kNearestVertex},
                                      DistanceQuery{DistanceQuery::kGrid, 0.002, 0.01}}) {
    saveTriangleMeshPly(closed_model->mesh(), dir / "run.object.ply");
    writeResults(dir / "run.json", "cube", "full", "tracker", nlohmann::json::object(), {}, "run.object.ply", query);
    const LoadedResults run = readLoadedResults(dir / "run.json");
    EXPECT_EQ(run.object_model_distance.kind, query.kind);
    EXPECT_EQ(run.object_model_distance.grid_spacing_m, query.grid_spacing_m);
    EXPECT_EQ(run.object_model_distance.grid_margin_m, query.grid_margin_m);
    const auto model = loadRunObjectModel(run);
    ASSERT_NE(model, nullptr);
    EXPECT_EQ(model->distanceQuery().kind, query.kind);
    if (query.kind == DistanceQuery::kExact) {
      EXPECT_NEAR(model->signedDistance(beside_edge), box->signedDistance(beside_edge), 1e-6);
    }
  }
  // The hand a run tracked with goes into its results whole (a calibrated hand is in no file).
  const HandModel calibrated = HandModel::makeDefaultRightHand().scaled(1.1, 0.95);
  writeResults(dir / "hand.json", "cube", "bl", "tracker", nlohmann::json::object(), {}, {}, {}, &calibrated);
  const LoadedResults with_hand = readLoadedResults(dir / "hand.json");
  ASSERT_TRUE(with_hand.hand_model.has_value());
  EXPECT_NEAR(with_hand.hand_model->handLengthM(), calibrated.handLengthM(), 1e-12);
  EXPECT_FALSE(readLoadedResults(dir / "run.json").hand_model.has_value());
  test::writeTextFile(dir / "bad.json", R"({"format": "hoi-results/1", "mode": "full", "object_model": "run.object.ply",
      "object_model_distance": "approximate", "frames": []})");
  try {
    readLoadedResults(dir / "bad.json");
    FAIL() << "an unknown object_model_distance was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("object_model_distance"), std::string::npos) << e.what();
  }
}

// object.nonrigid: each frame carries its deformation graph, and the run names the canonical surface
// the graphs warp; the workbench draws every frame's deformed object from them.
TEST(SequenceRun, AFramesDeformationAndTheCanonicalSurfaceRoundTripThroughResults) {
  const test::TempDir dir;
  std::vector<Eigen::Vector3d> plate;
  for (double x = -0.03; x <= 0.03 + 1e-9; x += 0.003)
    for (double y = -0.02; y <= 0.02 + 1e-9; y += 0.003) plate.push_back({x, y, 0.0});
  DeformationGraph graph(plate, NonRigidOptions{});
  graph.mutableNodes()[1].translation = Eigen::Vector3d(0.0012345, -0.002, 0.004);
  graph.mutableNodes()[1].rotation = Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  FrameResult r;
  r.index = 4;
  r.tips_m.fill(Eigen::Vector3d::Zero());
  r.tips_px.fill(Eigen::Vector2d::Zero());
  r.object_deformation = std::make_shared<const DeformationSnapshot>(graph.snapshot());
  FrameResult rigid = r;
  rigid.index = 5;
  rigid.object_deformation = nullptr;
  TriangleMesh canonical;
  canonical.vertices = {{0, 0, 0}, {0.01, 0, 0}, {0, 0.01, 0}};
  canonical.faces = {{0, 1, 2}};
  saveTriangleMeshPly(canonical, dir / "run.object.canonical.ply");
  writeResults(dir / "run.json", "plate", "full", "tracker", nlohmann::json::object(), {r, rigid}, {}, {}, nullptr,
               "run.object.canonical.ply");
  const LoadedResults run = readLoadedResults(dir / "run.json");
  ASSERT_EQ(run.frames.size(), 2u);
  ASSERT_NE(run.frames[0].object_deformation, nullptr);
  EXPECT_EQ(run.frames[1].object_deformation, nullptr);
  const DeformationGraph back(*run.frames[0].object_deformation, "frame 4");
  ASSERT_EQ(back.nodeCount(), graph.nodeCount());
  // Written to a micrometre and a microradian.
  for (size_t i = 0; i < plate.size(); i += 7) EXPECT_LT((back.warp(plate[i]) - graph.warp(plate[i])).norm(), 1e-5);
  EXPECT_EQ(run.object_canonical_model_path, dir / "run.object.canonical.ply");
  const auto surface = loadRunCanonicalSurface(run);
  ASSERT_NE(surface, nullptr);
  EXPECT_EQ(surface->vertices.size(), 3u);

  // A malformed deformation names the frame and the field.
  nlohmann::json j = frameResultToJson(r);
  j["object_deformation"]["translations_um"][2] = {1, 2};
  try {
    frameResultFromJson(j, 0.8, "frame");
    FAIL() << "a translation of 2 numbers was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("frame 4: object_deformation: translations_um[2]"), std::string::npos) << e.what();
  }
  j = frameResultToJson(r);
  j["object_deformation"]["rotations_urad"].erase(0);
  EXPECT_THROW(frameResultFromJson(j, 0.8, "frame"), InputError);  // one list short
  j = frameResultToJson(r);
  j["object_deformation"]["node_neighbours"] = 0;
  try {
    frameResultFromJson(j, 0.8, "frame");
    FAIL() << "a blend of no nodes was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("node_neighbours"), std::string::npos) << e.what();
  }
  j = frameResultToJson(r);
  j["object_deformation"]["positions_um"][0][1] = "x";
  EXPECT_THROW(frameResultFromJson(j, 0.8, "frame"), InputError);
}

}  // namespace
}  // namespace hoi
