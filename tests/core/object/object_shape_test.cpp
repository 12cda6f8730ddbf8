#include "object/object_shape.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>

#include "core/test_support.h"
#include "base/error.h"

namespace hoi {
namespace {
using Vec3 = Eigen::Vector3d;

// Volume enclosed by a closed mesh (divergence theorem); positive for outward winding.
double enclosedVolume(const TriangleMesh& m) {
  double v = 0.0;
  for (const auto& f : m.faces) v += m.vertices[f[0]].dot(m.vertices[f[1]].cross(m.vertices[f[2]])) / 6.0;
  return v;
}

TEST(ObjectShape, BoxDistanceAtKnownPoints) {
  const auto box = makeBox(Vec3(0.04, 0.03, 0.02), 0.0);
  EXPECT_NEAR(box->signedDistance(Vec3(0.05, 0, 0)), 0.01, 1e-12);
  EXPECT_NEAR(box->signedDistance(Vec3(0, 0, 0)), -0.02, 1e-12);
  EXPECT_NEAR(box->signedDistance(Vec3(0.05, 0.04, 0)), std::sqrt(2.0) * 0.01, 1e-12);
  EXPECT_TRUE(box->normal(Vec3(0, 0, 0.03)).isApprox(Vec3::UnitZ(), 1e-6));
  EXPECT_TRUE(box->closestPoint(Vec3(0.01, 0.0, 0.05)).isApprox(Vec3(0.01, 0.0, 0.02), 1e-6));
  EXPECT_NEAR(enclosedVolume(box->mesh()), 0.08 * 0.06 * 0.04, 1e-7);
}

TEST(ObjectShape, MeshVerticesLieOnTheSurfaceAndFacesPointOut) {
  for (const char* name : {"box", "bottle", "toy"}) {
    const auto shape = makeObjectByName(name);
    double worst = 0.0;
    for (const auto& v : shape->mesh().vertices) worst = std::max(worst, std::abs(shape->signedDistance(v)));
    // The toy's seams (where parts meet, the distance has a kink) land within a millimetre.
    EXPECT_LT(worst, std::string(name) == "toy" ? 1e-3 : 1e-4) << name;
    EXPECT_GT(enclosedVolume(shape->mesh()), 0.0) << name;
    for (const auto& p : shape->sampleSurface(50, 1)) EXPECT_LT(std::abs(shape->signedDistance(p)), 1e-6) << name;
  }
}

TEST(ObjectShape, BottleHasBodyShoulderAndNeck) {
  const auto bottle = makeBottle(0.035, 0.12, 0.014, 0.045);
  EXPECT_NEAR(bottle->signedDistance(Vec3(0.045, 0, 0.06)), 0.01, 1e-9);   // beside the body
  EXPECT_NEAR(bottle->signedDistance(Vec3(0.024, 0, 0.18)), 0.01, 1e-9);   // beside the neck
  EXPECT_LT(bottle->signedDistance(Vec3(0, 0, 0.06)), -0.03);              // inside the body
  EXPECT_GT(bottle->signedDistance(Vec3(0.03, 0, 0.17)), 0.0);             // outside, above the shoulder
  const double volume = enclosedVolume(bottle->mesh());
  EXPECT_GT(volume, M_PI * 0.035 * 0.035 * 0.11);
  EXPECT_LT(volume, M_PI * 0.035 * 0.035 * 0.20);
}

TEST(ObjectShape, ToyIsNotConvex) {
  const auto toy = makeToy();
  // The hole of the ring handle is outside the toy although it is inside its convex hull.
  const Vec3 hole(0.052, 0.0, 0.040);
  EXPECT_NEAR(toy->signedDistance(hole), 0.022 - 0.007, 1e-9);
  EXPECT_LT(toy->signedDistance(Vec3(0.074, 0.0, 0.040)), 0.0);   // in the ring's tube
  EXPECT_LT(toy->signedDistance(Vec3(0.0, 0.0, 0.035)), -0.03);   // in the body
  EXPECT_LT(toy->signedDistance(Vec3(0.0, 0.0, 0.088)), -0.02);   // in the head
  // The segment between two points of the toy leaves it: not convex.
  EXPECT_GT(toy->signedDistance(0.5 * (Vec3(0.052, 0.0, 0.062) + Vec3(0.052, 0.0, 0.018))), 0.0);
}

TEST(ObjectShape, ImportedObjAndPlyCubesMatchTheBox) {
  test::TempDir dir;
  const auto box = makeBox(Vec3(0.02, 0.02, 0.02), 0.0);
  const Vec3 corners[8] = {{-20, -20, -20}, {20, -20, -20}, {20, 20, -20}, {-20, 20, -20},
                           {-20, -20, 20},  {20, -20, 20},  {20, 20, 20},  {-20, 20, 20}};
  const int faces[12][3] = {{0, 2, 1}, {0, 3, 2}, {4, 5, 6}, {4, 6, 7}, {0, 1, 5}, {0, 5, 4},
                            {2, 3, 7}, {2, 7, 6}, {1, 2, 6}, {1, 6, 5}, {0, 4, 7}, {0, 7, 3}};
  {
    std::ofstream obj(dir / "cube.obj");
    for (const auto& c : corners) obj << "v " << c.x() << " " << c.y() << " " << c.z() << "\n";
    for (const auto& f : faces) obj << "f " << f[0] + 1 << " " << f[1] + 1 << " " << f[2] + 1 << "\n";
    std::ofstream ply(dir / "cube.ply");
    ply << "ply\nformat ascii 1.0\nelement vertex 8\nproperty float x\nproperty float y\nproperty float z\n"
           "element face 12\nproperty list uchar int vertex_indices\nend_header\n";
    for (const auto& c : corners) ply << c.x() << " " << c.y() << " " << c.z() << "\n";
    for (const auto& f : faces) ply << "3 " << f[0] << " " << f[1] << " " << f[2] << "\n";
  }
  for (const char* file : {"cube.obj", "cube.ply"}) {
    const auto shape = makeMeshShape(loadTriangleMesh(dir / file, 0.001), file);
    ASSERT_EQ(shape->mesh().faces.size(), 12u) << file;
    for (const Vec3& p : {Vec3(0.03, 0, 0), Vec3(0, 0.005, 0.001), Vec3(0.025, 0.03, -0.01), Vec3(0.0, 0.0, -0.019)})
      EXPECT_NEAR(shape->signedDistance(p), box->signedDistance(p), 1e-6) << file << " at " << p.transpose();
  }
}

// A 12-face CAD cube split until no edge is longer than 3 mm: the same closed surface (same enclosed
// volume, every vertex on the cube), and the vertex cap stops the splitting.
TEST(TriangleMesh, SubdivisionKeepsTheSurfaceAndShortensTheEdges) {
  const auto box = makeBox(Vec3(0.02, 0.02, 0.02), 0.0);
  TriangleMesh cube;
  for (const Vec3& c : {Vec3(-1, -1, -1), Vec3(1, -1, -1), Vec3(1, 1, -1), Vec3(-1, 1, -1), Vec3(-1, -1, 1), Vec3(1, -1, 1),
                        Vec3(1, 1, 1), Vec3(-1, 1, 1)})
    cube.vertices.push_back(0.02 * c);
  cube.faces = {{0, 2, 1}, {0, 3, 2}, {4, 5, 6}, {4, 6, 7}, {0, 1, 5}, {0, 5, 4},
                {2, 3, 7}, {2, 7, 6}, {1, 2, 6}, {1, 6, 5}, {0, 4, 7}, {0, 7, 3}};
  const TriangleMesh fine = subdivideToEdgeLength(cube, 0.003);
  double longest = 0.0;
  for (const auto& f : fine.faces)
    for (int k = 0; k < 3; ++k) longest = std::max(longest, (fine.vertices[f[k]] - fine.vertices[f[(k + 1) % 3]]).norm());
  EXPECT_LE(longest, 0.003);
  EXPECT_NEAR(enclosedVolume(fine), enclosedVolume(cube), 1e-12);
  for (const Vec3& v : fine.vertices) EXPECT_NEAR(box->signedDistance(v), 0.0, 1e-12);
  EXPECT_EQ(fine.vertices.size() + fine.faces.size() / 2, 2u + fine.faces.size());  // Euler: closed genus 0
  const TriangleMesh capped = subdivideToEdgeLength(cube, 0.003, 100);
  EXPECT_LE(capped.vertices.size(), 100u);
  EXPECT_THROW(subdivideToEdgeLength(cube, 0.0), InputError);
}

TEST(ObjectShape, BadMeshFilesGiveClearErrors) {
  test::TempDir dir;
  EXPECT_THROW(loadTriangleMesh(dir / "absent.ply"), InputError);
  test::writeTextFile(dir / "garbage.ply", "ply\nthis is not a header\n");
  try {
    loadTriangleMesh(dir / "garbage.ply");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("garbage.ply"), std::string::npos);
  }
  test::writeTextFile(dir / "empty.obj", "# nothing\nv 0 0 0\n");
  EXPECT_THROW(loadTriangleMesh(dir / "empty.obj"), InputError);
  test::writeTextFile(dir / "mesh.stl", "solid x\n");
  EXPECT_THROW(loadTriangleMesh(dir / "mesh.stl"), InputError);
  EXPECT_THROW(makeObjectByName("teapot"), InputError);
}

TEST(MassProperties, HollowInertiaOfEq4) {
  // Six unit-mass-share vertices at +-a on the axes: I = m/6 (6 a^2 I - 2 a^2 I) = (2/3) m a^2 I.
  const double a = 0.05, m = 0.2;
  const std::vector<Vec3> vertices = {{a, 0, 0}, {-a, 0, 0}, {0, a, 0}, {0, -a, 0}, {0, 0, a}, {0, 0, -a}};
  const MassProperties props = hollowMassProperties(vertices, m);
  EXPECT_TRUE(props.centre_of_mass.isZero(1e-15));
  EXPECT_TRUE(props.inertia.isApprox((2.0 / 3.0) * m * a * a * Eigen::Matrix3d::Identity(), 1e-12));
  // A thin spherical shell tends to (2/3) m r^2 on a dense mesh.
  const MassProperties box = hollowMassProperties(makeBox(Vec3(0.04, 0.04, 0.04), 0.0)->mesh().vertices, m);
  EXPECT_NEAR(box.inertia(0, 0), box.inertia(1, 1), 1e-9);
  EXPECT_NEAR(box.inertia(0, 1), 0.0, 1e-9);
  EXPECT_THROW(hollowMassProperties({}, m), InputError);
  EXPECT_THROW(hollowMassProperties(vertices, -1.0), InputError);
}

}  // namespace
}  // namespace hoi
