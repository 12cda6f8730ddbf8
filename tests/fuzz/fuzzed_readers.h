#pragma once
// Every reader a user's file reaches, by name, fed from bytes: the bytes are written where the
// reader expects its file (in a scratch folder of this process), and the file is read as `hoi`
// reads it. Bad input must end in an InputError (a message naming the file or field); anything
// else a reader does with it - another exception, a crash, a hang, memory beyond the limit - is a
// bug. The libFuzzer harnesses (tests/fuzz/fuzz_reader.cpp, `ctest -L fuzz`) and the regression test
// over tests/fuzz/regressions (FuzzRegressions.*) both call readAs.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace hoi::fuzz {

// sequence_json, depth_png, color_image, ground_truth_json, results_json, labels_json, coco_json,
// hand_json, pose_json, parameters_json, pose_prior_json, mesh_ply, mesh_obj, checkpoint, and the
// ijcv16 importer's ijcv16_off, ijcv16_motion, ijcv16_skin (an .oni is parsed by OpenNI2's own
// player, not here).
const std::vector<std::string>& fuzzedReaders();

// Reads `data` as the file of `reader`. Throws InputError for bad input; std::invalid_argument for
// an unknown reader.
void readAs(const std::string& reader, const std::uint8_t* data, std::size_t size);

}  // namespace hoi::fuzz
