#include "geometry/triangle_mesh.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "base/error.h"

namespace hoi {

std::vector<Eigen::Vector3d> TriangleMesh::vertexNormals() const {
  std::vector<Eigen::Vector3d> normals(vertices.size(), Eigen::Vector3d::Zero());
  for (const auto& f : faces) {
    const Eigen::Vector3d n = (vertices[f[1]] - vertices[f[0]]).cross(vertices[f[2]] - vertices[f[0]]);
    for (int k = 0; k < 3; ++k) normals[f[k]] += n;  // |n| = twice the area: area weighting
  }
  for (auto& n : normals) {
    const double len = n.norm();
    if (len > 0) n /= len;
  }
  return normals;
}

void TriangleMesh::append(const TriangleMesh& other) {
  const int base = static_cast<int>(vertices.size());
  vertices.insert(vertices.end(), other.vertices.begin(), other.vertices.end());
  for (const auto& f : other.faces) faces.push_back({f[0] + base, f[1] + base, f[2] + base});
}

void TriangleMesh::validate(const std::string& source) const {
  if (faces.empty()) throw InputError(source, "mesh has no triangles");
  for (size_t i = 0; i < vertices.size(); ++i)
    if (!vertices[i].allFinite())
      throw InputError(source, "vertex " + std::to_string(i) + " is NaN or infinite");
  const int n = static_cast<int>(vertices.size());
  for (size_t i = 0; i < faces.size(); ++i)
    for (int k = 0; k < 3; ++k)
      if (faces[i][k] < 0 || faces[i][k] >= n)
        throw InputError(source, "face " + std::to_string(i) + " uses vertex " + std::to_string(faces[i][k]) +
                                     " of " + std::to_string(n));
}

namespace {

// Splits every face into four at its edge midpoints (shared between neighbours, so a closed mesh
// stays closed); `midpoint` places the new vertex of an edge.
template <typename Midpoint>
void splitEveryFace(TriangleMesh& mesh, Midpoint midpoint_of) {
  std::map<std::pair<int, int>, int> midpoints;
  auto midpoint = [&](int a, int b) {
    const auto key = std::minmax(a, b);
    const auto it = midpoints.find(key);
    if (it != midpoints.end()) return it->second;
    mesh.vertices.push_back(midpoint_of(mesh.vertices[a], mesh.vertices[b]));
    return midpoints[key] = static_cast<int>(mesh.vertices.size()) - 1;
  };
  std::vector<std::array<int, 3>> faces;
  faces.reserve(4 * mesh.faces.size());
  for (const auto& f : mesh.faces) {
    const int a = midpoint(f[0], f[1]), b = midpoint(f[1], f[2]), c = midpoint(f[2], f[0]);
    faces.push_back({f[0], a, c});
    faces.push_back({f[1], b, a});
    faces.push_back({f[2], c, b});
    faces.push_back({a, b, c});
  }
  mesh.faces = std::move(faces);
}

double longestEdge(const TriangleMesh& mesh) {
  double longest = 0.0;
  for (const auto& f : mesh.faces)
    for (int k = 0; k < 3; ++k)
      longest = std::max(longest, (mesh.vertices[f[k]] - mesh.vertices[f[(k + 1) % 3]]).norm());
  return longest;
}

}  // namespace

TriangleMesh makeIcosphere(const Eigen::Vector3d& centre, double radius, int subdivisions) {
  TriangleMesh mesh;
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  for (const auto& v : {Eigen::Vector3d(-1, t, 0), Eigen::Vector3d(1, t, 0), Eigen::Vector3d(-1, -t, 0), Eigen::Vector3d(1, -t, 0), Eigen::Vector3d(0, -1, t),
                        Eigen::Vector3d(0, 1, t), Eigen::Vector3d(0, -1, -t), Eigen::Vector3d(0, 1, -t), Eigen::Vector3d(t, 0, -1), Eigen::Vector3d(t, 0, 1),
                        Eigen::Vector3d(-t, 0, -1), Eigen::Vector3d(-t, 0, 1)})
    mesh.vertices.push_back(v.normalized());
  mesh.faces = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
                {3, 8, 9},  {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  for (int s = 0; s < subdivisions; ++s)
    splitEveryFace(mesh, [](const Eigen::Vector3d& a, const Eigen::Vector3d& b) { return Eigen::Vector3d((a + b).normalized()); });
  for (auto& v : mesh.vertices) v = centre + radius * v;
  return mesh;
}

TriangleMesh subdivideToEdgeLength(TriangleMesh mesh, double max_edge_m, size_t max_vertices) {
  if (!(max_edge_m > 0.0)) throw InputError("mesh subdivision", "needs a positive edge length");
  while (longestEdge(mesh) > max_edge_m && mesh.vertices.size() * 4 <= max_vertices)
    splitEveryFace(mesh, [](const Eigen::Vector3d& a, const Eigen::Vector3d& b) { return Eigen::Vector3d(0.5 * (a + b)); });
  return mesh;
}

MassProperties hollowMassProperties(const std::vector<Eigen::Vector3d>& vertices, double mass_kg) {
  if (vertices.empty()) throw InputError("object model", "has no surface vertices", "the model is empty");
  if (!(mass_kg > 0.0) || !std::isfinite(mass_kg)) throw InputError("object.mass_kg", "must be positive");
  MassProperties props;
  props.mass_kg = mass_kg;
  for (const auto& v : vertices) props.centre_of_mass += v;
  props.centre_of_mass /= static_cast<double>(vertices.size());
  for (const auto& v : vertices) {
    const Eigen::Vector3d r = v - props.centre_of_mass;
    props.inertia += r.squaredNorm() * Eigen::Matrix3d::Identity() - r * r.transpose();  // Eq. 4
  }
  props.inertia *= mass_kg / static_cast<double>(vertices.size());
  return props;
}

}  // namespace hoi

namespace hoi {
}  // namespace hoi
