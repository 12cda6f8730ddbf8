#include "sim/benchmark_split.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <random>
#include <set>

#include "hand/hand_mesh.h"
#include "base/error.h"
#include "io/ground_truth.h"
#include "synth/mesh_renderer.h"
#include "synth/sr300_cameras.h"

namespace hoi {
namespace {

TEST(BenchmarkSplit, DevAndTestShareNoObjectAndNoSeed) {
  const auto dev = benchmarkSplit("dev"), test = benchmarkSplit("test");
  std::set<std::string> dev_objects;
  std::set<unsigned> dev_seeds;
  for (const auto& s : dev) {
    dev_objects.insert(s.object);
    dev_seeds.insert(s.seed);
  }
  for (const auto& s : test) {
    EXPECT_EQ(dev_objects.count(s.object), 0u) << s.name;
    EXPECT_EQ(dev_seeds.count(s.seed), 0u) << s.name;
  }
}

TEST(BenchmarkSplit, TestCoversBothCamerasAndEveryFamily) {
  const auto test = benchmarkSplit("test");
  EXPECT_GE(test.size(), 8u);
  std::set<std::string> cameras, families;
  for (const auto& s : test) {
    cameras.insert(s.camera);
    families.insert(s.interaction.object.family);
    EXPECT_NE(s.name.find(s.camera), std::string::npos) << "the listing's name says the camera";
    EXPECT_GE(s.interaction.object.mass_kg, 0.05);
    EXPECT_LE(s.interaction.object.mass_kg, 0.8);
    EXPECT_GE(s.interaction.object.friction_mu, 0.3);
    EXPECT_LE(s.interaction.object.friction_mu, 1.0);
    EXPECT_NEAR(s.interaction.hand.hand_length_m, 0.18, 0.15 * 0.18 + 1e-9);
  }
  EXPECT_EQ(cameras, (std::set<std::string>{"third-person", "egocentric"}));
  EXPECT_EQ(families, (std::set<std::string>{"box", "cylinder", "sphere", "mug", "plate", "mesh"}));
  // The same split twice: the same draws.
  EXPECT_EQ(benchmarkListingJson(test), benchmarkListingJson(benchmarkSplit("test")));
}

TEST(BenchmarkSplit, AnUnknownSplitOrFilterIsRefused) {
  EXPECT_THROW(benchmarkSplit("train"), InputError);
  EXPECT_THROW(filterBenchmarkSplit(benchmarkSplit("dev"), "no-such-sequence"), InputError);
  EXPECT_EQ(filterBenchmarkSplit(benchmarkSplit("dev"), "egocentric").size(), 6u);
}

TEST(BenchmarkSplit, TheDeformSplitsHoldSoftObjectsApartFromTheRigidOnes) {
  std::set<std::string> objects, names;
  std::set<unsigned> seeds;
  for (const char* split : {"dev", "test"})
    for (const auto& s : benchmarkSplit(split)) {
      objects.insert(s.object);
      seeds.insert(s.seed);
      EXPECT_FALSE(s.deformation.active()) << s.name;
      EXPECT_FALSE(benchmarkListingJson({s}).at(0).contains("deformation")) << "the rigid splits' cache stamps stay";
    }
  std::set<std::string> kinds;
  for (const char* split : {"dev-deform", "test-deform"}) {
    const auto specs = benchmarkSplit(split);
    EXPECT_EQ(filterBenchmarkSplit(specs, "deform").size(), specs.size()) << "--filter deform keeps them all";
    for (const auto& s : specs) {
      EXPECT_TRUE(s.deformation.active()) << s.name;
      EXPECT_EQ(s.interaction.task, "pick-place") << "the field sets in as the object is lifted";
      EXPECT_EQ(objects.count(s.object), 0u) << s.name;
      EXPECT_TRUE(seeds.insert(s.seed).second) << s.name;
      EXPECT_TRUE(names.insert(s.name).second) << s.name;
      kinds.insert(objectDeformationKindName(s.deformation.kind));
      EXPECT_NE(s.name.find(objectDeformationKindName(s.deformation.kind)), std::string::npos);
      EXPECT_EQ(benchmarkListingJson({s}).at(0).at("deformation").at("kind"), objectDeformationKindName(s.deformation.kind));
    }
  }
  EXPECT_EQ(kinds, (std::set<std::string>{"bend", "dent"}));
  // dev-deform and test-deform share no object.
  std::set<std::string> dev;
  for (const auto& s : benchmarkSplit("dev-deform")) dev.insert(s.object);
  for (const auto& s : benchmarkSplit("test-deform")) EXPECT_EQ(dev.count(s.object), 0u) << s.name;
}

// The hand silhouette (pixels labelled hand) of meshes posed in the camera frame.
cv::Mat silhouette(const TriangleMesh& mesh) {
  const std::vector<MeshInstance> instances = {{&mesh, nullptr, Eigen::Isometry3d::Identity(), SceneLabel::kHand, {}}};
  MeshRenderOptions options;
  options.with_color = false;
  const MeshRenderedView view = renderMeshes(instances, sr300CameraRig().depth, Eigen::Isometry3d::Identity(), options);
  return view.labels == static_cast<uint8_t>(SceneLabel::kHand);
}

TEST(BenchmarkSplit, TheRenderedHandIsNotTheTrackersHand) {
  const HandModel tracker = HandModel::makeDefaultRightHand();
  const HandPose theta = tracker.restPose();
  // The rendered skin without its forearm (the tracker's sphere-mesh ends at the wrist).
  const auto overlap = [&](const HandModel& hand, double width_scale, const SkinnedHandOptions& options) {
    const SkinnedHand skin = buildSkinnedHand(hand, buildSimHandGeoms(hand, width_scale), options);
    const TriangleMesh posed = skin.posed(hand.pose(theta));
    TriangleMesh rendered;
    rendered.vertices = posed.vertices;
    for (const auto& f : posed.faces)
      if (skin.parts[f[0]] != SkinnedHand::Part::kForearm) rendered.faces.push_back(f);
    const cv::Mat a = silhouette(rendered), b = silhouette(tessellateHand(tracker, tracker.pose(theta)).mesh);
    return static_cast<double>(cv::countNonZero(a & b)) / cv::countNonZero(a | b);
  };
  // Even at the tracker's own size the geometry differs (a skinned mesh with flattened fingers and
  // a rounded palm), and more so at the sizes the split draws.
  EXPECT_LT(overlap(tracker, 1.0, SkinnedHandOptions()), 0.97);
  const BenchmarkSequenceSpec spec = benchmarkSplit("test").front();
  const SimHandSpec& hand = spec.interaction.hand;
  EXPECT_LT(overlap(HandModel::makeDefaultRightHand(hand.hand_length_m, hand.palm_width_m), hand.width_scale, spec.skin), 0.9);
}

TEST(BenchmarkSplit, AWrittenSequenceNamesItsSimulatorAndKeepsTheTrackersHand) {
  BenchmarkSequenceSpec spec = benchmarkSplit("dev").front();
  spec.interaction.frames = 30;
  std::random_device device;
  const auto folder = std::filesystem::temp_directory_path() / ("hoi_bench_seq_" + std::to_string(device()));
  writeBenchmarkSequence(spec, folder);
  const GroundTruth truth = readGroundTruth(folder / "ground_truth.json");
  EXPECT_EQ(truth.simulator.rfind("mujoco ", 0), 0u);
  EXPECT_EQ(truth.tip_point, "distal surface");
  EXPECT_EQ(truth.camera, spec.camera);
  EXPECT_EQ(truth.frames.size(), 30u);
  ASSERT_TRUE(truth.object_inertia_kg_m2.has_value());
  EXPECT_NEAR(truth.object_mass_kg, spec.interaction.object.mass_kg, 1e-6);
  const HandModel hand = HandModel::load(folder / truth.hand_model_file);
  EXPECT_DOUBLE_EQ(hand.handLengthM(), HandModel::makeDefaultRightHand().handLengthM());
  const HandModel true_hand = HandModel::load(folder / truth.true_hand_file);
  EXPECT_DOUBLE_EQ(true_hand.handLengthM(), spec.interaction.hand.hand_length_m);
  EXPECT_TRUE(std::filesystem::exists(folder / "depth" / "000029.png"));
  // The table and the wall fill the view: depth is missing only where the sensor loses it.
  const cv::Mat depth = cv::imread((folder / "depth" / "000000.png").string(), cv::IMREAD_UNCHANGED);
  ASSERT_FALSE(depth.empty());
  EXPECT_GT(cv::countNonZero(depth), 0.8 * depth.total());
  EXPECT_TRUE(std::filesystem::exists(folder / "object.ply"));
  std::filesystem::remove_all(folder);
}

}  // namespace
}  // namespace hoi
