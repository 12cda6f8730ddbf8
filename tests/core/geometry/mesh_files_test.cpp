// geometry/mesh_files.cpp: the project's own PLY and OBJ readers and its PLY writer.
#include <gtest/gtest.h>

#include <cstring>

#include "base/error.h"
#include "core/test_support.h"
#include "geometry/triangle_mesh.h"

namespace hoi {
namespace {

// Runs `load`, expects an InputError whose message holds every fragment.
template <class Load>
void expectRefusal(Load load, std::initializer_list<std::string> fragments) {
  try {
    load();
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    for (const auto& f : fragments) EXPECT_NE(std::string(e.what()).find(f), std::string::npos) << e.what();
  }
}

TriangleMesh square() {
  TriangleMesh mesh;
  mesh.vertices = {{0, 0, 0}, {0.1, 0, 0}, {0.1, 0.1, 0}, {0, 0.1, 0.05}};
  mesh.faces = {{0, 1, 2}, {0, 2, 3}};
  return mesh;
}

TEST(MeshFiles, TheWrittenPlyReadsBackAsFloats) {
  test::TempDir dir;
  saveTriangleMeshPly(square(), dir / "square.ply");
  const TriangleMesh back = loadTriangleMesh(dir / "square.ply");
  ASSERT_EQ(back.vertices.size(), 4u);
  ASSERT_EQ(back.faces, square().faces);
  for (size_t i = 0; i < 4; ++i) EXPECT_LT((back.vertices[i] - square().vertices[i]).norm(), 1e-7);
  EXPECT_THROW(saveTriangleMeshPly(square(), dir / "no" / "such" / "folder.ply"), InputError);
}

TEST(MeshFiles, BigEndianDoublesQuadsAndOtherElementsAreRead) {
  test::TempDir dir;
  std::string ply =
      "ply\nformat binary_big_endian 1.0\ncomment a quad\nelement vertex 4\nproperty double x\nproperty double y\n"
      "property double z\nproperty uchar red\nelement face 1\nproperty list uchar uint vertex_index\n"
      "element camera 1\nproperty float focal\nend_header\n";
  const auto be = [&ply](const void* data, size_t size) {
    const char* bytes = static_cast<const char*>(data);
    for (size_t k = 0; k < size; ++k) ply += bytes[size - 1 - k];
  };
  for (const auto& v : square().vertices) {
    for (int a = 0; a < 3; ++a) be(&v[a], 8);
    ply += '\x07';
  }
  ply += '\x04';
  for (std::uint32_t i : {0u, 1u, 2u, 3u}) be(&i, 4);
  const float focal = 500.0f;
  be(&focal, 4);
  test::writeTextFile(dir / "quad.ply", ply);
  const TriangleMesh mesh = loadTriangleMesh(dir / "quad.ply", 10.0);
  EXPECT_EQ(mesh.faces, square().faces);  // the quad, fan-triangulated
  EXPECT_NEAR(mesh.vertices[3].z(), 0.5, 1e-12);
}

TEST(MeshFiles, APlyThatAnnouncesMoreThanItHoldsIsRefusedBeforeAllocating) {
  test::TempDir dir;
  test::writeTextFile(dir / "bomb.ply",
                      "ply\nformat binary_little_endian 1.0\nelement vertex 10000000000\nproperty float x\n"
                      "property float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\n"
                      "end_header\n");
  expectRefusal([&] { loadTriangleMesh(dir / "bomb.ply"); }, {"bomb.ply", "10000000000 vertex", "0 bytes"});
  test::writeTextFile(dir / "short.ply",
                      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                      "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1\n");
  expectRefusal([&] { loadTriangleMesh(dir / "short.ply"); }, {"short.ply", "ends inside face 0"});
  test::writeTextFile(dir / "index.ply",
                      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                      "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n");
  expectRefusal([&] { loadTriangleMesh(dir / "index.ply"); }, {"index.ply", "face 0 uses vertex 7 of 3"});
  test::writeTextFile(dir / "word.ply",
                      "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\n"
                      "end_header\n0 zero 0\n");
  expectRefusal([&] { loadTriangleMesh(dir / "word.ply"); }, {"word.ply", "vertex 0 y", "not a number"});
}

TEST(MeshFiles, ObjFacesTakeOneBasedNegativeAndSlashedReferences) {
  test::TempDir dir;
  test::writeTextFile(dir / "square.obj",
                      "# square\nv 0 0 0\nv 0.1 0 0\nvt 0 0\nv 0.1 0.1 0\nv 0 0.1 0.05 # the corner\n"
                      "f 1/1 2/1/1 3//1\nf -4 -2 -1\n");
  const TriangleMesh mesh = loadTriangleMesh(dir / "square.obj");
  EXPECT_EQ(mesh.faces, square().faces);
  test::writeTextFile(dir / "zero.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n");
  expectRefusal([&] { loadTriangleMesh(dir / "zero.obj"); }, {"zero.obj: line 4", "not a vertex number"});
  test::writeTextFile(dir / "ahead.obj", "v 0 0 0\nv 1 0 0\nf 1 2 3\nv 0 1 0\n");  // a vertex after its face
  EXPECT_EQ(loadTriangleMesh(dir / "ahead.obj").faces.size(), 1u);
  test::writeTextFile(dir / "beyond.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n");
  expectRefusal([&] { loadTriangleMesh(dir / "beyond.obj"); }, {"beyond.obj", "face 0 uses vertex 3 of 3"});
  test::writeTextFile(dir / "back.obj", "v 0 0 0\nv 1 0 0\nf -1 -2 -3\n");
  expectRefusal([&] { loadTriangleMesh(dir / "back.obj"); }, {"back.obj: line 3", "vertex -3 of 2"});
}

}  // namespace
}  // namespace hoi
