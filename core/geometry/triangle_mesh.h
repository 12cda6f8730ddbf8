#pragma once
// Triangle meshes: import (PLY, OBJ through PCL), normals, and the hollow mass properties of the
// paper (Eq. 4).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

namespace hoi {

struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::array<int, 3>> faces;

  bool empty() const { return faces.empty(); }
  // Area-weighted vertex normals (outward for a consistently wound closed mesh).
  std::vector<Eigen::Vector3d> vertexNormals() const;
  // Appends another mesh (indices shifted).
  void append(const TriangleMesh& other);
  // Throws InputError naming `source` for NaN vertices or out-of-range indices.
  void validate(const std::string& source) const;
};

// A sphere tessellated by subdividing an icosahedron (20 * 4^subdivisions triangles).
TriangleMesh makeIcosphere(const Eigen::Vector3d& centre, double radius, int subdivisions);

// The same surface with every face split into four at its edge midpoints, again, until no edge is
// longer than max_edge_m or the next round would pass max_vertices vertices (a CAD box's 12 faces
// become a surface whose vertices a nearest-vertex distance can use).
TriangleMesh subdivideToEdgeLength(TriangleMesh mesh, double max_edge_m, size_t max_vertices = 400000);

// Reads a PLY (ascii or binary, any scalar types; polygons fan-triangulated) or OBJ file (by
// extension; geometry/mesh_files.cpp). Coordinates are scaled by `scale_to_m` (e.g. 0.001 for
// millimetres). Throws InputError naming the file (and the line or element) when it is missing,
// unreadable, truncated, announces more than it holds, or has no faces.
TriangleMesh loadTriangleMesh(const std::filesystem::path& path, double scale_to_m = 1.0);

// Mass properties of a hollow object (paper Eq. 4): the centre of mass is the mean of the
// surface vertices, I_ab = m / |M| sum_k (|r_k|^2 delta_ab - r_k,a r_k,b), r_k = v_k - c.
struct MassProperties {
  double mass_kg = 0.0;
  Eigen::Vector3d centre_of_mass = Eigen::Vector3d::Zero();  // object frame
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();         // about the centre of mass, object frame
};
MassProperties hollowMassProperties(const std::vector<Eigen::Vector3d>& surface_vertices, double mass_kg);

}  // namespace hoi

namespace hoi {
// Writes a binary PLY (atomically: a temporary renamed over it), coordinates in metres. Throws
// InputError naming the file.
void saveTriangleMeshPly(const TriangleMesh& mesh, const std::filesystem::path& path);
}  // namespace hoi
