// Runs the `hoi` executable as a user would and checks exit codes and messages.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <random>
#include <sstream>

#include "io/sequence_folder.h"
#include "hand/hand_model.h"
#include "pipeline/results_io.h"
#include "io/ground_truth.h"

namespace {
namespace fs = std::filesystem;

struct CliResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};

std::string slurp(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// A results file's frames without their timings (which differ from run to run).
nlohmann::json framesWithoutTimings(const fs::path& path) {
  nlohmann::json frames = nlohmann::json::parse(slurp(path))["frames"];
  for (auto& f : frames)
    for (auto it = f.begin(); it != f.end();)
      it = it.key().size() > 3 && it.key().substr(it.key().size() - 3) == "_ms" ? f.erase(it) : std::next(it);
  return frames;
}

class CliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::random_device device;
    dir_ = fs::temp_directory_path() / ("hoi_cli_" + std::to_string(device()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  CliResult run(const std::string& args) {
    const fs::path out = dir_ / "stdout.txt", err = dir_ / "stderr.txt";
    const std::string command =
        std::string(HOI_CLI_PATH) + " " + args + " >" + out.string() + " 2>" + err.string();
    const int status = std::system(command.c_str());
    CliResult result;
    result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    result.out = slurp(out);
    result.err = slurp(err);
    return result;
  }

  fs::path makeDemo(int frames = 3) {
    const fs::path seq = dir_ / "demo";
    const CliResult r = run("synth --scenario demo --frames " + std::to_string(frames) + " --out " + seq.string());
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return seq;
  }

  fs::path dir_;
};

TEST_F(CliTest, HelpListsTheCommands) {
  const CliResult r = run("--help");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("info"), std::string::npos);
  EXPECT_NE(r.out.find("synth"), std::string::npos);
  const CliResult sub = run("info --help");
  EXPECT_EQ(sub.exit_code, 0);
  EXPECT_NE(sub.out.find("SEQ"), std::string::npos);
}

TEST_F(CliTest, SynthThenInfo) {
  const fs::path seq = makeDemo(3);
  const CliResult r = run("info " + seq.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("frames         3 (all checked)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("320x240"), std::string::npos);
  EXPECT_NE(r.out.find("640x480"), std::string::npos);
  EXPECT_NE(r.out.find("fx 236.60"), std::string::npos);
  EXPECT_NE(r.out.find("depth, color"), std::string::npos);
}

TEST_F(CliTest, InfoReadsTheGroundTruthAndRefusesOneThatRunWouldRefuse) {
  const fs::path seq = dir_ / "mb";
  ASSERT_EQ(run("synth --scenario movebox --frames 3 --out " + seq.string()).exit_code, 0);
  CliResult r = run("info " + seq.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("ground truth   3 frames"), std::string::npos) << r.out;
  // A friction coefficient of -3 (as a mutated file had it) is named, exit 2.
  std::ifstream in(seq / "ground_truth.json");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const size_t mu = text.find("\"friction_mu\"");
  ASSERT_NE(mu, std::string::npos);
  const size_t colon = text.find(':', mu), end = text.find_first_of(",}", colon);
  text.replace(colon + 1, end - colon - 1, " -3");
  std::ofstream(seq / "ground_truth.json") << text;
  r = run("info " + seq.string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("ground_truth.json"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("friction_mu"), std::string::npos) << r.err;
}

TEST_F(CliTest, MissingFolderExitsTwoNamingIt) {
  const CliResult r = run("info " + (dir_ / "nowhere").string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find((dir_ / "nowhere").string()), std::string::npos) << r.err;
}

TEST_F(CliTest, MalformedSequenceJsonExitsTwo) {
  const fs::path seq = makeDemo(2);
  std::ofstream(seq / "sequence.json") << "{ not json";
  const CliResult r = run("info " + seq.string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("sequence.json"), std::string::npos) << r.err;
}

TEST_F(CliTest, MissingSequenceJsonExitsTwo) {
  const fs::path seq = makeDemo(2);
  fs::remove(seq / "sequence.json");
  const CliResult r = run("info " + seq.string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("sequence.json"), std::string::npos) << r.err;
}

TEST_F(CliTest, EightBitDepthExitsTwoNamingTheFrame) {
  const fs::path seq = makeDemo(3);
  cv::imwrite((seq / "depth" / "000002.png").string(), cv::Mat(240, 320, CV_8UC1, cv::Scalar(9)));
  const CliResult r = run("info " + seq.string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("000002.png"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("16-bit"), std::string::npos) << r.err;
}

TEST_F(CliTest, WrongSizeDepthExitsTwo) {
  const fs::path seq = makeDemo(2);
  cv::imwrite((seq / "depth" / "000001.png").string(), cv::Mat(480, 640, CV_16UC1, cv::Scalar(9)));
  const CliResult r = run("info " + seq.string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("000001.png"), std::string::npos) << r.err;
}

TEST_F(CliTest, MissingMiddleFrameExitsTwoNamingIt) {
  const fs::path seq = makeDemo(3);
  fs::remove(seq / "depth" / "000001.png");
  const CliResult r = run("info " + seq.string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("000001.png"), std::string::npos) << r.err;
}

TEST_F(CliTest, UnreadableFileExitsTwo) {
  const fs::path seq = makeDemo(2);
  std::ofstream(seq / "color" / "000001.png") << "garbage that is not a PNG";
  const CliResult r = run("info " + seq.string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("color/000001.png"), std::string::npos) << r.err;
}

TEST_F(CliTest, MissingOniExitsTwo) {
  const CliResult r = run("info " + (dir_ / "take1.oni").string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("take1.oni"), std::string::npos) << r.err;
}

TEST_F(CliTest, NoDeviceExitsTwo) {
  const CliResult r = run("info device");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("no OpenNI2 device connected"), std::string::npos) << r.err;
}

TEST_F(CliTest, UnknownScenarioAndBadOptionsExitTwo) {
  EXPECT_EQ(run("synth --scenario juggle --out " + (dir_ / "j").string()).exit_code, 2);
  EXPECT_EQ(run("synth --out " + (dir_ / "j").string() + " --frames -4").exit_code, 2);
  EXPECT_EQ(run("frobnicate").exit_code, 2);
}

TEST_F(CliTest, BenchmarkScenarioIsDeterministicUnderASeed) {
  ASSERT_EQ(run("synth --scenario movebox --frames 4 --seed 5 --out " + (dir_ / "a").string()).exit_code, 0);
  ASSERT_EQ(run("synth --scenario movebox --frames 4 --seed 5 --out " + (dir_ / "b").string()).exit_code, 0);
  ASSERT_EQ(run("synth --scenario movebox --frames 4 --seed 6 --out " + (dir_ / "c").string()).exit_code, 0);
  for (const char* file : {"depth/000003.png", "color/000003.png", "ground_truth.json"})
    EXPECT_EQ(slurp(dir_ / "a" / file), slurp(dir_ / "b" / file)) << file;
  EXPECT_NE(slurp(dir_ / "a" / "depth/000003.png"), slurp(dir_ / "c" / "depth/000003.png"));
  const CliResult info = run("info " + (dir_ / "a").string());
  EXPECT_EQ(info.exit_code, 0);
  EXPECT_NE(info.out.find("ground truth"), std::string::npos) << info.out;
  EXPECT_EQ(run("synth --scenario movebox --noise fog --out " + (dir_ / "d").string()).exit_code, 2);
}

// --frames plays the whole scenario over that many frames; --first keeps the scenario's pace and
// writes its beginning only.
TEST_F(CliTest, SynthFirstKeepsTheScenariosPace) {
  ASSERT_EQ(run("synth --scenario movebox --noise none --first 3 --out " + (dir_ / "first").string()).exit_code, 0);
  ASSERT_EQ(run("synth --scenario movebox --noise none --frames 3 --out " + (dir_ / "whole").string()).exit_code, 0);
  const auto wristTravel = [](const std::filesystem::path& folder) {
    const hoi::GroundTruth truth = hoi::readGroundTruth(folder / "ground_truth.json");
    EXPECT_EQ(truth.frames.size(), 3u);
    return (truth.frames.back().theta.head<3>() - truth.frames.front().theta.head<3>()).norm();
  };
  const double paced = wristTravel(dir_ / "first"), compressed = wristTravel(dir_ / "whole");
  EXPECT_LT(paced, 0.02);             // two frames of the approach at 30 fps
  EXPECT_GT(compressed, 3.0 * paced);  // the whole approach, grasp and lift in three frames
}

TEST_F(CliTest, MissingIjcv16FolderExitsTwo) {
  const CliResult r = run("synth --ijcv16 " + (dir_ / "noijcv").string() + " --sequence 20 --out " + (dir_ / "o").string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("noijcv"), std::string::npos) << r.err;
}

TEST_F(CliTest, SynthRefusesToOverwriteWithoutFlag) {
  const fs::path seq = makeDemo(2);
  const CliResult r = run("synth --scenario demo --frames 2 --out " + seq.string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--overwrite"), std::string::npos) << r.err;
}

TEST_F(CliTest, RunStartsAutomaticallyAndSavesItsSegmentation) {
  const std::string seq = (dir_ / "mb").string();
  ASSERT_EQ(run("synth --scenario movebox --frames 4 --out " + seq).exit_code, 0);
  const std::string out = (dir_ / "auto.json").string(), pictures = (dir_ / "segmentation").string();
  const CliResult r = run("run " + seq + " --mode bl --init auto --save-segmentation " + pictures + " --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("tracker: initialised from the automatic start on frame 0: a hand of"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("explained"), std::string::npos) << r.out;
  EXPECT_NE(slurp(out).find("\"hand_explained_ratio\""), std::string::npos);
  EXPECT_NE(slurp(out).find("\"recovered\""), std::string::npos);
  for (int k = 0; k < 4; ++k) {
    const cv::Mat picture = cv::imread((fs::path(pictures) / ("00000" + std::to_string(k) + ".png")).string());
    ASSERT_FALSE(picture.empty()) << "frame " << k;
    EXPECT_EQ(picture.channels(), 3);
  }
  EXPECT_EQ(run("run " + seq + " --init auto --init-pose x.json --out " + out).exit_code, 2);
  // A first frame without a hand (the depth blanked): exit 2, naming the frame.
  const cv::Mat blank(cv::imread(seq + "/depth/000000.png", cv::IMREAD_UNCHANGED).size(), CV_16UC1, cv::Scalar(0));
  ASSERT_TRUE(cv::imwrite(seq + "/depth/000000.png", blank));
  const CliResult none = run("run " + seq + " --init auto --out " + (dir_ / "none.json").string());
  EXPECT_EQ(none.exit_code, 2);
  EXPECT_NE(none.err.find("depth frame 0"), std::string::npos) << none.err;
  EXPECT_NE(none.err.find("shows no hand"), std::string::npos) << none.err;
  EXPECT_FALSE(fs::exists(dir_ / "none.json"));
}

// --init truth-each-frame (a diagnostic): hoi run says so and tracks; without a ground truth, or
// with a start pose as well, exit 2 naming what is missing.
TEST_F(CliTest, RunFromTheTruthEachFrameNeedsAGroundTruth) {
  const std::string seq = (dir_ / "mbt").string();
  ASSERT_EQ(run("synth --scenario movebox --frames 3 --out " + seq).exit_code, 0);
  const CliResult r = run("run " + seq + " --mode bl --init truth-each-frame --out " + (dir_ / "t.json").string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("every frame's hand starts from the ground truth of the frame before"), std::string::npos) << r.out;
  EXPECT_EQ(run("run " + seq + " --init truth-each-frame --init-pose x.json --out " + (dir_ / "u.json").string()).exit_code, 2);
  fs::remove(fs::path(seq) / "ground_truth.json");
  const CliResult none = run("run " + seq + " --mode bl --init truth-each-frame --out " + (dir_ / "v.json").string());
  EXPECT_EQ(none.exit_code, 2);
  EXPECT_NE(none.err.find("ground_truth.json"), std::string::npos) << none.err;
  EXPECT_FALSE(fs::exists(dir_ / "v.json"));
}

TEST_F(CliTest, CalibrateHandWritesAHandTheRunTracksWith) {
  const std::string seq = (dir_ / "mbc").string();
  ASSERT_EQ(run("synth --scenario movebox --frames 3 --out " + seq).exit_code, 0);
  const std::string hand = (dir_ / "calibrated-hand.json").string();
  const CliResult r = run("calibrate-hand " + seq + " --frames 0:2 --out " + hand);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("calibrate-hand: hand length"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("over 3 frames"), std::string::npos) << r.out;
  const hoi::HandModel calibrated = hoi::HandModel::load(hand);
  EXPECT_GT(calibrated.handLengthM(), 0.15);
  EXPECT_LT(calibrated.handLengthM(), 0.21);
  EXPECT_EQ(run("run " + seq + " --mode bl --hand " + hand + " --out " + (dir_ / "c.json").string()).exit_code, 0);
  // A range that does not start at the start pose's frame, and one that is no range: exit 2 naming it.
  const CliResult later = run("calibrate-hand " + seq + " --frames 1:2 --out " + (dir_ / "h2.json").string());
  EXPECT_EQ(later.exit_code, 2);
  EXPECT_NE(later.err.find("--init auto"), std::string::npos) << later.err;
  const CliResult bad = run("calibrate-hand " + seq + " --frames 2:1 --out " + (dir_ / "h3.json").string());
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("--frames 2:1"), std::string::npos) << bad.err;
  EXPECT_FALSE(fs::exists(dir_ / "h3.json"));
}

TEST_F(CliTest, LearnPosePriorWritesAPriorTheTrackerUses) {
  const std::string seq = (dir_ / "mbp").string();
  ASSERT_EQ(run("synth --scenario movebox --frames 4 --out " + seq).exit_code, 0);
  const std::string prior = (dir_ / "prior.json").string();
  const CliResult r = run("learn-pose-prior --truth " + seq + " --components 2 --out " + prior);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("learn-pose-prior: 4 poses, 2 components keep"), std::string::npos) << r.out;
  EXPECT_NE(slurp(prior).find("\"format\": \"hoi-hand-pose-prior/1\""), std::string::npos);
  // The run tracks with the shipped prior switched on, and with the one just learned.
  EXPECT_EQ(run("run " + seq + " --mode bl --frames 2 --set hand_icp.pose_prior_weight=1 --out " + (dir_ / "p.json").string()).exit_code, 0);
  const CliResult own = run("run " + seq + " --mode bl --frames 2 --pose-prior " + prior +
                            " --set hand_icp.pose_prior_weight=1 --out " + (dir_ / "q.json").string());
  EXPECT_EQ(own.exit_code, 0) << own.err;
  EXPECT_NE(own.out.find("tracker: finger-pose prior " + prior + " (4 poses of ground truth"), std::string::npos) << own.out;
  // A prior without its weight would not act: exit 2, naming the weight.
  const CliResult unweighted = run("run " + seq + " --mode bl --frames 2 --pose-prior " + prior + " --out " + (dir_ / "r.json").string());
  EXPECT_EQ(unweighted.exit_code, 2);
  EXPECT_NE(unweighted.err.find("hand_icp.pose_prior_weight"), std::string::npos) << unweighted.err;
  // Nothing to learn from, too few poses for the components: exit 2, saying so.
  const CliResult none = run("learn-pose-prior --out " + (dir_ / "p2.json").string());
  EXPECT_EQ(none.exit_code, 2);
  EXPECT_NE(none.err.find("--ijcv16"), std::string::npos) << none.err;
  const CliResult few = run("learn-pose-prior --truth " + seq + " --out " + (dir_ / "p3.json").string());
  EXPECT_EQ(few.exit_code, 2);
  EXPECT_NE(few.err.find("fewer than components + 1"), std::string::npos) << few.err;
  EXPECT_FALSE(fs::exists(dir_ / "p3.json"));
}

// A recording without a hand model: hoi run fits the default hand's size to its first frames, says
// so, and writes the hand it tracked with into the results; --set calibrate.automatic=false and
// a sequence with its own hand.json keep the hand as it is.
TEST_F(CliTest, RunCalibratesTheDefaultHandAndRecordsIt) {
  const std::string seq = (dir_ / "nohand").string();
  ASSERT_EQ(run("synth --scenario movebox --frames 12 --out " + seq).exit_code, 0);
  const CliResult own = run("run " + seq + " --mode bl --frames 2 --out " + (dir_ / "own.json").string());
  ASSERT_EQ(own.exit_code, 0) << own.err;
  EXPECT_EQ(own.out.find("calibrated"), std::string::npos) << "the sequence brings its own hand: " << own.out;
  fs::remove(fs::path(seq) / "hand.json");
  nlohmann::json truth = nlohmann::json::parse(slurp(fs::path(seq) / "ground_truth.json"));
  truth["hand_model"] = "";
  std::ofstream(fs::path(seq) / "ground_truth.json") << truth.dump();
  const std::string out = (dir_ / "cal.json").string();
  const CliResult r = run("run " + seq + " --mode bl --set calibrate.frames=3 --set calibrate.steps=1 --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("tracker: the default hand calibrated on 3 frames: hand length"), std::string::npos) << r.out;
  const hoi::LoadedResults results = hoi::readLoadedResults(out);
  ASSERT_TRUE(results.hand_model.has_value());
  const CliResult off = run("run " + seq + " --mode bl --frames 2 --set calibrate.automatic=false --out " +
                            (dir_ / "off.json").string());
  ASSERT_EQ(off.exit_code, 0) << off.err;
  EXPECT_EQ(off.out.find("calibrated"), std::string::npos) << off.out;
  EXPECT_NEAR(hoi::readLoadedResults((dir_ / "off.json").string()).hand_model->handLengthM(),
              hoi::HandModel::makeDefaultRightHand().handLengthM(), 1e-12);
}

TEST_F(CliTest, RunUsesTheDepthTrackerByDefault) {
  const std::string seq = (dir_ / "mb").string();
  ASSERT_EQ(run("synth --scenario movebox --frames 6 --out " + seq).exit_code, 0);
  const std::string out = (dir_ / "tracked.json").string(), model = (dir_ / "fused.ply").string();
  const CliResult r = run("run " + seq + " --mode full --out " + out + " --save-model " + model);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("tracker: initialised from the ground truth of frame 0"), std::string::npos) << r.out;
  // The box is seen from the front only: most of its fused surface is a guess, and the run says so.
  EXPECT_NE(r.out.find("of the fused object's surface was never seen (its back is a guess"), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("--object-model"), std::string::npos) << r.out;
  EXPECT_NE(slurp(out).find("\"kinematics\": \"tracker\""), std::string::npos);
  EXPECT_TRUE(fs::exists(model));
  EXPECT_NE(slurp(out).find("\"object_model\": \"fused.ply\""), std::string::npos);
  // Without --save-model the fused model goes beside the results.
  ASSERT_EQ(run("run " + seq + " --mode bl --frames 3 --out " + (dir_ / "b.json").string()).exit_code, 0);
  EXPECT_TRUE(fs::exists(dir_ / "b.object.ply"));
  EXPECT_NE(slurp(dir_ / "b.json").find("\"object_model_distance\": \"nearest_vertex\""), std::string::npos);
  // A pose file that is not one: exit 2, naming the file.
  const std::string bad = (dir_ / "pose.json").string();
  { std::ofstream(bad) << R"({"format": "hoi-pose/1", "theta": [0]})"; }
  const CliResult refused = run("run " + seq + " --init-pose " + bad + " --out " + (dir_ / "x.json").string());
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_NE(refused.err.find("pose.json"), std::string::npos) << refused.err;
  EXPECT_FALSE(fs::exists(dir_ / "x.json"));
  // A known object model instead of fusion; a missing one, or one for perturbed-gt, is refused.
  const CliResult known = run("run " + seq + " --mode full --frames 4 --object-model " + seq + "/object.ply --out " +
                              (dir_ / "k.json").string());
  ASSERT_EQ(known.exit_code, 0) << known.err;
  EXPECT_NE(known.out.find("known object model"), std::string::npos) << known.out;
  EXPECT_NE(slurp(dir_ / "k.json").find("\"object_model\": \"k.object.ply\""), std::string::npos);
  // The box's mesh is closed: the run queried it exactly, and says so for the re-solve.
  EXPECT_NE(slurp(dir_ / "k.json").find("\"object_model_distance\": \"exact\""), std::string::npos);
  const CliResult missing = run("run " + seq + " --object-model " + (dir_ / "nothing.ply").string() + " --out " +
                                (dir_ / "y.json").string());
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("nothing.ply"), std::string::npos) << missing.err;
  EXPECT_FALSE(fs::exists(dir_ / "y.json"));
  const CliResult not_for_gt = run("run " + seq + " --kinematics perturbed-gt --object-model " + seq + "/object.ply --out " +
                                   (dir_ / "z.json").string());
  EXPECT_EQ(not_for_gt.exit_code, 2);
  EXPECT_NE(not_for_gt.err.find("--object-model"), std::string::npos) << not_for_gt.err;
}

// object.nonrigid from the CLI: each frame's deformation graph in the results, and the canonical
// surface it warps beside the deformed model, named in the results (what the workbench draws).
TEST_F(CliTest, RunNonRigidWritesEachFramesDeformationAndTheCanonicalSurface) {
  const std::string seq = (dir_ / "mb").string();
  ASSERT_EQ(run("synth --scenario movebox --frames 8 --out " + seq).exit_code, 0);
  const std::string out = (dir_ / "n.json").string();
  const CliResult r = run("run " + seq + " --mode bl --set object.nonrigid=true --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("the object's deformation graph moved its nodes"), std::string::npos) << r.out;
  const nlohmann::json results = nlohmann::json::parse(slurp(out));
  ASSERT_EQ(results.value("object_canonical_model", std::string()), "n.object.canonical.ply");
  EXPECT_TRUE(fs::exists(dir_ / "n.object.canonical.ply"));
  EXPECT_TRUE(fs::exists(dir_ / "n.object.ply"));
  int deformed = 0;
  for (const auto& frame : results["frames"])
    if (frame.contains("object_deformation")) {
      ++deformed;
      EXPECT_EQ(frame["object_deformation"]["positions_um"].size(), frame["object_deformation"]["translations_um"].size());
      EXPECT_GT(frame["object_deformation"]["positions_um"].size(), 10u);
    }
  EXPECT_GT(deformed, 4) << "every frame after the graph was grown carries it";
  // A rigid run has neither.
  ASSERT_EQ(run("run " + seq + " --mode bl --frames 3 --out " + (dir_ / "r.json").string()).exit_code, 0);
  const nlohmann::json rigid = nlohmann::json::parse(slurp(dir_ / "r.json"));
  EXPECT_FALSE(rigid.contains("object_canonical_model"));
  EXPECT_FALSE(rigid["frames"][2].contains("object_deformation"));
  EXPECT_FALSE(fs::exists(dir_ / "r.object.canonical.ply"));
}

// A run stopped by a bad frame keeps its checkpoint; with the frame repaired, --resume finishes
// it with the frames an uninterrupted run gives, and removes the checkpoint. A resume with other
// parameters, or with nothing to resume, is refused by name.
TEST_F(CliTest, RunResumesAfterAFailedFrameWithTheUninterruptedResults) {
  const std::string seq = (dir_ / "mb").string();
  ASSERT_EQ(run("synth --scenario movebox --frames 40 --first 12 --out " + seq).exit_code, 0);
  const std::string whole = (dir_ / "whole.json").string(), out = (dir_ / "r.json").string();
  ASSERT_EQ(run("run " + seq + " --out " + whole).exit_code, 0);
  EXPECT_FALSE(fs::exists(whole + ".checkpoint"));
  const fs::path frame = fs::path(seq) / "depth" / "000009.png";
  const std::string good = slurp(frame);
  { std::ofstream(frame, std::ios::binary) << "not a PNG"; }
  const CliResult failed = run("run " + seq + " --out " + out + " --checkpoint-every 4");
  EXPECT_EQ(failed.exit_code, 2);
  EXPECT_NE(failed.err.find("000009.png"), std::string::npos) << failed.err;
  EXPECT_NE(failed.err.find("r.json.checkpoint; --resume continues"), std::string::npos) << failed.err;
  ASSERT_TRUE(fs::exists(out + ".checkpoint"));
  { std::ofstream(frame, std::ios::binary) << good; }

  const CliResult other = run("run " + seq + " --out " + out + " --resume --set slide.alpha=0.5");
  EXPECT_EQ(other.exit_code, 2);
  EXPECT_NE(other.err.find("was written by a run with another parameters"), std::string::npos) << other.err;
  const CliResult restarted = run("run " + seq + " --out " + out + " --resume --init truth-each-frame");
  EXPECT_EQ(restarted.exit_code, 2);
  EXPECT_NE(restarted.err.find("was written by a run with another hand_restarts"), std::string::npos) << restarted.err;
  const CliResult resumed = run("run " + seq + " --out " + out + " --resume");
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_NE(resumed.out.find("resume: 8 frames from"), std::string::npos) << resumed.out;
  EXPECT_FALSE(fs::exists(out + ".checkpoint"));
  EXPECT_FALSE(fs::exists(out + ".journal"));
  ASSERT_EQ(framesWithoutTimings(out).size(), 12u);
  EXPECT_EQ(framesWithoutTimings(out), framesWithoutTimings(whole));
  const CliResult nothing = run("run " + seq + " --out " + out + " --resume");
  EXPECT_EQ(nothing.exit_code, 2);
  EXPECT_NE(nothing.err.find("there is no interrupted run to resume"), std::string::npos) << nothing.err;
}

// SIGTERM (as Ctrl-C) stops the run after its current frame with exit 130 and a checkpoint there;
// --resume finishes it with the frames of the uninterrupted run.
TEST_F(CliTest, RunStoppedBySigtermResumesWithTheUninterruptedResults) {
  const std::string seq = (dir_ / "mb").string();
  ASSERT_EQ(run("synth --scenario movebox --frames 40 --first 16 --noise none --out " + seq).exit_code, 0);
  const std::string whole = (dir_ / "whole.json").string(), out = (dir_ / "r.json").string();
  ASSERT_EQ(run("run " + seq + " --mode full --out " + whole).exit_code, 0);
  const std::string script = "( " + std::string(HOI_CLI_PATH) + " run " + seq + " --mode full --out " + out +
                             " --checkpoint-every 2 >" + (dir_ / "term.out").string() + " 2>&1 & pid=$!; for i in $(seq 1000); do [ -f " +
                             out + ".checkpoint ] && break; sleep 0.02; done; kill -TERM $pid; wait $pid; echo $? >" +
                             (dir_ / "term.rc").string() + " )";
  ASSERT_EQ(std::system(script.c_str()), 0);
  EXPECT_EQ(slurp(dir_ / "term.rc"), "130\n") << slurp(dir_ / "term.out");
  EXPECT_NE(slurp(dir_ / "term.out").find("the same command with --resume continues from frame"), std::string::npos)
      << slurp(dir_ / "term.out");
  ASSERT_TRUE(fs::exists(out + ".checkpoint"));
  const CliResult resumed = run("run " + seq + " --mode full --out " + out + " --resume");
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  ASSERT_EQ(framesWithoutTimings(out).size(), 16u);
  EXPECT_EQ(framesWithoutTimings(out), framesWithoutTimings(whole));
}

// hoi convert: a folder to .oni through the virtual OpenNI2 device and back keeps every depth byte,
// the colour and the cameras; hoi info reads the recording and the device; bad arguments exit 2.
TEST_F(CliTest, ConvertRoundTripsAFolderThroughOni) {
  const fs::path seq = dir_ / "mb", oni = dir_ / "mb.oni", back = dir_ / "back";
  ASSERT_EQ(run("synth --scenario movebox --frames 40 --first 5 --out " + seq.string()).exit_code, 0);
  const CliResult recorded = run("convert " + seq.string() + " " + oni.string());
  ASSERT_EQ(recorded.exit_code, 0) << recorded.err;
  EXPECT_NE(recorded.out.find("recorded 5 frames"), std::string::npos) << recorded.out;
  const CliResult info = run("info " + oni.string());
  ASSERT_EQ(info.exit_code, 0) << info.err;
  EXPECT_NE(info.out.find("frames         5 (all checked)"), std::string::npos) << info.out;
  EXPECT_NE(info.out.find("cx 158.30"), std::string::npos) << info.out;  // the folder's, not a centred guess
  EXPECT_NE(info.out.find("depth scale    0.000125"), std::string::npos) << info.out;
  const CliResult device = run("info device:hoi-sequence://" + seq.string());
  ASSERT_EQ(device.exit_code, 0) << device.err;
  EXPECT_NE(device.out.find("frames         live stream"), std::string::npos) << device.out;
  EXPECT_NE(device.out.find("name           movebox"), std::string::npos) << device.out;
  ASSERT_EQ(run("convert " + oni.string() + " " + back.string()).exit_code, 0);
  for (int i = 0; i < 5; ++i) {
    char name[16];
    std::snprintf(name, sizeof(name), "%06d.png", i);
    const cv::Mat a = cv::imread((seq / "depth" / name).string(), cv::IMREAD_UNCHANGED);
    const cv::Mat b = cv::imread((back / "depth" / name).string(), cv::IMREAD_UNCHANGED);
    ASSERT_FALSE(a.empty());
    ASSERT_EQ(a.size(), b.size());
    EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0) << "depth " << name;
    const cv::Mat ca = cv::imread((seq / "color" / name).string()), cb = cv::imread((back / "color" / name).string());
    EXPECT_EQ(cv::norm(ca, cb, cv::NORM_INF), 0.0) << "colour " << name;
  }
  EXPECT_EQ(nlohmann::json::parse(slurp(seq / "sequence.json")), nlohmann::json::parse(slurp(back / "sequence.json")));
  const CliResult again = run("convert " + seq.string() + " " + oni.string());
  EXPECT_EQ(again.exit_code, 2);
  EXPECT_NE(again.err.find("--overwrite"), std::string::npos) << again.err;
  const CliResult not_oni = run("convert " + seq.string() + " " + (dir_ / "x.txt").string());
  EXPECT_EQ(not_oni.exit_code, 2);
  EXPECT_NE(not_oni.err.find("x.txt"), std::string::npos) << not_oni.err;
  EXPECT_EQ(run("convert " + (dir_ / "missing.oni").string() + " " + (dir_ / "out").string()).exit_code, 2);
}

TEST_F(CliTest, RunEvalAndLabelsEndToEnd) {
  const std::string seq = (dir_ / "mb").string();
  ASSERT_EQ(run("synth --scenario movebox --frames 12 --out " + seq).exit_code, 0);
  for (const char* mode : {"bl", "full"}) {
    const CliResult r = run("run " + seq + " --kinematics perturbed-gt --mode " + mode + " --out " +
                            (dir_ / (std::string(mode) + ".json")).string());
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  const std::string results = (dir_ / "bl.json").string() + " " + (dir_ / "full.json").string();
  const std::string labels = (dir_ / "labels.json").string();
  ASSERT_EQ(run("labels from-ground-truth --sequence " + seq + " --out " + labels).exit_code, 0);
  const CliResult valid = run("labels validate " + labels + " --sequence " + seq);
  ASSERT_EQ(valid.exit_code, 0) << valid.err;
  EXPECT_NE(valid.out.find("12 frames, 60 fingertips"), std::string::npos) << valid.out;

  // The same numbers against the ground truth and against labels converted from it.
  const CliResult gt =
      run("eval --sequence " + seq + " --results " + results + " --json " + (dir_ / "gt.json").string() + " --breakdown");
  ASSERT_EQ(gt.exit_code, 0) << gt.err;
  // Where the error lies: a row per bucket, both modes; the JSON has the same buckets.
  EXPECT_NE(gt.out.find("where the pixel error lies"), std::string::npos) << gt.out;
  EXPECT_NE(gt.out.find("before the hold / "), std::string::npos) << gt.out;
  EXPECT_NE(slurp(dir_ / "gt.json").find("\"px_error_breakdown\""), std::string::npos);
  // The physical accuracy: a row per mode and the ground truth's own; the same fields in the JSON.
  EXPECT_NE(gt.out.find("physical accuracy against the ground truth"), std::string::npos) << gt.out;
  EXPECT_NE(gt.out.find("ground truth "), std::string::npos) << gt.out;
  for (const char* key : {"\"object_translation_error_mm\"", "\"median_residual_force_n\"", "\"mean_penetration_mm\"",
                          "\"mean_loaded_slide_mm\"", "\"ground_truth\""})
    EXPECT_NE(slurp(dir_ / "gt.json").find(key), std::string::npos) << key;
  const CliResult lab = run("eval --sequence " + seq + " --results " + results + " --labels " + labels + " --json " +
                            (dir_ / "lab.json").string() + " --plots " + (dir_ / "plots").string());
  ASSERT_EQ(lab.exit_code, 0) << lab.err;
  const std::string gt_json = slurp(dir_ / "gt.json"), lab_json = slurp(dir_ / "lab.json");
  for (const char* mode : {"\"bl\"", "\"full\""}) {
    const auto field = [&](const std::string& json, const std::string& key) {
      const size_t at = json.find(key, json.find(mode));
      return json.substr(at, json.find_first_of(",\n", at) - at);
    };
    EXPECT_EQ(field(gt_json, "\"mean_px_error\""), field(lab_json, "\"mean_px_error\""));
    EXPECT_EQ(field(gt_json, "\"implausible_ratio\""), field(lab_json, "\"implausible_ratio\""));
    EXPECT_EQ(field(gt_json, "\"pck_auc\""), field(lab_json, "\"pck_auc\""));
  }
  for (const char* file : {"pck.png", "pck.svg", "pck.csv", "per_frame_error.png", "per_frame_error.svg", "per_frame_error.csv"})
    EXPECT_TRUE(fs::exists(dir_ / "plots" / file)) << file;

  // COCO round trip through the command line.
  const std::string coco = (dir_ / "coco.json").string(), back = (dir_ / "back.json").string();
  ASSERT_EQ(run("labels to-coco " + labels + " " + coco + " --sequence " + seq).exit_code, 0);
  ASSERT_EQ(run("labels from-coco " + coco + " --sequence " + seq + " --out " + back).exit_code, 0);
  EXPECT_EQ(slurp(labels), slurp(back));
  const CliResult again = run("labels from-coco " + coco + " --sequence " + seq + " --out " + back);
  EXPECT_EQ(again.exit_code, 2);
  EXPECT_NE(again.err.find("--overwrite"), std::string::npos) << again.err;
}

TEST_F(CliTest, BadLabelFilesExitTwoAndOverwriteNothing) {
  const std::string seq = (dir_ / "mb").string();
  ASSERT_EQ(run("synth --scenario movebox --frames 3 --out " + seq).exit_code, 0);
  const fs::path labels = dir_ / "labels.json";
  ASSERT_EQ(run("labels from-ground-truth --sequence " + seq + " --out " + labels.string()).exit_code, 0);
  std::string text = slurp(labels);
  const fs::path other = dir_ / "other.json";
  std::ofstream(other) << std::string(text).replace(text.find("\"movebox\""), 9, "\"handtoy\"");
  const CliResult r = run("labels validate " + other.string() + " --sequence " + seq);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("belong to sequence \"handtoy\""), std::string::npos) << r.err;
  const fs::path truncated = dir_ / "truncated.json";
  std::ofstream(truncated) << text.substr(0, text.size() / 2);
  const fs::path coco = dir_ / "coco.json";
  std::ofstream(coco) << "keep";
  const CliResult t = run("labels to-coco " + truncated.string() + " " + coco.string() + " --overwrite");
  EXPECT_EQ(t.exit_code, 2);
  EXPECT_NE(t.err.find("truncated.json"), std::string::npos) << t.err;
  EXPECT_EQ(slurp(coco), "keep");
}

TEST_F(CliTest, BenchListsTheSplitAndRefusesAnUnknownOne) {
  const CliResult list = run("bench --split test --list");
  ASSERT_EQ(list.exit_code, 0) << list.err;
  const auto json = nlohmann::json::parse(list.out);
  ASSERT_GE(json.size(), 8u);
  for (const auto& s : json) {
    EXPECT_EQ(s.at("name").get<std::string>().rfind("test-", 0), 0u);
    EXPECT_TRUE(s.contains("object") && s.contains("camera") && s.contains("seed") && s.contains("frames"));
  }
  const CliResult bad = run("bench --split train --out " + (dir_ / "b").string());
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("--split train"), std::string::npos) << bad.err;
  const CliResult filter = run("bench --split dev --filter nothing-like-this --list");
  EXPECT_EQ(filter.exit_code, 2);
  EXPECT_NE(filter.err.find("--filter"), std::string::npos) << filter.err;
}

TEST_F(CliTest, BenchGeneratesOnceRunsTheModesAndWritesTheReport) {
  const fs::path cache = dir_ / "cache", out = dir_ / "bench";
  const std::string args = "bench --split dev --filter dev-01- --kinematics perturbed-gt --modes bl,full --frames 15 --cache " +
                           cache.string() + " --out " + out.string();
  const CliResult first = run(args);
  ASSERT_EQ(first.exit_code, 0) << first.err;
  EXPECT_NE(first.err.find("generating dev-01"), std::string::npos) << first.err;
  EXPECT_NE(first.out.find("full against bl"), std::string::npos) << first.out;
  const auto report = nlohmann::json::parse(slurp(out / "report.json"));
  EXPECT_EQ(report.at("split"), "dev");
  EXPECT_EQ(report.at("simulator").get<std::string>().rfind("mujoco", 0), 0u);
  ASSERT_EQ(report.at("sequences").size(), 1u);
  const auto& sequence = report["sequences"][0];
  for (const char* key : {"name", "path", "object", "camera", "frames", "seed"}) EXPECT_TRUE(sequence.contains(key)) << key;
  for (const char* mode : {"bl", "full"})
    for (const char* key : {"tip_px", "tip_px_visible", "tip_px_hidden", "tip_mm", "tip_mm_visible", "tip_mm_hidden",
                            "pck_auc", "implausible_paper", "implausible_true", "penetration_true_mm", "intersection_cm3",
                            "sim_displacement_mm", "contact_f1", "force_error_n", "replay_drift_mm"}) {
      EXPECT_TRUE(report["modes"][mode].contains(key)) << mode << " " << key;
      EXPECT_TRUE(sequence["modes"][mode].contains(key)) << mode << " " << key;
    }
  EXPECT_TRUE(report["modes"]["bl"]["tip_px"].is_number());
  EXPECT_TRUE(fs::exists(out / "report.md"));
  EXPECT_TRUE(fs::exists(out / "plots" / "pck.png"));
  EXPECT_TRUE(fs::exists(out / "runs" / sequence["name"].get<std::string>() / "full.json"));
  // The second run finds the split generated.
  const CliResult second = run(args);
  ASSERT_EQ(second.exit_code, 0) << second.err;
  EXPECT_EQ(second.err.find("generating"), std::string::npos) << second.err;
}

}  // namespace
