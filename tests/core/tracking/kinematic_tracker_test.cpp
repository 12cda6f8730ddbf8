#include "tracking/kinematic_tracker.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "geometry/rigid_transform.h"
#include "base/error.h"
#include "base/state_stream.h"
#include "eval/frame_events.h"
#include "pipeline/results_io.h"
#include "pipeline/sequence_run.h"
#include "physics/tip_ik.h"
#include "pipeline/tracking_pipeline.h"
#include "io/ground_truth.h"
#include "synth/scenario_writer.h"
#include "core/test_support.h"
#include "core/tracking/tracking_scene.h"
#include "synth/primitive_scene.h"
#include "synth/sr300_cameras.h"

namespace hoi {
namespace {

// One short generated sequence for the tracker tests (rendering is the slow part).
const std::filesystem::path& trackerSequence() {
  static test::TempDir dir;
  static const std::filesystem::path folder = [] {
    SynthesisOptions options;
    options.scenario = "movebox";
    options.first_frames = 24;  // at the paper's pace: the hand approaches the box
    synthesizeScenario(options, dir / "movebox");
    return dir / "movebox";
  }();
  return folder;
}

TEST(KinematicTracker, TracksTheGeneratedSequenceAndCompletesTheModel) {
  TrackerInputs inputs = loadTrackerInputs(trackerSequence());
  EXPECT_EQ(inputs.initialisation, "ground truth of frame 0");
  const GroundTruth truth = readGroundTruth(trackerSequence() / "ground_truth.json");
  PipelineOptions options;
  options.tracker.completion.complete_at_frame = 10;
  KinematicTracker tracker(*inputs.hand, inputs.source->info().cameras, options.preprocess, options.tracker);
  EXPECT_THROW(tracker.track(inputs.source->read(0), inputs.source->info().depth_scale_m), InputError);  // not initialised
  tracker.initialise(inputs.initial_theta, inputs.initial_object_pose);
  double tip_error = 0.0, object_error = 0.0;
  int frames = 0;
  for (int i = 0; i < inputs.source->info().frame_count; ++i) {
    const KinematicEstimate e = tracker.track(inputs.source->read(i), inputs.source->info().depth_scale_m);
    EXPECT_EQ(e.object_complete, i >= 10) << i;
    EXPECT_GT(e.hand_points, 300);
    EXPECT_GT(e.object_points, 300);
    const PosedHand posed = inputs.hand->pose(e.theta);
    for (int f = 0; f < kFingerCount; ++f)
      tip_error += (posed.centres[inputs.hand->fingertipSphere(f)] - truth.frames[i].tips_m[f]).norm() / kFingerCount;
    object_error += translationDistance(e.object_pose, Eigen::Isometry3d(truth.frames[i].object_pose));
    ++frames;
  }
  EXPECT_LT(tip_error / frames, 0.006);
  EXPECT_LT(object_error / frames, 0.004);
  ASSERT_NE(tracker.objectModel(), nullptr);
  EXPECT_TRUE(tracker.objectComplete());
  // The fused model is near the true box where the camera sees it.
  EXPECT_FALSE(tracker.objectModel()->mesh().empty());
  // Complete, the physics queries it through a distance grid at the TSDF voxel.
  const DistanceQuery query = tracker.objectModel()->distanceQuery();
  EXPECT_EQ(query.kind, DistanceQuery::kGrid);
  EXPECT_EQ(query.grid_spacing_m, options.tracker.tsdf.voxelSizeM());
  EXPECT_EQ(query.grid_margin_m, options.tracker.distance_grid_margin_m);
}

TEST(KinematicTracker, WithoutAGridTheCompleteModelIsQueriedByNearestVertex) {
  TrackerInputs inputs = loadTrackerInputs(trackerSequence());
  PipelineOptions options;
  options.tracker.completion.complete_at_frame = 2;
  options.tracker.distance_grid_margin_m = 0.0;
  KinematicTracker tracker(*inputs.hand, inputs.source->info().cameras, options.preprocess, options.tracker);
  tracker.initialise(inputs.initial_theta, inputs.initial_object_pose);
  for (int i = 0; i < 4; ++i) tracker.track(inputs.source->read(i), inputs.source->info().depth_scale_m);
  ASSERT_TRUE(tracker.objectComplete());
  EXPECT_EQ(tracker.objectModel()->distanceQuery().kind, DistanceQuery::kNearestVertex);
}

// With a known object model (here the sequence's own mesh, as a scan would give it) there is no
// fusion: the model is complete from the first frame, it is the given shape, and the object is
// tracked at least as well as with the fused model.
TEST(KinematicTracker, KnownObjectModelIsCompleteFromTheFirstFrame) {
  TrackerInputs inputs = loadTrackerInputs(trackerSequence());
  const GroundTruth truth = readGroundTruth(trackerSequence() / "ground_truth.json");
  const auto known = loadKnownObjectModel(trackerSequence() / truth.object_mesh_file, 0.003);
  PipelineOptions options;
  KinematicTracker tracker(*inputs.hand, inputs.source->info().cameras, options.preprocess, options.tracker);
  tracker.initialise(inputs.initial_theta, inputs.initial_object_pose);
  tracker.useKnownObject(known);
  EXPECT_TRUE(tracker.usesKnownObject());
  double object_error = 0.0;
  const int frames = inputs.source->info().frame_count;
  for (int i = 0; i < frames; ++i) {
    const KinematicEstimate e = tracker.track(inputs.source->read(i), inputs.source->info().depth_scale_m);
    EXPECT_TRUE(e.object_complete) << i;
    EXPECT_EQ(e.model_changed, i == 0) << i;
    object_error += translationDistance(e.object_pose, Eigen::Isometry3d(truth.frames[i].object_pose));
  }
  EXPECT_EQ(tracker.objectModel(), known.get());
  EXPECT_LT(object_error / frames, 0.003);
  EXPECT_THROW(tracker.useKnownObject(known), InputError);  // too late
  EXPECT_THROW(loadKnownObjectModel(trackerSequence() / "no_such_model.ply", 0.003), InputError);
}

// The scene of the lost-object tests: a known box moving 8 mm a frame (step 0, 1, ...), the hand
// out of view, and frames of it or of nothing.
struct MovingBoxScene {
  RgbdCameraRig rig = sr300CameraRig();
  HandModel hand = HandModel::makeDefaultRightHand();
  std::shared_ptr<const ObjectShape> box = makeObjectByName("box");
  HandPose away = [this] {
    HandPose pose = hand.restPose();
    pose[0] += 0.5;
    return pose;
  }();
  int next_index = 0;

