#pragma once
// What a sequence folder holds besides its frames: ground_truth.json and the models it names (the
// hand's hand.json, the object's mesh, the object model the physics uses), loaded as `hoi eval`
// loads them. Optional all through: a folder without a truth gives an empty SequenceTruth, a truth
// whose models fail to load keeps its tips and flags and says why in `warning`. No Qt.
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "geometry/triangle_mesh.h"
#include "hand/hand_model.h"
#include "io/ground_truth.h"
#include "object/object_shape.h"

namespace hoi {

struct SequenceTruth {
  std::optional<GroundTruth> ground_truth;
  std::optional<HandModel> hand;
  TriangleMesh object_mesh;
  std::unique_ptr<ObjectShape> object;  // the model the physics and the penetration metrics use
  Eigen::Vector3d object_centre_of_mass = Eigen::Vector3d::Zero();  // Eq. 4 (hollow), the object's frame
  std::string warning;  // what could not be loaded (shown, not fatal)
};
SequenceTruth loadSequenceTruth(const std::filesystem::path& folder);

}  // namespace hoi
