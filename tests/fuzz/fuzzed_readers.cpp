#include "fuzz/fuzzed_readers.h"

#include <unistd.h>

#include <fstream>
#include <functional>
#include <map>
#include <stdexcept>

#include "base/error.h"
#include "core/test_support.h"
#include "base/json_io.h"
#include "eval/coco_keypoints.h"
#include "eval/fingertip_labels.h"
#include "geometry/triangle_mesh.h"
#include "hand/hand_model.h"
#include "io/ground_truth.h"
#include "io/sequence_folder.h"
#include "pipeline/parameter_registry.h"
#include "pipeline/pipeline_options.h"
#include "object/deformation_graph.h"
#include "pipeline/results_io.h"
#include "pipeline/run_checkpoint.h"
#include "pipeline/tracking_pipeline.h"
#include "pipeline/sequence_run.h"
#include "synth/ijcv16_import.h"
#include "tracking/hand_pose_prior.h"

namespace hoi::fuzz {
namespace {

namespace fs = std::filesystem;

// The tests' small sequence, one frame long (32x24 depth, 64x48 colour): the fuzzed file replaces
// one of its files.
const SequenceInfo& smallSequence() {
  static const SequenceInfo info = [] {
    SequenceInfo i = test::smallSequenceInfo(true);
    i.frame_count = 1;
    return i;
  }();
  return info;
}

struct Scratch {
  fs::path folder = fs::temp_directory_path() / ("hoi-fuzz-" + std::to_string(::getpid()));
  Scratch() { fs::create_directories(folder); }
  ~Scratch() {
    std::error_code ec;
    fs::remove_all(folder, ec);
  }
  void writeSequence() const { test::writeSmallSequence(folder, 1, true); }
};

const Scratch& scratch() {
  static const Scratch s;
  return s;
}

fs::path write(const fs::path& path, const std::uint8_t* data, std::size_t size) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return path;
}

// A checkpoint of `hoi run` as --resume reads it: the file, then its state restored into a
// tracking pipeline (a TSDF of 16^3 voxels and a truncation of 3 cm, as the seed was written with
// (hoi run --set tsdf.resolution=16 --set tsdf.truncation_m=0.03), to keep inputs fast).
void readCheckpoint(const fs::path& path) {
  const CheckpointFile file = readCheckpointFile(path);
  static const HandModel hand = HandModel::makeDefaultRightHand();
  PipelineOptions options;
  options.tracker.tsdf.resolution = 16;
  options.tracker.tsdf.truncation_m = 0.03;
  TrackingPipeline pipeline(hand, smallSequence().cameras, smallSequence().fps, options, RefinementMode::kFull,
                            HandPose::Zero(), Eigen::Isometry3d::Identity());
  pipeline.restoreState(file.state, path.string());
}

// A tiny recorded model in the ijcv16 layout (a tetrahedron skinned to two bones over two frames):
// the fuzzed file replaces one of its three.
void writeTinySkinnedModel(const fs::path& folder) {
  std::ofstream(folder / "m.OFF") << "OFF\n4 4 0\n0 0 0\n10 0 0\n0 10 0\n0 0 10\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
  std::ofstream(folder / "m.MOTION") << "Bone0\n1 0 0 0 1 0 0 0 1 0 0 0\n1 0 0 0 1 0 0 0 1 0 0 0\n"
                                        "Bone1\n1 0 0 0 1 0 0 0 1 0 0 0\n1 0 0 0 1 0 0 0 1 10 0 0\n";
  std::ofstream(folder / "m.SKIN") << "2\nBone0 Bone1\n1 0\n0.5 0.5\n0 1\n0.25 0.75\n";
}

void readSkinnedModelWith(const std::string& extension, const std::uint8_t* data, std::size_t size) {
  writeTinySkinnedModel(scratch().folder);
  write(scratch().folder / ("m." + extension), data, size);
  loadSkinnedModel(scratch().folder, "m");
}

void readSequenceFrame(const fs::path& folder) {
  SequenceFolderSource source(folder);
  source.read(0);
}

using Reader = std::function<void(const std::uint8_t*, std::size_t)>;

const std::map<std::string, Reader>& readers() {
  static const std::map<std::string, Reader> table = {
      {"sequence_json",
       [](const std::uint8_t* d, std::size_t n) {
         scratch().writeSequence();
         write(scratch().folder / "sequence.json", d, n);
         readSequenceFrame(scratch().folder);
       }},
      {"depth_png",
       [](const std::uint8_t* d, std::size_t n) {
         scratch().writeSequence();
         write(scratch().folder / "depth" / "000000.png", d, n);
         readSequenceFrame(scratch().folder);
       }},
      {"color_image",
       [](const std::uint8_t* d, std::size_t n) {
         scratch().writeSequence();
         write(scratch().folder / "color" / "000000.png", d, n);
         readSequenceFrame(scratch().folder);
       }},
      {"ground_truth_json",
       [](const std::uint8_t* d, std::size_t n) { readGroundTruth(write(scratch().folder / "ground_truth.json", d, n)); }},
      {"results_json",
       [](const std::uint8_t* d, std::size_t n) {
         const fs::path path = write(scratch().folder / "results.json", d, n);
         readResults(path);
         // Each frame's deformation graph, built as the workbench builds it to draw the frame.
         for (const FrameResult& frame : readLoadedResults(path).frames)
           if (frame.object_deformation) DeformationGraph graph(*frame.object_deformation, "frame");
       }},
      {"labels_json",
       [](const std::uint8_t* d, std::size_t n) {
         const fs::path path = write(scratch().folder / "fingertip_labels.json", d, n);
         requireLabelsMatchSequence(readLabels(path), smallSequence(), path.string());
       }},
      {"coco_json",
       [](const std::uint8_t* d, std::size_t n) {
         const fs::path path = write(scratch().folder / "coco.json", d, n);
         labelsFromCoco(readJsonFile(path), path.string(), smallSequence());
       }},
      {"hand_json", [](const std::uint8_t* d, std::size_t n) { HandModel::load(write(scratch().folder / "hand.json", d, n)); }},
      {"pose_json", [](const std::uint8_t* d, std::size_t n) { readTrackerPose(write(scratch().folder / "pose.json", d, n)); }},
      {"parameters_json",
       [](const std::uint8_t* d, std::size_t n) {
         const fs::path path = write(scratch().folder / "parameters.json", d, n);
         PipelineOptions options;
         ParameterRegistry registry = makeParameterRegistry(options);
         registry.applyJson(readJsonFile(path), path.string());
       }},
      {"pose_prior_json",
       [](const std::uint8_t* d, std::size_t n) { HandPosePrior::load(write(scratch().folder / "prior.json", d, n)); }},
      {"checkpoint",
       [](const std::uint8_t* d, std::size_t n) { readCheckpoint(write(scratch().folder / "r.json.checkpoint", d, n)); }},
      {"ijcv16_off", [](const std::uint8_t* d, std::size_t n) { readSkinnedModelWith("OFF", d, n); }},
      {"ijcv16_motion", [](const std::uint8_t* d, std::size_t n) { readSkinnedModelWith("MOTION", d, n); }},
      {"ijcv16_skin", [](const std::uint8_t* d, std::size_t n) { readSkinnedModelWith("SKIN", d, n); }},
      {"mesh_ply", [](const std::uint8_t* d, std::size_t n) { loadTriangleMesh(write(scratch().folder / "mesh.ply", d, n)); }},
      {"mesh_obj", [](const std::uint8_t* d, std::size_t n) { loadTriangleMesh(write(scratch().folder / "mesh.obj", d, n)); }},
  };
  return table;
}

}  // namespace

const std::vector<std::string>& fuzzedReaders() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> out;
    for (const auto& [name, reader] : readers()) out.push_back(name);
    return out;
  }();
  return names;
}

void readAs(const std::string& reader, const std::uint8_t* data, std::size_t size) {
  const auto it = readers().find(reader);
  if (it == readers().end()) throw std::invalid_argument("unknown reader " + reader);
  it->second(data, size);
}

}  // namespace hoi::fuzz
