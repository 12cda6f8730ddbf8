#include "object/triangle_mesh_distance.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <limits>
#include <random>

#include "base/error.h"
#include "object/object_shape.h"

namespace hoi {
namespace {
using Vec3 = Eigen::Vector3d;

// The unsigned distance by a pass over every face: what the hierarchy must reproduce.
double bruteForceDistance(const TriangleMesh& mesh, const Vec3& p) {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& f : mesh.faces)
    best = std::min(best, (p - closestPointOnTriangle(p, mesh.vertices[f[0]], mesh.vertices[f[1]],
                                                       mesh.vertices[f[2]]).point).squaredNorm());
  return std::sqrt(best);
}

std::vector<Vec3> pointsAround(const TriangleMesh& mesh, int count, unsigned seed) {
  Vec3 lo = mesh.vertices.front(), hi = lo;
  for (const auto& v : mesh.vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  const Vec3 centre = 0.5 * (lo + hi), half = 0.75 * (hi - lo);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::vector<Vec3> points;
  for (int i = 0; i < count; ++i) points.push_back(centre + half.cwiseProduct(Vec3(unit(rng), unit(rng), unit(rng))));
  return points;
}

// Distance and sign on a mesh, against a pass over all faces and the winding number.
void expectExactOn(const TriangleMesh& mesh, const std::string& name) {
  const TriangleMeshDistance distance(mesh, name);
  ASSERT_TRUE(distance.signFromPseudoNormals()) << name;
  for (const Vec3& p : pointsAround(mesh, 1500, 7)) {
    const double expected = bruteForceDistance(mesh, p);
    const double signed_distance = distance.signedDistance(p);
    ASSERT_NEAR(std::abs(signed_distance), expected, 1e-12) << name << " at " << p.transpose();
    if (expected > 1e-6) {
      ASSERT_EQ(signed_distance < 0, distance.windingNumber(p) > 0.5) << name << " at " << p.transpose();
    }
  }
}

TEST(TriangleMeshDistance, MatchesAPassOverAllFacesOnTheGeneratedObjects) {
  expectExactOn(makeObjectByName("box")->mesh(), "box");
  expectExactOn(makeObjectByName("bottle")->mesh(), "bottle");
}

TEST(TriangleMeshDistance, MatchesAPassOverAllFacesOnTheRecordedObjects) {
  const std::filesystem::path models = std::filesystem::path(HOI_SHARED_DATA_DIR) / "ijcv16" / "Models";
  if (!std::filesystem::exists(models)) GTEST_SKIP() << "no reference data at " << models;
  for (const char* file : {"20/Model_Object_Cube.OFF", "15/Model_Object_Ball.OFF"}) {
    // The importer reads OFF itself; a quick reader here keeps the test independent of it.
    std::ifstream in(models / file);
    std::string tag;
    int vertices = 0, faces = 0, edges = 0;
    in >> tag >> vertices >> faces >> edges;
    TriangleMesh mesh;
    for (int i = 0; i < vertices; ++i) {
      Vec3 v;
      in >> v.x() >> v.y() >> v.z();
      mesh.vertices.push_back(v);
    }
    for (int i = 0; i < faces; ++i) {
      int n = 0;
      std::array<int, 3> f{};
      in >> n >> f[0] >> f[1] >> f[2];
      ASSERT_EQ(n, 3) << file;
      mesh.faces.push_back(f);
    }
    expectExactOn(mesh, file);
  }
}

// A 12-face cube: the nearest feature is a corner, an edge or a face, and each pseudo-normal must
// give the sign the box has (the case a face normal alone gets wrong at edges and corners).
TEST(TriangleMeshDistance, EdgesAndCornersTakeTheSignOfTheirPseudoNormals) {
  const auto box = makeBox(Vec3(0.02, 0.02, 0.02), 0.0);
  TriangleMesh cube;
  for (int i = 0; i < 8; ++i) cube.vertices.emplace_back(i & 1 ? 0.02 : -0.02, i & 2 ? 0.02 : -0.02, i & 4 ? 0.02 : -0.02);
  cube.faces = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  const TriangleMeshDistance distance(cube, "cube");
  ASSERT_TRUE(distance.signFromPseudoNormals());
  for (const Vec3& p : {Vec3(0.025, 0.025, 0.025), Vec3(0.019, 0.019, 0.019), Vec3(0.025, 0.026, 0.0),
                        Vec3(0.0195, 0.0199, 0.001), Vec3(0.03, 0.001, 0.002), Vec3(0.0, 0.0, -0.0199),
                        Vec3(-0.021, 0.0205, -0.0201)})
    EXPECT_NEAR(distance.signedDistance(p), box->signedDistance(p), 1e-12) << p.transpose();
  EXPECT_EQ(distance.signedDistance(Vec3(0.02, 0.0, 0.0)), 0.0);
  // A NaN query finds no face: an infinite distance, never a read past the faces.
  EXPECT_EQ(distance.nearest(Vec3(std::nan(""), 0.0, 0.0)).face, -1);
  EXPECT_FALSE(std::isfinite(distance.signedDistance(Vec3(std::nan(""), 0.0, 0.0))));
}

// A regular tetrahedron: its faces meet at 70.5 degrees, so just outside an edge, a step along one
// face's normal leans away from the other face (a dot of -0.33 with its normal). Whichever of the two
// faces the search ends on, the edge's pseudo-normal must call every such point outside.
TEST(TriangleMeshDistance, PointsBesideASharpEdgeAreOutside) {
  TriangleMesh tetrahedron;
  tetrahedron.vertices = {Vec3(0.02, 0.02, 0.02), Vec3(0.02, -0.02, -0.02), Vec3(-0.02, 0.02, -0.02),
                          Vec3(-0.02, -0.02, 0.02)};
  tetrahedron.faces = {{0, 1, 2}, {0, 3, 1}, {0, 2, 3}, {1, 3, 2}};
  const TriangleMeshDistance distance(tetrahedron, "tetrahedron");
  ASSERT_TRUE(distance.signFromPseudoNormals());
  auto normal = [&](int f) {
    const auto& v = tetrahedron.vertices;
    const auto& face = tetrahedron.faces[f];
    return Vec3((v[face[1]] - v[face[0]]).cross(v[face[2]] - v[face[0]]).normalized());
  };
  for (int f = 0; f < 4; ++f)  // outward: the centre is the origin
    ASSERT_GT(normal(f).dot(tetrahedron.vertices[tetrahedron.faces[f][0]]), 0.0) << "face " << f;
  int checked = 0;
  for (int f = 0; f < 4; ++f)
    for (int g = 0; g < 4; ++g) {
      if (f == g) continue;
      // The edge f and g share: the two vertices both faces use.
      std::vector<int> shared;
      for (const int a : tetrahedron.faces[f])
        for (const int b : tetrahedron.faces[g])
          if (a == b) shared.push_back(a);
      ASSERT_EQ(shared.size(), 2u);
      const Vec3 midpoint = 0.5 * (tetrahedron.vertices[shared[0]] + tetrahedron.vertices[shared[1]]);
      const Vec3 p = midpoint + 1e-3 * (normal(f) + 0.1 * normal(g)).normalized();
      EXPECT_GT(distance.signedDistance(p), 0.0) << "beside the edge of faces " << f << " and " << g;
      ++checked;
    }
  EXPECT_EQ(checked, 12);
}

// Without a closed, consistent surface the pseudo-normals cannot be trusted: an open box and a
// union of overlapping primitives fall back to the winding number and still get the sign right.
TEST(TriangleMeshDistance, OpenOrOverlappingMeshesTakeTheWindingNumber) {
  const auto toy = makeObjectByName("toy");
  const TriangleMeshDistance toy_distance(toy->mesh(), "toy");
  EXPECT_FALSE(toy_distance.signFromPseudoNormals());
  for (const Vec3& p : pointsAround(toy->mesh(), 300, 3)) {
    const double truth = toy->signedDistance(p);
    if (std::abs(truth) > 2e-3) {
      EXPECT_EQ(toy_distance.signedDistance(p) < 0, truth < 0) << p.transpose();
    }
  }
  TriangleMesh open = makeObjectByName("box")->mesh();
  open.faces.pop_back();
  const TriangleMeshDistance open_distance(open, "open box");
  EXPECT_FALSE(open_distance.signFromPseudoNormals());
  EXPECT_LT(open_distance.signedDistance(Vec3::Zero()), 0.0);
  EXPECT_GT(open_distance.signedDistance(Vec3(0.1, 0.0, 0.0)), 0.0);
}

TEST(TriangleMeshDistance, InvalidMeshesGiveClearErrors) {
  TriangleMesh mesh;
  EXPECT_THROW(TriangleMeshDistance(mesh, "empty"), InputError);
  mesh.vertices = {Vec3::Zero(), Vec3::UnitX(), Vec3(std::nan(""), 0, 0)};
  mesh.faces = {{0, 1, 2}};
  try {
    TriangleMeshDistance bad(mesh, "nan.ply");
    FAIL() << "a NaN vertex was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("nan.ply"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace hoi
