#include "synth/sphere_mesh_fit.h"

#include <cmath>
#include <limits>

#include "physics/tip_ik.h"
#include "tracking/hand_icp.h"

namespace hoi {
namespace {

// The articulated ICP on surface points alone: no silhouette, no object, no depth.
HandIcpOptions surfaceFitOptions(int iterations, double temporal_weight) {
  HandIcpOptions o;
  o.max_iterations = iterations;
  o.max_points = 1500;
  o.silhouette_weight = 0.0;
  o.penetration_weight = 0.0;
  o.temporal_weight = temporal_weight;
  return o;
}

SphereMeshFit fitFrom(const HandModel& hand, const HandPose& start, const std::vector<Eigen::Vector3f>& surface,
                      int iterations, double temporal_weight) {
  HandIcpInput input;
  input.points = surface;
  const HandIcpResult r = trackHand(hand, start, start, input, surfaceFitOptions(iterations, temporal_weight));
  return {hand, r.theta, r.data_rms_mm};
}

}  // namespace

SphereMeshFit fitSphereMeshHand(const std::vector<Eigen::Vector3f>& surface,
                                const std::array<Eigen::Vector3d, kFingerCount>& fingertips) {
  // The score: the surface's RMS distance to the sphere-mesh, plus how far each fingertip sphere's
  // centre is from lying one radius inside its recorded fingertip point (mm). The surface alone
  // prefers a wide palm with short fingers.
  const auto score = [&](const SphereMeshFit& fit) {
    const PosedHand posed = fit.hand.pose(fit.theta);
    double tips = 0.0;
    for (int f = 0; f < kFingerCount; ++f) {
      const int s = fit.hand.fingertipSphere(f);
      tips += std::abs((posed.centres[s] - fingertips[f]).norm() - fit.hand.spheres()[s].radius) / kFingerCount;
    }
    return fit.rms_mm + 1000.0 * tips;
  };
  // Coordinate search on the grid (length 0.16-0.21 m by 1 cm, palm 0.075-0.11 m by 5 mm): the length
  // at the default palm, the palm at that length, the length again.
  SphereMeshFit best;
  double best_score = std::numeric_limits<double>::infinity();
  double length = 0.18, palm = 0.085;
  const auto tryHand = [&](double l, double p) {
    if (best_score < std::numeric_limits<double>::infinity() && l == length && p == palm) return;  // tried already
    const HandModel hand = HandModel::makeDefaultRightHand(l, p);
    SphereMeshFit fit = fitFrom(hand, initialPoseFromFingertips(hand, fingertips), surface, 60, 0.0);
    fit = fitFrom(hand, fit.theta, surface, 60, 0.0);  // a second round from the settled pose
    const double s = score(fit);
    if (s < best_score) {
      best = fit;
      best_score = s;
      length = l;
      palm = p;
    }
  };
  for (int round = 0; round < 3; ++round) {
    const double l = length, p = palm;
    if (round % 2 == 0)
      for (int k = 0; k <= 5; ++k) tryHand(0.16 + 0.01 * k, p);
    else
      for (int k = 0; k <= 7; ++k) tryHand(l, 0.075 + 0.005 * k);
  }
  return best;
}

SphereMeshFit refitSphereMeshHand(const HandModel& hand, const HandPose& previous,
                                  const std::vector<Eigen::Vector3f>& surface) {
  return fitFrom(hand, previous, surface, 20, 0.1);
}

}  // namespace hoi
