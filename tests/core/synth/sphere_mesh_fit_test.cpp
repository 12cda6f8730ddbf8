#include "synth/sphere_mesh_fit.h"

#include <gtest/gtest.h>

#include "hand/hand_mesh.h"

namespace hoi {
namespace {

// The surface of a posed sphere-mesh (the tessellation's vertices on the union's surface) and the
// ends of its fingers (each tip sphere's point farthest along its last bone).
struct RecordedHand {
  std::vector<Eigen::Vector3f> surface;
  std::array<Eigen::Vector3d, kFingerCount> ends;
};

RecordedHand record(const HandModel& hand, const HandPose& theta) {
  const PosedHand posed = hand.pose(theta);
  RecordedHand r;
  for (const Eigen::Vector3d& v : tessellateHand(hand, posed).mesh.vertices)
    if (hand.querySurface(posed, v).signed_distance > -1e-4) r.surface.push_back(v.cast<float>());
  for (int f = 0; f < kFingerCount; ++f) {
    const int s = hand.fingertipSphere(f);
    const Eigen::Vector3d along =
        (posed.centres[s] - posed.joint_frames[hand.fingertipJoint(f)].translation()).normalized();
    r.ends[f] = posed.centres[s] + hand.spheres()[s].radius * along;
  }
  return r;
}

double worstTipError(const SphereMeshFit& fit, const HandModel& truth, const HandPose& theta) {
  const PosedHand a = fit.hand.pose(fit.theta), b = truth.pose(theta);
  double worst = 0.0;
  for (int f = 0; f < kFingerCount; ++f)
    worst = std::max(worst, (a.centres[fit.hand.fingertipSphere(f)] - b.centres[truth.fingertipSphere(f)]).norm());
  return worst;
}

TEST(SphereMeshFit, RecoversTheSizeAndPoseOfASphereMeshHandFromItsSurface) {
  const HandModel truth = HandModel::makeDefaultRightHand(0.19, 0.09);
  HandPose theta = truth.restPose();
  for (int f = 0; f < kFingerCount; ++f) theta[fingerDofBase(f) + 1] = 0.3 + 0.1 * f;  // fingers bent unevenly
  const RecordedHand recorded = record(truth, theta);
  ASSERT_GT(recorded.surface.size(), 1000u);
  const SphereMeshFit fit = fitSphereMeshHand(recorded.surface, recorded.ends);
  EXPECT_NEAR(fit.hand.handLengthM(), 0.19, 1e-6);
  EXPECT_NEAR(fit.hand.palmWidthM(), 0.09, 1e-6);
  EXPECT_LT(fit.rms_mm, 1.0);
  EXPECT_LT(worstTipError(fit, truth, theta), 0.002);

  // The next frame: the hand moved 1 cm and closed a little; the refit follows from the last theta.
  HandPose next = theta;
  next[0] += 0.01;
  for (int f = 1; f < kFingerCount; ++f) next[fingerDofBase(f) + 2] += 0.15;
  const SphereMeshFit refit = refitSphereMeshHand(fit.hand, fit.theta, record(truth, next).surface);
  EXPECT_LT(refit.rms_mm, 1.0);
  EXPECT_LT(worstTipError(refit, truth, next), 0.002);
}

}  // namespace
}  // namespace hoi
