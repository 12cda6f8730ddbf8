#pragma once
// The independent benchmark's splits (docs/benchmarks.md): sequences simulated by MuJoCo
// (sim/interaction_simulation), rendered with a skinned mesh on the simulated hand's chain
// (sim/skinned_hand; neither the tracker's sphere-mesh nor the simulator's capsules) under SR300-like artefacts, from a third-person or an egocentric camera. `dev` is for choosing
// parameters, `test` for reporting: the two share no object and no seed. `dev-deform` and
// `test-deform` hold soft objects whose rendered surface deforms by a known field
// (sim/object_deformation.h), apart from the rigid splits so that their figures stay comparable.
#include <filesystem>
#include <functional>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

#include "sim/interaction_simulation.h"
#include "sim/object_deformation.h"
#include "sim/skinned_hand.h"

namespace hoi {

struct BenchmarkSequenceSpec {
  std::string name;    // e.g. "test-03-mug-b-egocentric"
  std::string split;   // "dev", "test", "dev-deform" or "test-deform"
  std::string object;  // the object's id, e.g. "mug-b" (an id belongs to one split)
  std::string camera;  // "third-person" or "egocentric"
  int depth_width = 320, depth_height = 240;  // 320x240 or 640x480; colour is 640x480
  bool clutter = false;     // static objects on the table around the task
  bool other_hand = false;  // a second (left) hand resting in view
  unsigned seed = 1;        // the draws of this sequence and its sensor noise
  InteractionSpec interaction;
  SkinnedHandOptions skin;  // the rendered hand's shape, drawn per sequence
  ObjectDeformationSpec deformation;  // the deform splits' soft objects; none elsewhere
};

const std::vector<std::string>& benchmarkSplitNames();  // dev, test, dev-deform, test-deform
// The split's sequences, drawn from fixed seeds. Throws InputError for an unknown split.
std::vector<BenchmarkSequenceSpec> benchmarkSplit(const std::string& split);
// Keeps the sequences whose name contains `filter` (empty: all). Throws InputError naming the
// filter when it keeps none.
std::vector<BenchmarkSequenceSpec> filterBenchmarkSplit(const std::vector<BenchmarkSequenceSpec>& split,
                                                        const std::string& filter);
// `hoi bench --list`: name, object, family, camera, depth size, task, seed, frames of each.
nlohmann::json benchmarkListingJson(const std::vector<BenchmarkSequenceSpec>& split);
// Changes whenever the generator would write other frames for the same spec (the cache key).
std::string benchmarkGeneratorVersion();

// The mesh family's objects are PLY files: writes it into `folder` and points the spec at it (a
// no-op for the other families). writeBenchmarkSequence does it itself; the evaluation, which
// simulates the sequence again, calls it with the sequence's folder.
void prepareBenchmarkObject(BenchmarkSequenceSpec& spec, const std::filesystem::path& folder);

// The depth camera's pose in the simulation's world (identity for the third-person camera).
Eigen::Isometry3d benchmarkCameraPoseInWorld(const BenchmarkSequenceSpec& spec, const SimulatedInteraction& sim);

// The true deformation of a simulated sequence (inactive for a rigid object).
ObjectDeformationField benchmarkDeformation(const BenchmarkSequenceSpec& spec, const SimulatedInteraction& sim);

// Simulates and renders one sequence into `out` (a sequence folder with ground_truth.json naming
// the simulator, hand.json the tracker's default hand, true-hand.json the simulated hand's chain,
// object.ply). progress(done, total) per frame. Throws InputError naming the sequence.
void writeBenchmarkSequence(const BenchmarkSequenceSpec& spec, const std::filesystem::path& out,
                            const std::function<void(int, int)>& progress = {});

}  // namespace hoi
