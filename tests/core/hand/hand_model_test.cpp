#include "hand/hand_model.h"

#include <gtest/gtest.h>

#include <fstream>
#include <limits>
#include <random>

#include "core/test_support.h"
#include "base/error.h"

namespace hoi {
namespace {
namespace fs = std::filesystem;

HandPose randomPose(const HandModel& hand, std::mt19937& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  HandPose theta = hand.restPose();
  for (int i = 3; i < kHandDofCount; ++i) {
    const double lo = std::max(hand.limits().lower[i], -3.0), hi = std::min(hand.limits().upper[i], 3.0);
    theta[i] = lo + (hi - lo) * unit(rng);
  }
  return theta;
}

TEST(HandModel, DefaultHandHasTheRequestedLength) {
  const HandModel hand = HandModel::makeDefaultRightHand(0.18, 0.085);
  const PosedHand posed = hand.pose(HandPose::Zero());
  const int tip = hand.fingertipSphere(2);  // middle
  const double reach = posed.centres[tip].y() + hand.spheres()[tip].radius;
  EXPECT_NEAR(reach, 0.18, 1e-9);
  EXPECT_EQ(hand.spheres().size(), 4u + 20u);
  // The longer hand is longer by the same factor.
  const HandModel big = HandModel::makeDefaultRightHand(0.20, 0.085);
  const PosedHand big_posed = big.pose(HandPose::Zero());
  EXPECT_NEAR(big_posed.centres[big.fingertipSphere(2)].y() + big.spheres()[big.fingertipSphere(2)].radius, 0.20, 1e-9);
}

TEST(HandModel, AScaledHandIsLongerAndWiderByItsScales) {
  const HandModel hand = HandModel::makeDefaultRightHand(0.18, 0.085);
  const HandModel scaled = hand.scaled(1.1, 0.9);
  EXPECT_NEAR(scaled.handLengthM(), 0.198, 1e-12);
  EXPECT_NEAR(scaled.palmWidthM(), 0.0765, 1e-12);
  EXPECT_NEAR(scaled.forearmRadiusM(), 0.9 * hand.forearmRadiusM(), 1e-12);
  const PosedHand a = hand.pose(HandPose::Zero()), b = scaled.pose(HandPose::Zero());
  const int middle = hand.fingertipSphere(2), index = hand.fingertipSphere(1), pinky = hand.fingertipSphere(4);
  // The middle finger runs along the palm's y: its tip's centre is 1.1 times as far from the wrist.
  EXPECT_NEAR(b.centres[middle].y(), 1.1 * a.centres[middle].y(), 1e-9);
  // Across the palm the index and pinky are 0.9 times as far apart; the radii are 0.9 times as thick.
  EXPECT_NEAR(b.centres[index].x() - b.centres[pinky].x(), 0.9 * (a.centres[index].x() - a.centres[pinky].x()), 1e-9);
  EXPECT_NEAR(scaled.spheres()[middle].radius, 0.9 * hand.spheres()[middle].radius, 1e-12);
  // Scales of one change nothing; out-of-range scales are refused by name.
  const PosedHand same = hand.scaled(1.0, 1.0).pose(HandPose::Zero());
  for (size_t s = 0; s < a.centres.size(); ++s) EXPECT_LT((same.centres[s] - a.centres[s]).norm(), 1e-12);
  EXPECT_THROW(hand.scaled(0.3, 1.0), InputError);
}

TEST(HandModel, FlexionCurlsTowardsThePalm) {
  const HandModel hand = HandModel::makeDefaultRightHand();
  HandPose theta = HandPose::Zero();
  const double before = hand.pose(theta).centres[hand.fingertipSphere(1)].z();
  theta[fingerDofBase(1) + 1] = 0.8;
  EXPECT_LT(hand.pose(theta).centres[hand.fingertipSphere(1)].z(), before - 0.03);  // palm faces -z
}

TEST(HandModel, PointJacobianMatchesNumericDifferences) {
  const HandModel hand = HandModel::makeDefaultRightHand();
  std::mt19937 rng(3);
  for (int trial = 0; trial < 5; ++trial) {
    const HandPose theta = randomPose(hand, rng);
    const PosedHand posed = hand.pose(theta);
    for (size_t s = 0; s < hand.spheres().size(); s += 3) {
      const HandSphere& sphere = hand.spheres()[s];
      // A point on the sphere's surface, fixed in its joint frame.
      const Eigen::Vector3d local = sphere.centre + sphere.radius * Eigen::Vector3d(0.6, 0.0, 0.8);
      const Eigen::Vector3d world = posed.joint_frames[sphere.joint] * local;
      const auto analytic = hand.pointJacobian(posed, sphere.joint, world);
      for (int k = 0; k < kHandDofCount; ++k) {
        HandPose plus = theta, minus = theta;
        plus[k] += 1e-6;
        minus[k] -= 1e-6;
        const Eigen::Vector3d numeric = (hand.pose(plus).joint_frames[sphere.joint] * local -
                                         hand.pose(minus).joint_frames[sphere.joint] * local) / 2e-6;
        EXPECT_LT((numeric - analytic.col(k)).norm(), 1e-7) << "sphere " << s << " dof " << k;
      }
    }
  }
}

// querySurface skips the blocks whose bounding ball lies farther than the best distance found; it
// must still return the brute-force minimum over every block (the first block of the smallest
// distance), inside the hand, near it and far from it.
TEST(HandModel, SurfaceQueriesFindTheMinimumOverEveryBlock) {
  const HandModel hand = HandModel::makeDefaultRightHand();
  HandPose theta = hand.restPose();
  theta[fingerDofBase(1)] = 0.6;  // a bent index
  const PosedHand posed = hand.pose(theta);
  Eigen::AlignedBox3d box;
  for (const Eigen::Vector3d& c : posed.centres) box.extend(c);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int inside = 0;
  for (int i = 0; i < 3000; ++i) {
    const double margin = i < 2000 ? 0.01 : 0.2;
    Eigen::Vector3d p;
    for (int a = 0; a < 3; ++a) p[a] = box.min()[a] - margin + unit(rng) * (box.sizes()[a] + 2 * margin);
    double best = std::numeric_limits<double>::infinity();
    int best_block = -1;
    for (size_t b = 0; b < hand.blocks().size(); ++b) {
      const double d = hand.blockSignedDistance(posed, static_cast<int>(b), p);
      if (d < best) best = d, best_block = static_cast<int>(b);
    }
    const HandSurfaceQuery q = hand.querySurface(posed, p);
    ASSERT_EQ(q.signed_distance, best) << "point " << i;
    ASSERT_EQ(q.block, best_block) << "point " << i;
    inside += best < 0.0;
  }
  EXPECT_GT(inside, 20);  // the points reached inside the hand too
}

TEST(HandModel, ClampRespectsLimits) {
  const HandModel hand = HandModel::makeDefaultRightHand();
  HandPose theta = HandPose::Constant(10.0);
  const HandPose clamped = hand.limits().clamp(theta);
  EXPECT_TRUE(hand.limits().contains(clamped));
  EXPECT_FALSE(hand.limits().contains(theta));
  EXPECT_DOUBLE_EQ(clamped[fingerDofBase(1) + 2], 1.90);
}

TEST(HandModel, NaNThetaIsAClearError) {
  const HandModel hand = HandModel::makeDefaultRightHand();
  HandPose theta = hand.restPose();
  theta[13] = std::nan("");
  try {
    hand.pose(theta);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "theta[13]");
  }
}

TEST(HandModel, SurfaceDistanceNearAFingertip) {
  const HandModel hand = HandModel::makeDefaultRightHand();
  const PosedHand posed = hand.pose(HandPose::Zero());
  for (int f = 1; f < kFingerCount; ++f) {
    const int s = hand.fingertipSphere(f);
    const Eigen::Vector3d c = posed.centres[s];
    const double r = hand.spheres()[s].radius;
    // 1 cm beyond the tip along the finger (+y at theta = 0), and 2 mm inside the tip sphere.
    const HandSurfaceQuery outside = hand.querySurface(posed, c + Eigen::Vector3d(0, r + 0.01, 0));
    EXPECT_NEAR(outside.signed_distance, 0.01, 1e-6);
    EXPECT_LT((outside.closest_point - (c + Eigen::Vector3d(0, r, 0))).norm(), 1e-5);
    EXPECT_GT(outside.normal.y(), 0.999);
    const HandSurfaceQuery inside = hand.querySurface(posed, c + Eigen::Vector3d(0, r - 0.002, 0));
    EXPECT_NEAR(inside.signed_distance, -0.002, 1e-6);
  }
}

TEST(HandModel, PillDistanceIsExactForACapsule) {
  // A pill of equal radii is a capsule: distance = |p - segment| - r.
  const HandModel hand = HandModel::makeDefaultRightHand();
  const PosedHand posed = hand.pose(hand.restPose());
  for (size_t b = 0; b < hand.blocks().size(); ++b) {
    const HandBlock& block = hand.blocks()[b];
    if (block.isWedge()) continue;
    const Eigen::Vector3d a = posed.centres[block.spheres[0]], c = posed.centres[block.spheres[1]];
    const double ra = hand.spheres()[block.spheres[0]].radius, rc = hand.spheres()[block.spheres[1]].radius;
    // Points on the outward normal of the sphere a, away from the segment: distance exact there.
    const Eigen::Vector3d away = (a - c).normalized();
    EXPECT_NEAR(hand.blockSignedDistance(posed, static_cast<int>(b), a + (ra + 0.005) * away), 0.005, 1e-9);
    (void)rc;
  }
}

TEST(HandModel, WedgeFaceDistanceAgreesWithTheClosestPoint) {
  const HandModel hand = HandModel::makeDefaultRightHand();
  const PosedHand posed = hand.pose(HandPose::Zero());
  // 3 cm in front of the palm centre (palm faces -z at theta = 0).
  const Eigen::Vector3d p(0.0, 0.04, -0.03);
  const HandSurfaceQuery q = hand.querySurface(posed, p);
  EXPECT_GT(q.signed_distance, 0.01);
  EXPECT_NEAR((p - q.closest_point).norm(), q.signed_distance, 1e-6);
  // The closest point is on the surface.
  EXPECT_NEAR(hand.querySurface(posed, q.closest_point).signed_distance, 0.0, 1e-6);
}

TEST(HandModel, FingertipSamplesLieOnTheTipSphere) {
  const HandModel hand = HandModel::makeDefaultRightHand();
  const PosedHand posed = hand.pose(hand.restPose());
  const auto samples = hand.sampleFingertipSurface(posed, 0, 64);
  ASSERT_EQ(samples.size(), 64u);
  const int s = hand.fingertipSphere(0);
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : samples) {
    EXPECT_NEAR((p - posed.centres[s]).norm(), hand.spheres()[s].radius, 1e-12);
    mean += p / 64.0;
  }
  EXPECT_LT((mean - posed.centres[s]).norm(), 1e-4);  // evenly spread
}

