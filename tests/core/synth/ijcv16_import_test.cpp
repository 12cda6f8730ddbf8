#include "synth/ijcv16_import.h"

#include <gtest/gtest.h>

#include "core/test_support.h"
#include "geometry/rigid_transform.h"
#include "hand/hand_model.h"
#include "base/error.h"
#include "io/sequence_folder.h"
#include "io/ground_truth.h"

namespace hoi {
namespace {
namespace fs = std::filesystem;

fs::path ijcv16Dir() { return fs::path(HOI_SHARED_DATA_DIR) / "ijcv16"; }

TEST(Ijcv16Import, SkinnedHandFollowsTheRecordedMotion) {
  if (!fs::exists(ijcv16Dir() / "Models" / "20")) GTEST_SKIP() << "reference data not found at " << ijcv16Dir();
  const SkinnedModel hand = loadSkinnedModel(ijcv16Dir() / "Models" / "20", "Model_Hand_R");
  EXPECT_EQ(hand.rest_mesh.vertices.size(), 10002u);
  EXPECT_EQ(hand.rest_mesh.faces.size(), 20000u);
  EXPECT_EQ(hand.bones.size(), 20u);
  EXPECT_EQ(hand.frameCount(), 187);
  // Frame 0 is the rest pose: skinning reproduces the rest mesh.
  const auto rest = hand.posedVertices(0);
  for (size_t v = 0; v < rest.size(); v += 97) EXPECT_LT((rest[v] - hand.rest_mesh.vertices[v]).norm(), 1e-6);
  // Later frames are in front of the Kinect (z between 0.3 and 1.2 m).
  const auto posed = hand.posedVertices(100);
  for (size_t v = 0; v < posed.size(); v += 97) {
    EXPECT_GT(posed[v].z(), 0.3);
    EXPECT_LT(posed[v].z(), 1.2);
  }
}

// The hand-only sequences (named 08 .. 14) are what the shipped pose prior is learned from.
TEST(Ijcv16Import, FitsTheSphereMeshHandToRecordedHandOnlyMotion) {
  if (!fs::exists(ijcv16Dir() / "Models" / "08")) GTEST_SKIP() << "reference data not found at " << ijcv16Dir();
  int reported = 0;
  const std::vector<HandPose> poses = fitRecordedHandMotion(ijcv16Dir(), 8, 4, [&](int done, int) { reported = done; });
  ASSERT_EQ(poses.size(), 4u);
  EXPECT_EQ(reported, 4);
  const HandModel hand = HandModel::makeDefaultRightHand();
  for (const HandPose& theta : poses) {
    EXPECT_TRUE(theta.allFinite());
    EXPECT_TRUE(hand.limits().contains(theta, 1e-6));
    EXPECT_GT(theta[2], 0.3);  // in front of the Kinect
  }
  // One frame to the next the recorded hand moves a little, not a jump.
  EXPECT_LT((poses[1].head<3>() - poses[0].head<3>()).norm(), 0.03);
  EXPECT_THROW(fitRecordedHandMotion(ijcv16Dir(), 7, 1), InputError);
}

TEST(Ijcv16Import, RendersASequenceWithContactsAndGroundTruth) {
  if (!fs::exists(ijcv16Dir() / "Models" / "20")) GTEST_SKIP() << "reference data not found at " << ijcv16Dir();
  test::TempDir dir;
  Ijcv16ImportOptions options;
  options.frame_count = 0;
  options.noise = "none";
  options.fit_hand = false;  // the fit has its own test below
  const int frames = importIjcv16Sequence(ijcv16Dir(), options, dir / "seq");
  EXPECT_EQ(frames, 186);
  SequenceFolderSource source(dir / "seq");
  const GroundTruth truth = readGroundTruth(dir / "seq" / "ground_truth.json");
  ASSERT_EQ(truth.frames.size(), 186u);
  int contact_frames = 0;
  for (const auto& f : truth.frames) {
    int contacts = 0;
    for (const auto& c : f.contacts) contacts += c.in_contact;
    contact_frames += contacts >= 2;
  }
  EXPECT_GT(contact_frames, 50);  // a real grasp-and-carry
  // Visible fingertips project onto hand pixels of the depth image.
  const Frame frame = source.read(100);
  const auto& gt = truth.frames[100];
  for (int t = 0; t < 5; ++t) {
    if (!gt.tips_visible[t]) continue;
    const Eigen::Vector2d px = source.info().cameras.depth.project(gt.tips_m[t]);
    const double z = frame.depth.at<uint16_t>(std::lround(px.y()), std::lround(px.x())) * source.info().depth_scale_m;
    EXPECT_NEAR(z, gt.tips_m[t].z(), 0.006) << "tip " << t;
  }
}

TEST(Ijcv16Import, FitsTheSphereMeshHandToTheRecordedOne) {
  if (!fs::exists(ijcv16Dir() / "Models" / "20")) GTEST_SKIP() << "reference data not found at " << ijcv16Dir();
  test::TempDir dir;
  Ijcv16ImportOptions options;
  options.frame_count = 4;
  options.noise = "none";
  ASSERT_EQ(importIjcv16Sequence(ijcv16Dir(), options, dir / "seq"), 4);
  const GroundTruth truth = readGroundTruth(dir / "seq" / "ground_truth.json");
  ASSERT_EQ(truth.hand_model_file, "hand.json");
  const HandModel hand = HandModel::load(dir / "seq" / "hand.json");
  for (const auto& f : truth.frames) {
    // W is a rotation to the pipeline's tolerance (the recorded ones are written in float precision).
    EXPECT_NO_THROW(validateRigid(Eigen::Isometry3d(f.object_pose), "W")) << "frame " << f.index;
    ASSERT_TRUE(f.has_theta);
    // The fitted fingertip spheres end where the recorded fingers do: their centres about one
    // radius (4-6 mm) inside the recorded fingertip points (measured: 6.6 mm on average).
    const PosedHand posed = hand.pose(f.theta);
    double mean = 0.0;
    for (int t = 0; t < kFingerCount; ++t) mean += (posed.centres[hand.fingertipSphere(t)] - f.tips_m[t]).norm() / kFingerCount;
    EXPECT_LT(mean, 0.010) << "frame " << f.index;
  }
}

TEST(Ijcv16Import, MissingFileIsNamed) {
  if (!fs::exists(ijcv16Dir() / "Models" / "20")) GTEST_SKIP() << "reference data not found at " << ijcv16Dir();
  test::TempDir dir;
  const fs::path models = dir / "ijcv16" / "Models" / "20";
  fs::create_directories(models);
  for (const auto& entry : fs::directory_iterator(ijcv16Dir() / "Models" / "20"))
    if (entry.path().filename() != "Model_Hand_R.SKIN") fs::create_symlink(entry.path(), models / entry.path().filename());
  try {
    importIjcv16Sequence(dir / "ijcv16", Ijcv16ImportOptions(), dir / "out");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("Model_Hand_R.SKIN"), std::string::npos) << e.what();
  }
  EXPECT_THROW(importIjcv16Sequence(dir / "nowhere", Ijcv16ImportOptions(), dir / "out"), InputError);
  Ijcv16ImportOptions other;
  other.sequence = 99;
  EXPECT_THROW(importIjcv16Sequence(dir / "ijcv16", other, dir / "out"), InputError);
}

TEST(Ijcv16Import, MalformedMotionIsNamed) {
  test::TempDir dir;
  test::writeTextFile(dir / "M.OFF", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  test::writeTextFile(dir / "M.MOTION", "Bone\n1 0 0 0 1 0 0 0 1 0 0 0\n1 0 0 0 1 0 0\n");
  test::writeTextFile(dir / "M.SKIN", "1\nBone\n1\n1\n1\n");
  EXPECT_THROW(loadSkinnedModel(dir.path(), "M"), InputError);
}

}  // namespace
}  // namespace hoi
