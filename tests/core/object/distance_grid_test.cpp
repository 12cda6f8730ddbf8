// object/distance_grid.h: an object model's signed distance on a grid, filled as queries reach it.
#include <gtest/gtest.h>

#include <cmath>
#include <algorithm>
#include <random>
#include <thread>

#include "base/error.h"
#include "object/distance_grid.h"
#include "object/object_shape.h"

namespace hoi {
namespace {

constexpr double kSpacingM = 0.3 / 128;  // the default TSDF voxel

// Points within `band_m` of the surface of `shape`, from a seeded generator.
std::vector<Eigen::Vector3d> nearSurface(const ObjectShape& shape, double band_m, int count, double inside_m = -1.0) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> offset(inside_m < 0 ? -band_m : -inside_m, band_m);
  std::vector<Eigen::Vector3d> points;
  for (const Eigen::Vector3d& p : shape.sampleSurface(count, 11)) points.push_back(p + offset(rng) * shape.normal(p));
  return points;
}

TEST(DistanceGrid, NearTheSurfaceItDiffersFromTheModelOnlyByTheInterpolation) {
  const std::shared_ptr<const ObjectShape> box = makeObjectByName("box");
  const auto grid = makeDistanceGridShape(box, kSpacingM, 0.05);
  double worst = 0.0, sum = 0.0;
  std::vector<double> angles;
  const std::vector<Eigen::Vector3d> points = nearSurface(*box, 0.01, 4000, 0.003);  // 3 mm in .. 10 mm out
  for (const Eigen::Vector3d& p : points) {
    const double e = std::abs(grid->signedDistance(p) - box->signedDistance(p));
    worst = std::max(worst, e);
    sum += e;
    angles.push_back(std::acos(std::clamp(grid->normal(p).dot(box->normal(p)), -1.0, 1.0)));
  }
  // On a face the distance is linear and the interpolation exact; the error lives at the rounded
  // edges (4 mm radius, under two spacings) and just inside them, where the field has a crease:
  // measured 0.013 mm mean, 0.50 mm worst; normals 0.20 rad off at the 99th percentile, 0.68 worst.
  std::sort(angles.begin(), angles.end());
  EXPECT_LT(sum / points.size(), 0.02e-3);
  EXPECT_LT(worst, 0.25 * kSpacingM);
  EXPECT_LT(angles[angles.size() / 2], 0.01);  // rad
  EXPECT_LT(angles[angles.size() * 99 / 100], 0.25);
  EXPECT_LT(angles.back(), 0.75);
  const DistanceQuery query = grid->distanceQuery();
  EXPECT_EQ(query.kind, DistanceQuery::kGrid);
  EXPECT_EQ(query.grid_spacing_m, kSpacingM);
  EXPECT_EQ(query.grid_margin_m, 0.05);
  EXPECT_EQ(&grid->mesh(), &box->mesh());
}

TEST(DistanceGrid, BeyondTheGridTheModelAnswers) {
  const std::shared_ptr<const ObjectShape> box = makeObjectByName("box");
  const auto grid = makeDistanceGridShape(box, kSpacingM, 0.01);
  for (const Eigen::Vector3d& p : {Eigen::Vector3d(0.3, 0, 0), Eigen::Vector3d(0, -0.4, 0.1)})
    EXPECT_EQ(grid->signedDistance(p), box->signedDistance(p));
  const Eigen::Vector3d nan(NAN, 0, 0);  // not in any cell: the model says what it says
  EXPECT_EQ(std::isnan(grid->signedDistance(nan)), std::isnan(box->signedDistance(nan)));
}

TEST(DistanceGrid, ConcurrentQueriesSeeTheSameField) {
  const std::shared_ptr<const ObjectShape> box = makeObjectByName("box");
  const std::vector<Eigen::Vector3d> points = nearSurface(*box, 0.02, 3000);
  const auto alone = makeDistanceGridShape(box, kSpacingM, 0.05);
  std::vector<double> expected;
  for (const auto& p : points) expected.push_back(alone->signedDistance(p));
  const auto shared = makeDistanceGridShape(box, kSpacingM, 0.05);
  std::vector<std::vector<double>> seen(4);
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t)
    threads.emplace_back([&, t] {
      for (size_t k = 0; k < points.size(); ++k) seen[t].push_back(shared->signedDistance(points[(k + 700 * t) % points.size()]));
    });
  for (auto& thread : threads) thread.join();
  for (int t = 0; t < 4; ++t)
    for (size_t k = 0; k < points.size(); ++k) ASSERT_EQ(seen[t][k], expected[(k + 700 * t) % points.size()]);
}

TEST(DistanceGrid, RefusesABadSpacingOrMarginAndAGridTooLargeToHold) {
  const std::shared_ptr<const ObjectShape> box = makeObjectByName("box");
  EXPECT_THROW(makeDistanceGridShape(box, 0.0, 0.05), InputError);
  EXPECT_THROW(makeDistanceGridShape(box, NAN, 0.05), InputError);
  EXPECT_THROW(makeDistanceGridShape(box, kSpacingM, -1.0), InputError);
  EXPECT_THROW(makeDistanceGridShape(nullptr, kSpacingM, 0.05), InputError);
  try {
    makeDistanceGridShape(box, 1e-5, 0.05);
    FAIL() << "a grid of 10^12 nodes was made";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("nodes"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace hoi