TEST(HandModel, JsonRoundTripAndErrors) {
  test::TempDir dir;
  const HandModel hand = HandModel::makeDefaultRightHand(0.19, 0.09);
  hand.save(dir / "hand.json");
  const HandModel back = HandModel::load(dir / "hand.json");
  const HandPose theta = hand.restPose();
  const PosedHand a = hand.pose(theta), b = back.pose(theta);
  for (size_t s = 0; s < a.centres.size(); ++s) EXPECT_LT((a.centres[s] - b.centres[s]).norm(), 1e-12);
  EXPECT_EQ(back.limits().upper, hand.limits().upper);
  test::writeTextFile(dir / "bad.json", R"({"format": "hoi-hand/1", "hand_length_m": 0.18})");
  EXPECT_THROW(HandModel::load(dir / "bad.json"), InputError);
  EXPECT_THROW(HandModel::makeDefaultRightHand(2.0, 0.08), InputError);
}

// Proportions against the published sphere-mesh hand of Tkach et al. (../shared/data/hmodel).
TEST(HandModel, ProportionsMatchThePublishedHand) {
  const fs::path dir = fs::path(HOI_SHARED_DATA_DIR) / "hmodel";
  if (!fs::exists(dir / "C.txt")) GTEST_SKIP() << "reference data not found at " << dir;
  auto readNumbers = [](const fs::path& path) {
    std::ifstream in(path);
    std::vector<double> values;
    double v;
    while (in >> v) values.push_back(v);
    return values;
  };
  const auto c = readNumbers(dir / "C.txt"), r = readNumbers(dir / "R.txt");
  ASSERT_EQ(static_cast<int>(c[0]), 38);
  auto centre = [&](int i) { return Eigen::Vector3d(c[1 + 3 * i], c[2 + 3 * i], c[3 + 3 * i]); };
  auto radius = [&](int i) { return r[1 + i]; };
  // hmodel fingers: spheres 0-3 pinky (tip first), 4-7 ring, 8-11 middle, 12-15 index, 16-19 thumb.
  const double ref_middle = (centre(8) - centre(11)).norm() + radius(8);  // knuckle to tip
  const double ref_knuckles = (centre(15) - centre(3)).norm();            // index to pinky knuckle
  const double ref_tip_radius = (radius(0) + radius(4) + radius(8) + radius(12)) / 4.0;

  const HandModel hand = HandModel::makeDefaultRightHand();
  const PosedHand posed = hand.pose(HandPose::Zero());
  auto tipReach = [&](int f) -> Eigen::Vector3d {
    const int s = hand.fingertipSphere(f);
    return posed.centres[s] + Eigen::Vector3d(0, hand.spheres()[s].radius, 0);
  };
  auto jointOrigin = [&](const std::string& name) {
    for (size_t j = 0; j < hand.joints().size(); ++j)
      if (hand.joints()[j].name == name) return Eigen::Vector3d(posed.joint_frames[j].translation());
    ADD_FAILURE() << "no joint " << name;
    return Eigen::Vector3d(Eigen::Vector3d::Zero());
  };
  const double our_middle = (tipReach(2) - jointOrigin("middle_flexion1")).norm();
  const double our_knuckles = (jointOrigin("index_flexion1") - jointOrigin("pinky_flexion1")).norm();
  double our_tip_radius = 0;
  for (int f = 1; f < 5; ++f) our_tip_radius += hand.spheres()[hand.fingertipSphere(f)].radius / 4.0;
  // Ratios, unitless: within 25 % of the published hand's.
  const double ref_ratio = ref_knuckles / ref_middle, our_ratio = our_knuckles / our_middle;
  EXPECT_NEAR(our_ratio / ref_ratio, 1.0, 0.25) << "knuckle span / middle finger";
  const double ref_tip = ref_tip_radius / ref_middle, our_tip = our_tip_radius / our_middle;
  EXPECT_NEAR(our_tip / ref_tip, 1.0, 0.25) << "fingertip radius / middle finger";
  // Fingertip radii in the published range (4.2-5.6 mm for the four fingers).
  EXPECT_GT(our_tip_radius * 1000.0, 4.0);
  EXPECT_LT(our_tip_radius * 1000.0, 5.8);
}

}  // namespace
}  // namespace hoi
