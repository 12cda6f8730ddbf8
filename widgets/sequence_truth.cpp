#include "widgets/sequence_truth.h"

#include "base/error.h"
#include "pipeline/sequence_run.h"

namespace hoi {

SequenceTruth loadSequenceTruth(const std::filesystem::path& folder) {
  SequenceTruth truth;
  const std::filesystem::path gt_path = folder / "ground_truth.json";
  if (!std::filesystem::exists(gt_path)) return truth;
  try {
    truth.ground_truth = readGroundTruth(gt_path);
  } catch (const InputError& e) {
    truth.ground_truth.reset();
    truth.warning = e.what();
    return truth;
  }
  // The models it names: without them the truth still gives the tips and the flags the evaluation
  // compares with (as `hoi eval` keeps them), only the physics and the penetration lack the object.
  const GroundTruth& gt = *truth.ground_truth;
  try {
    if (!gt.hand_model_file.empty() && std::filesystem::exists(folder / gt.hand_model_file))
      truth.hand = HandModel::load(folder / gt.hand_model_file);
    if (!gt.object_mesh_file.empty() && std::filesystem::exists(folder / gt.object_mesh_file))
      truth.object_mesh = loadTriangleMesh(folder / gt.object_mesh_file);
    truth.object = loadObjectModel(folder, gt);
    if (!truth.object_mesh.empty())
      truth.object_centre_of_mass = hollowMassProperties(truth.object_mesh.vertices, gt.object_mass_kg).centre_of_mass;
  } catch (const InputError& e) {
    truth.hand.reset();
    truth.object.reset();
    truth.object_mesh = TriangleMesh();
    truth.warning = std::string("Its tips are shown and evaluated, but not its models: ") + e.what();
  }
  return truth;
}

}  // namespace hoi
