#pragma once
// Importer of the real recorded hand-object motion of Tzionas et al. (IJCV 2016), as laid out in
// ../shared/data/ijcv16 (see its README): meshes (.OFF, mm), linear-blend-skinning weights (.SKIN),
// per-bone motion (.MOTION, frame 0 = rest pose) and fingertip vertices (.VOI). The motion is
// rendered with the SR300 cameras into a sequence folder with exact ground truth, and the project's
// sphere-mesh hand is fitted to the recorded one (its size, and theta per frame).
#include <Eigen/Geometry>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "hand/hand_model.h"
#include "geometry/triangle_mesh.h"

namespace hoi {

struct SkinnedModel {
  std::string name;
  TriangleMesh rest_mesh;                               // metres, rest pose
  std::vector<std::string> bones;
  std::vector<std::vector<std::pair<int, float>>> weights;  // per vertex: (bone, weight), weights > 0
  std::vector<std::vector<Eigen::Isometry3d>> motion;   // per bone, per frame (metres); frame 0 = rest
  int frameCount() const { return motion.empty() ? 0 : static_cast<int>(motion.front().size()); }
  // v' = sum_b w_b T_b(f) T_b(0)^-1 v  (linear blend skinning).
  std::vector<Eigen::Vector3d> posedVertices(int frame) const;
};

// Reads <folder>/<prefix>.OFF, .SKIN and .MOTION. Throws InputError naming a missing or malformed file.
SkinnedModel loadSkinnedModel(const std::filesystem::path& folder, const std::string& prefix);

struct Ijcv16ImportOptions {
  int sequence = 20;
  int frame_count = 0;  // 0: all recorded frames
  unsigned seed = 1;
  std::string noise = "sr300";
  bool overwrite = false;
  double contact_distance_m = 0.005;  // a fingertip vertex this close to the object is in contact
  // Fit the project's sphere-mesh hand to the recorded hand (synth/sphere_mesh_fit): its size once,
  // written as hand.json, and theta in every frame of the ground truth, so that the tracker starts
  // from the recorded pose and perturbed-gt runs on the sequence. The fingertips (tips_m) stay the
  // recorded ones. About 0.25 s a frame.
  bool fit_hand = true;
};

// theta of the project's sphere-mesh hand fitted to every recorded frame (the first frame_count,
// 0: all) of sequence `sequence` (8-14: the hand alone, 15, 20: with an object); what
// `hoi learn-pose-prior` learns the finger prior from. About 0.25 s a frame.
std::vector<HandPose> fitRecordedHandMotion(const std::filesystem::path& ijcv16_dir, int sequence, int frame_count = 0,
                                            const std::function<void(int, int)>& progress = {});

// Writes the sequence folder; returns the number of frames written.
int importIjcv16Sequence(const std::filesystem::path& ijcv16_dir, const Ijcv16ImportOptions& options,
                         const std::filesystem::path& out, const std::function<void(int, int)>& progress = {});

}  // namespace hoi