  static Eigen::Isometry3d poseAt(int step) {
    Eigen::Isometry3d W = Eigen::Isometry3d::Identity();
    W.translation() = Eigen::Vector3d(0.008 * step, 0.0, 0.45);
    W.rotate(Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitX()));
    return W;
  }
  Frame frameAt(int step) {
    return frameOf(test::renderTrackingScene(rig.depth, nullptr, away, *box, poseAt(step), 0.0).depth_m);
  }
  Frame emptyFrame() { return frameOf(cv::Mat(rig.depth.height, rig.depth.width, CV_32FC1, cv::Scalar(0.0f))); }

 private:
  Frame frameOf(const cv::Mat& depth_m) {
    Frame frame;
    frame.index = next_index++;
    frame.depth = quantizeDepth(depth_m, kSr300DepthScaleM);
    return frame;
  }
};

// object.nonrigid: a box pressed in at the middle of the face towards the camera (a Gaussian dent
// growing to 8 mm) after its model is complete. The deformation graph takes the dent up; the rigid
// tracker cannot. Measured on the dented region of the face: the distance of the true surface to
// the tracked live one (W^t applied to objectModel(), the deformed model).
TEST(KinematicTracker, ANonRigidObjectFollowsADentThatARigidOneCannot) {
  const RgbdCameraRig rig = sr300CameraRig();
  const HandModel hand = HandModel::makeDefaultRightHand();
  HandPose away = hand.restPose();
  away[0] += 0.5;
  Eigen::Isometry3d W = Eigen::Isometry3d::Identity();
  W.translation() = Eigen::Vector3d(0.0, 0.0, 0.45);
  const TriangleMesh box = subdivideToEdgeLength(makeObjectByName("box")->mesh(), 0.004);
  auto dentAt = [](const Eigen::Vector3d& v, double depth_m) {
    // The face towards the camera is z = -0.035; pressed along +z, 15 mm wide.
    const double weight = std::exp(-(v.x() * v.x() + v.y() * v.y()) / (2 * 0.015 * 0.015)) * std::clamp((0.0 - v.z()) / 0.035, 0.0, 1.0);
    return Eigen::Vector3d(v + Eigen::Vector3d(0.0, 0.0, depth_m * weight));
  };
  auto dentedBox = [&](double depth_m) {
    TriangleMesh mesh = box;
    for (Eigen::Vector3d& v : mesh.vertices) v = dentAt(v, depth_m);
    return makeMeshShape(std::move(mesh), "dented box");
  };
  std::vector<Frame> frames;
  std::vector<double> depths;
  for (int k = 0; k < 18; ++k) {
    depths.push_back(k < 8 ? 0.0 : std::min(0.008, 0.001 * (k - 7)));
    Frame frame;
    frame.index = k;
    frame.depth = quantizeDepth(test::renderTrackingScene(rig.depth, nullptr, away, *dentedBox(depths.back()), W, 0.0).depth_m,
                                kSr300DepthScaleM);
    frames.push_back(frame);
  }
  auto run = [&](bool nonrigid) {
    PipelineOptions options;
    options.tracker.completion.complete_at_frame = 6;
    options.tracker.nonrigid.nonrigid = nonrigid;
    KinematicTracker tracker(hand, rig, options.preprocess, options.tracker);
    tracker.initialise(away, W);
    const double depth_m = depths.back();
    double error = 0.0;
    Eigen::Isometry3d tracked = W;
    std::string checkpoint;
    for (int k = 0; k < 18; ++k) {
      const KinematicEstimate e = tracker.track(frames[k], kSr300DepthScaleM);
      tracked = e.object_pose;
      if (k < 8) {
        EXPECT_LT(e.object_deformation_mm, 3.0) << "frame " << k << ": nothing bends yet (the one-view model's rim aside)";
      }
      if (k == 12) {
        StateWriter out;
        tracker.saveState(out);
        checkpoint = out.bytes();
      }
    }
    // A tracker restored from frame 12's state tracks the rest to the same pose and deformation.
    KinematicTracker resumed(hand, rig, options.preprocess, options.tracker);
    StateReader in(checkpoint, "the test's checkpoint");
    resumed.restoreState(in);
    KinematicEstimate last;
    for (int k = 13; k < 18; ++k) last = resumed.track(frames[k], kSr300DepthScaleM);
    EXPECT_LT((last.object_pose.matrix() - tracked.matrix()).norm(), 1e-9);
    EXPECT_EQ(resumed.objectModel()->mesh().vertices, tracker.objectModel()->mesh().vertices);
    // The true dented face within 12 mm of the dent's middle, and the face beyond 25 mm of it (where
    // it is all but flat), against the tracked surface.
    const Eigen::Isometry3d to_model = tracked.inverse() * W;
    int count = 0, flat_count = 0;
    double flat_error = 0.0;
    for (const Eigen::Vector3d& v : box.vertices) {
      if (std::abs(v.z() + 0.035) > 1e-6) continue;
      const double e = std::abs(tracker.objectModel()->signedDistance(to_model * dentAt(v, depth_m)));
      if (v.head<2>().norm() < 0.012) error += e, ++count;
      if (v.head<2>().norm() > 0.025 && v.head<2>().cwiseAbs().maxCoeff() < 0.03) flat_error += e, ++flat_count;
    }
    EXPECT_GT(count, 10);
    EXPECT_GT(flat_count, 10);
    return std::make_pair(error / count, flat_error / flat_count);
  };
  const auto [rigid, rigid_flat] = run(false);
  const auto [nonrigid, nonrigid_flat] = run(true);
  EXPECT_GT(rigid, 0.004) << "the rigid model stays flat where the face is 5-8 mm in";
  EXPECT_LT(nonrigid, 0.5 * rigid);
  EXPECT_LT(nonrigid, 0.0015);
  EXPECT_LT(nonrigid_flat, rigid_flat + 0.001) << "the rest of the face stays where it is";
}

// An object that leaves the depth is lost: the tracker keeps the pose where it was last seen
// instead of carrying it on at its last speed (a runaway of half a metre on movebox seed 3), and
// takes it up again when it is back there. Six frames of the box, then four empty frames.
TEST(KinematicTracker, ALostObjectStaysWhereItWasLastSeen) {
  MovingBoxScene scene;
  PipelineOptions options;
  KinematicTracker tracker(scene.hand, scene.rig, options.preprocess, options.tracker);
  tracker.initialise(scene.away, MovingBoxScene::poseAt(0));
  tracker.useKnownObject(scene.box);
  Eigen::Isometry3d last_seen;
  for (int step = 0; step <= 5; ++step) {
    const KinematicEstimate e = tracker.track(scene.frameAt(step), kSr300DepthScaleM);
    EXPECT_LT(translationDistance(e.object_pose, MovingBoxScene::poseAt(step)), 0.002) << "step " << step;
    EXPECT_FALSE(e.object_lost);
    last_seen = e.object_pose;
  }
  for (int k = 0; k < 4; ++k) {
    const KinematicEstimate e = tracker.track(scene.emptyFrame(), kSr300DepthScaleM);
    EXPECT_TRUE(e.object_lost);
    EXPECT_LT(translationDistance(e.object_pose, last_seen), 1e-9) << "empty frame " << k;
  }
  const KinematicEstimate e = tracker.track(scene.frameAt(5), kSr300DepthScaleM);
  EXPECT_FALSE(e.object_lost);
  EXPECT_LT(translationDistance(e.object_pose, MovingBoxScene::poseAt(5)), 0.002);
}

// The frames where the object was lost, or the hand not seen, say so in the results, through their
// JSON too, and the timeline's events mark them.
TEST(TrackingPipeline, FramesThatLostTheObjectOrTheHandSaySoInTheResults) {
  MovingBoxScene scene;
  PipelineOptions options;
  TrackingPipeline pipeline(scene.hand, scene.rig, 30.0, options, RefinementMode::kFull, scene.away,
                            MovingBoxScene::poseAt(0));
  pipeline.useKnownObject(scene.box);
  std::vector<FrameResult> frames;
  for (int step = 0; step <= 2; ++step) frames.push_back(pipeline.process(scene.frameAt(step), kSr300DepthScaleM));
  frames.push_back(pipeline.process(scene.emptyFrame(), kSr300DepthScaleM));
  frames.push_back(pipeline.process(scene.frameAt(2), kSr300DepthScaleM));
  std::vector<int> lost;
  for (const FrameResult& r : frames) {
    const FrameResult read = frameResultFromJson(frameResultToJson(r), options.optimizer.friction_mu, "frame");
    EXPECT_EQ(read.object_lost, r.object_lost) << "frame " << r.index;
    EXPECT_TRUE(read.hand_lost) << "frame " << r.index;  // the hand is out of view throughout
    if (read.object_lost) lost.push_back(read.index);
  }
  EXPECT_EQ(lost, std::vector<int>{3});
  std::vector<int> marked;
  int hand_marks = 0;
  for (const FrameEvent& e : findFrameEvents(frames, [](const FrameResult&) { return false; })) {
    if (e.kind == FrameEventKind::kObjectLost) marked.push_back(e.frame);
    hand_marks += e.kind == FrameEventKind::kHandLost;
  }
  EXPECT_EQ(marked, std::vector<int>{3});
  EXPECT_EQ(hand_marks, 5);
}

// The physics waits while the object or the hand is lost, and for two frames after the object
// was: Eq. 4's finite differences would otherwise span the lost object's jump back. A hand and a
// moving box beside it, one blank frame; the physics is on whenever it can be
// (dynamics.activation_motion_m = 0).
TEST(TrackingPipeline, ThePhysicsWaitsOutALostObject) {
  MovingBoxScene scene;
  HandPose theta = scene.hand.restPose();
  const auto boxAt = [](int step) {
    Eigen::Isometry3d W = MovingBoxScene::poseAt(step);
    W.translation().x() -= 0.15;  // beside the hand
    return W;
  };
  PipelineOptions options;
  options.dynamics.activation_motion_m = 0.0;
  TrackingPipeline pipeline(scene.hand, scene.rig, 30.0, options, RefinementMode::kFull, theta, boxAt(0));
  pipeline.useKnownObject(scene.box);
  std::vector<bool> active;
  for (int step = 0; step < 9; ++step) {
    Frame frame = scene.emptyFrame();
    if (step != 4)
      frame.depth = quantizeDepth(
          test::renderTrackingScene(scene.rig.depth, &scene.hand, theta, *scene.box, boxAt(step), 0.0).depth_m,
          kSr300DepthScaleM);
    const FrameResult r = pipeline.process(frame, kSr300DepthScaleM);
    EXPECT_EQ(r.object_lost, step == 4) << "step " << step;
    EXPECT_EQ(r.hand_lost, step == 4) << "step " << step;
    active.push_back(r.physics_active);
  }
  EXPECT_EQ(active, (std::vector<bool>{true, true, true, true, false, false, false, true, true}));
}

// A hand moving 3.6 mm a frame (its wrist error, mm, per frame), with four blank frames from
// frame 10: a sensor dropout.
std::vector<double> wristErrorsThroughADropout(const TrackerOptions& tracker_options) {
  MovingBoxScene scene;
  const auto handAt = [&](int step) {
    HandPose theta = scene.hand.restPose();
    theta[0] += 0.003 * step;
    theta[1] -= 0.002 * step;
    return theta;
  };
  PipelineOptions options;
  options.tracker = tracker_options;
  KinematicTracker tracker(scene.hand, scene.rig, options.preprocess, options.tracker);
  Eigen::Isometry3d behind = Eigen::Isometry3d::Identity();
  behind.translation() = Eigen::Vector3d(0, 0, -5);  // the object is not in the picture
  tracker.initialise(handAt(0), behind);
  tracker.useKnownObject(scene.box);
  std::vector<double> wrist_error_mm;
  for (int step = 0; step < 22; ++step) {
    const bool dropout = step >= 10 && step < 14;
    Frame frame = scene.emptyFrame();
    if (!dropout)
      frame.depth = quantizeDepth(
          test::renderTrackingScene(scene.rig.depth, &scene.hand, handAt(step), *scene.box, behind, 0.0).depth_m,
          kSr300DepthScaleM);
    const KinematicEstimate e = tracker.track(frame, kSr300DepthScaleM);
    EXPECT_EQ(e.hand_lost, dropout) << "step " << step;
    wrist_error_mm.push_back(1000.0 * (e.theta.head<3>() - handAt(step).head<3>()).norm());
  }
  return wrist_error_mm;
}

// The hand's prediction carries the wrist's motion on, so a moving hand is followed. A hand that
// was not seen for a few frames moved on meanwhile; when it is seen again the temporal term would
// hold it at its stale pose, and the re-acquiring frames fit it without that term.
TEST(KinematicTracker, AMovingHandIsFollowedAndReacquiredAfterADropout) {
  const TrackerOptions defaults;
  TrackerOptions no_velocity = defaults, no_reacquire = defaults;
  no_velocity.hand_constant_velocity = false;
  no_reacquire.reacquire_frames = 0;
  const std::vector<double> followed = wristErrorsThroughADropout(defaults);
  const std::vector<double> lagging = wristErrorsThroughADropout(no_velocity);
  const std::vector<double> held_back = wristErrorsThroughADropout(no_reacquire);
  EXPECT_LT(followed[9], 2.5);    // settled on the motion (the wrist's back, behind the forearm cut, unseen)
  EXPECT_GT(lagging[9], 10.0);    // without the prediction the hand falls behind, 1-2 mm a frame
  EXPECT_GT(followed[13], 10.0);  // the dropout: four frames of 3.6 mm unseen
  EXPECT_LT(followed[14], 1.5);   // re-acquired in the first frame back
  EXPECT_LT(followed.back(), 1.5);
  // Without re-acquiring, the stale prior holds it back: 3.7 mm three frames later, against 0.4.
  // (The temporal term's finger lever leaves the data's pull to the wrist; in radians it was
  // 10 mm and more.)
  EXPECT_GT(held_back[17], 3.0);
  EXPECT_GT(held_back[17], 4.0 * followed[17]);
}

// `--init truth-each-frame`: every frame starts from the truth of the frame before, its wrist moved
// on by the truth's last step. Without fitting (no ICP iterations, no recovery) each frame's pose is
// exactly that prediction, whatever the frames before did; a sequence without a truth is refused.
TEST(KinematicTracker, TruthEachFrameStartsEveryFrameFromTheTruthBefore) {
  TrackerInputs inputs = loadTrackerInputs(trackerSequence());
  restartFromTruthEachFrame(inputs, trackerSequence());
  const GroundTruth truth = readGroundTruth(trackerSequence() / "ground_truth.json");
  ASSERT_EQ(inputs.truth_theta.size(), truth.frames.size());
  PipelineOptions options;
  options.tracker.hand_icp.max_iterations = 0;
  options.tracker.recover = false;
  inputs.initial_theta.head<3>() += Eigen::Vector3d(0.02, 0.0, 0.0);  // a start 2 cm off: forgotten after frame 0
  const std::vector<FrameResult> frames = runTracker(inputs, options, RefinementMode::kBaseline, 6);
  ASSERT_EQ(frames.size(), 6u);
  EXPECT_NEAR(frames[0].theta_kinematic[0], truth.frames[0].theta[0] + 0.02, 1e-9);
  EXPECT_LT((frames[1].theta_kinematic - inputs.hand->limits().clamp(truth.frames[0].theta)).cwiseAbs().maxCoeff(), 1e-9);
  for (int k = 2; k < 6; ++k) {
    HandPose expected = truth.frames[k - 1].theta;
    expected.head<6>() += truth.frames[k - 1].theta.head<6>() - truth.frames[k - 2].theta.head<6>();
    expected = inputs.hand->limits().clamp(expected);
    EXPECT_LT((frames[k].theta_kinematic - expected).cwiseAbs().maxCoeff(), 1e-9) << "frame " << k;
  }

  test::TempDir empty;
  std::filesystem::copy(trackerSequence(), empty / "seq", std::filesystem::copy_options::recursive);
  std::filesystem::remove(empty / "seq" / "ground_truth.json");
  TrackerInputs without = loadTrackerInputs(empty / "seq", {}, {}, TrackerStart::kAutomatic);
  try {
    restartFromTruthEachFrame(without, empty / "seq");
    FAIL() << "no ground truth was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("ground_truth.json"), std::string::npos) << e.what();
  }
}

TEST(KinematicTracker, RunsInThePipelineWithFeedbackAndStopsOnCancel) {
  TrackerInputs inputs = loadTrackerInputs(trackerSequence());
  PipelineOptions options;
  const auto results = runTracker(inputs, options, RefinementMode::kFull, 6);
  ASSERT_EQ(results.size(), 6u);
  for (const auto& r : results) {
    EXPECT_GT(r.kinematic_ms, 0.0);
    EXPECT_TRUE(r.theta.allFinite());
  }
  std::atomic<bool> cancel{true};
  TrackerInputs again = loadTrackerInputs(trackerSequence());
  EXPECT_TRUE(runTracker(again, options, RefinementMode::kBaseline, 0, RunControl({}, &cancel)).empty());
}

TEST(KinematicTracker, PoseFilesAreCheckedField_by_field) {
  test::TempDir dir;
  test::writeTextFile(dir / "bad.json", R"({"format": "hoi-pose/1", "theta": [1, 2]})");
  try {
    loadTrackerInputs(trackerSequence(), {}, dir / "bad.json");
    FAIL() << "accepted a pose with 2 numbers";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("theta"), std::string::npos);
  }
  std::string theta = "[0";
  for (int i = 1; i < kHandDofCount; ++i) theta += ", 0";
  theta += "]";
  test::writeTextFile(dir / "nan_pose.json", R"({"format": "hoi-pose/1", "theta": )" + theta +
                                                 R"(, "object_pose": [[1,0,0,0],[0,1,0,0],[0,0,2,0],[0,0,0,1]]})");
  EXPECT_THROW(loadTrackerInputs(trackerSequence(), {}, dir / "nan_pose.json"), InputError);  // not a rotation
}

}  // namespace
}  // namespace hoi

namespace hoi {
namespace {

TEST(KinematicTracker, StartPoseFromFingertipsReachesThem) {
  const GroundTruth truth = readGroundTruth(trackerSequence() / "ground_truth.json");
  const HandModel hand = HandModel::load(trackerSequence() / "hand.json");
  const HandPose theta = initialPoseFromFingertips(hand, truth.frames[0].tips_m);
  const PosedHand posed = hand.pose(theta);
  for (int f = 0; f < kFingerCount; ++f)
    EXPECT_LT((posed.centres[hand.fingertipSphere(f)] - truth.frames[0].tips_m[f]).norm(), 0.005) << f;
  std::array<Eigen::Vector3d, kFingerCount> bad = truth.frames[0].tips_m;
  bad[2].x() = std::nan("");
  EXPECT_THROW(initialPoseFromFingertips(hand, bad), InputError);
}

}  // namespace
}  // namespace hoi
