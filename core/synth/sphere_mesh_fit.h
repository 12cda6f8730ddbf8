#pragma once
// Fitting the project's sphere-mesh hand to a recorded hand surface (the skinned meshes of the ijcv16
// motion): the hand's two size parameters once, then theta frame after frame, by the articulated ICP
// of Stage I (tracking/hand_icp) on the surface's points. It gives recorded sequences the theta a
// generated one has, so that the tracker can start from it and perturbed-gt can run on them.
#include <Eigen/Core>
#include <array>
#include <vector>

#include "hand/hand_model.h"

namespace hoi {

struct SphereMeshFit {
  HandModel hand = HandModel::makeDefaultRightHand();
  HandPose theta = HandPose::Zero();
  double rms_mm = 0.0;  // RMS distance of the surface points to the fitted sphere-mesh
};

// The size (hand length and palm width on a grid around the default's) and pose whose sphere-mesh
// best explains `surface` (metres, camera frame; forearm points left out), starting from the tip IK
// of `fingertips` (points at the ends of the fingers, thumb first).
SphereMeshFit fitSphereMeshHand(const std::vector<Eigen::Vector3f>& surface,
                                const std::array<Eigen::Vector3d, kFingerCount>& fingertips);

// theta for the next frame of the same hand, from the previous frame's.
SphereMeshFit refitSphereMeshHand(const HandModel& hand, const HandPose& previous,
                                  const std::vector<Eigen::Vector3f>& surface);

}  // namespace hoi
