#include "physics/contact_status.h"

#include <gtest/gtest.h>

#include "geometry/rigid_transform.h"
#include "base/error.h"

namespace hoi {
namespace {

TEST(ObjectDynamics, ExactOnQuadraticMotion) {
  // c(t) = c0 + v0 t + a t^2 / 2 and a rotation about a fixed axis by angle(t) = w0 t + al t^2 / 2.
  const Eigen::Vector3d c0(0.1, -0.05, 0.5), v0(0.2, -0.1, 0.05), a(1.5, -2.0, 0.7);
  const Eigen::Vector3d axis = Eigen::Vector3d(0.3, 0.8, -0.5).normalized();
  const double w0 = 0.9, al = -2.5, dt = 1.0 / 30.0, t = 0.4;
  auto pose = [&](double time) {
    return rigidFromAxisAngle(axis * (w0 * time + 0.5 * al * time * time), c0 + v0 * time + 0.5 * a * time * time);
  };
  MassProperties mass;
  mass.mass_kg = 0.2;
  mass.inertia = Eigen::Matrix3d::Identity() * 1e-4;
  const ObjectDynamics d = computeObjectDynamics(pose(t - 2 * dt), pose(t - dt), pose(t), dt, mass, ObjectDynamicsOptions());
  EXPECT_LT((d.linear_acceleration - a).norm(), 1e-9);
  EXPECT_LT((d.linear_velocity - (v0 + a * t)).norm(), 1e-9);
  EXPECT_LT((d.angular_velocity - axis * (w0 + al * t)).norm(), 1e-9);
  EXPECT_LT((d.angular_acceleration - axis * al).norm(), 1e-9);
  EXPECT_LT((d.required_force - 0.2 * (a - Eigen::Vector3d(0, 9.81, 0))).norm(), 1e-9);
}

TEST(ObjectDynamics, GravityPointsAlongTheGivenDirection) {
  // A resting object: the contacts must supply -m g, whichever way "down" is in the camera frame.
  const Eigen::Isometry3d still = rigidFromAxisAngle(Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, 0.5));
  MassProperties mass;
  mass.mass_kg = 0.2;
  const Eigen::Vector3d down = Eigen::Vector3d(0.0, 0.6, 0.8);  // a camera pitched down by 53 degrees
  const ObjectDynamics d = computeObjectDynamics(still, still, still, 0.03, mass, ObjectDynamicsOptions(), down);
  EXPECT_LT((d.required_force + 0.2 * 9.81 * down).norm(), 1e-9);
  EXPECT_THROW(computeObjectDynamics(still, still, still, 0.03, mass, ObjectDynamicsOptions(), 2.0 * down), InputError);
}

TEST(ObjectDynamics, NaNPoseIsAClearError) {
  Eigen::Isometry3d bad = Eigen::Isometry3d::Identity();
  bad.translation().x() = std::nan("");
  MassProperties mass;
  mass.mass_kg = 0.2;
  EXPECT_THROW(computeObjectDynamics(bad, bad, bad, 0.03, mass, ObjectDynamicsOptions()), InputError);
}

// The default hand at rest and a 40 mm box (sharp edges) placed relative to its index fingertip
// sphere (centre c, radius r).
class ContactStatus : public ::testing::Test {
 protected:
  // The contact status with the box's centre at c + offset (camera y down: +y is below).
  std::array<TipContactCandidate, kFingerCount> statusWithBoxAt(const Eigen::Vector3d& offset) const {
    const Eigen::Isometry3d W = rigidFromAxisAngle(Eigen::Vector3d::Zero(), c + offset);
    return computeContactStatus(hand, posed, *box, W, ContactStatusOptions());
  }
  const HandModel hand = HandModel::makeDefaultRightHand();
  const PosedHand posed = hand.pose(hand.restPose());
  const std::unique_ptr<ObjectShape> box = makeBox(Eigen::Vector3d(0.02, 0.02, 0.02), 0.0);
  const double r = hand.spheres()[hand.fingertipSphere(1)].radius;
  const Eigen::Vector3d c = posed.centres[hand.fingertipSphere(1)];
};

TEST_F(ContactStatus, TipAboveABoxFaceProjectsOntoIt) {
  // Place the box 6 mm below the index fingertip sphere.
  const auto status = statusWithBoxAt(Eigen::Vector3d(0, r + 0.006 + 0.02, 0));
  EXPECT_NEAR(status[1].distance_m, 0.006, 2e-4);
  EXPECT_TRUE(status[1].push_normal.isApprox(Eigen::Vector3d(0, 1, 0), 1e-6));
  EXPECT_NEAR(status[1].surface_point.y(), c.y() + r + 0.006, 1e-6);
  EXPECT_NEAR((status[1].tip_point - c).norm(), r, 1e-9);
}

// Stage II item 5: T^(r) = p + d~ u, u from the projection p towards the tip. A tip beyond a box's
// edge projects onto the edge, where the normal at p is not the direction to the tip: placed along
// that normal, a tip that keeps its distance (d~ = d, no force) would jump sideways. Along u it
// stays where the kinematics put it, and d~ = 0 puts it on p.
TEST_F(ContactStatus, ATipThatKeepsItsDistanceStaysWhereItIsEvenBeyondAnEdge) {
  // The box's top edge along z (x = -0.02, y = -0.02 in its frame) lies 20 mm below and 20 mm
  // beside the tip sphere's centre: the nearest point of the box is on that edge.
  const auto status = statusWithBoxAt(Eigen::Vector3d(0.02 + 0.02, 0.02 + 0.02, 0.0));
  const TipContactCandidate& tip = status[1];
  EXPECT_NEAR(tip.distance_m, std::sqrt(2.0) * 0.02 - r, 1e-3);
  EXPECT_LT((refinedTipPosition(tip, tip.distance_m) - tip.tip_point).norm(), 1e-9);
  EXPECT_LT((refinedTipPosition(tip, 0.0) - tip.surface_point).norm(), 1e-12);
  const Eigen::Vector3d halfway = refinedTipPosition(tip, 0.5 * tip.distance_m);
  EXPECT_NEAR((halfway - tip.surface_point).norm(), 0.5 * tip.distance_m, 1e-9);
  EXPECT_NEAR((halfway - tip.tip_point).norm(), 0.5 * tip.distance_m, 1e-9);
  // A tip on the surface has no direction of its own: it keeps the surface's normal.
  TipContactCandidate touching = tip;
  touching.distance_m = 0.0;
  touching.tip_point = touching.surface_point;
  EXPECT_LT((refinedTipPosition(touching, 0.0) - touching.surface_point).norm(), 1e-12);
}

}  // namespace
}  // namespace hoi
