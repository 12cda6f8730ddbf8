#include "object/triangle_mesh_distance.h"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <map>
#include <utility>

namespace hoi {
namespace {

using Vec3 = Eigen::Vector3d;

constexpr int kLeafFaces = 4;

// Squared distance from p to the box [lo, hi] (0 inside).
double squaredDistanceToBox(const Vec3& p, const Vec3& lo, const Vec3& hi) {
  const Vec3 below = (lo - p).cwiseMax(0.0);
  const Vec3 above = (p - hi).cwiseMax(0.0);
  return below.squaredNorm() + above.squaredNorm();
}

// Interior angle of a triangle at `at`, between the edges to u and w.
double cornerAngle(const Vec3& at, const Vec3& u, const Vec3& w) {
  const Vec3 e1 = u - at, e2 = w - at;
  return std::atan2(e1.cross(e2).norm(), e1.dot(e2));
}

// Whether two connected parts of the mesh have overlapping bounding boxes (so that one may lie in
// or cross the other, where the nearest face's pseudo-normal can point the wrong way).
bool connectedPartsMayOverlap(const std::vector<Vec3>& vertices, const std::vector<std::array<int, 3>>& faces) {
  std::vector<int> parent(vertices.size());
  for (size_t v = 0; v < parent.size(); ++v) parent[v] = static_cast<int>(v);
  auto root = [&](int v) {
    while (parent[v] != v) v = parent[v] = parent[parent[v]];
    return v;
  };
  for (const auto& f : faces) {
    parent[root(f[1])] = root(f[0]);
    parent[root(f[2])] = root(f[0]);
  }
  std::map<int, std::pair<Vec3, Vec3>> boxes;  // part root -> (lo, hi)
  for (const auto& f : faces)
    for (const int v : f) {
      const auto [it, inserted] = boxes.try_emplace(root(v), vertices[v], vertices[v]);
      it->second.first = it->second.first.cwiseMin(vertices[v]);
      it->second.second = it->second.second.cwiseMax(vertices[v]);
    }
  for (auto a = boxes.begin(); a != boxes.end(); ++a)
    for (auto b = std::next(a); b != boxes.end(); ++b)
      if ((a->second.first.array() <= b->second.second.array()).all() &&
          (b->second.first.array() <= a->second.second.array()).all())
        return true;
  return false;
}

}  // namespace

bool hasClosedConsistentSurface(const TriangleMesh& mesh) {
  std::map<std::pair<int, int>, int> directed_uses;
  for (const auto& face : mesh.faces)
    for (int k = 0; k < 3; ++k) ++directed_uses[{face[k], face[(k + 1) % 3]}];
  for (const auto& [edge, uses] : directed_uses) {
    const auto reverse = directed_uses.find({edge.second, edge.first});
    if (uses != 1 || reverse == directed_uses.end() || reverse->second != 1) return false;
  }
  return !connectedPartsMayOverlap(mesh.vertices, mesh.faces);
}

TrianglePoint closestPointOnTriangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return {a, TriangleFeature::kVertexA};
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return {b, TriangleFeature::kVertexB};
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return {a + d1 / (d1 - d3) * ab, TriangleFeature::kEdgeAB};
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return {c, TriangleFeature::kVertexC};
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return {a + d2 / (d2 - d6) * ac, TriangleFeature::kEdgeCA};
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
    return {b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b), TriangleFeature::kEdgeBC};
  const double denom = 1.0 / (va + vb + vc);
  return {a + ab * (vb * denom) + ac * (vc * denom), TriangleFeature::kInterior};
}

TriangleMeshDistance::TriangleMeshDistance(const TriangleMesh& mesh, const std::string& source,
                                           std::optional<bool> closed_surface)
    : vertices_(mesh.vertices), faces_(mesh.faces) {
  mesh.validate(source);
  const int face_count = static_cast<int>(faces_.size());

  // Pseudo-normals: a face's own, an edge's the sum of its two faces' (each at angle pi), a
  // vertex's the angle-weighted sum of its faces'.
  face_normals_.resize(face_count);
  face_edges_.resize(face_count);
  vertex_normals_.assign(vertices_.size(), Vec3::Zero());
  std::map<std::pair<int, int>, int> edge_index;
  for (int f = 0; f < face_count; ++f) {
    const auto& face = faces_[f];
    const Vec3 &a = vertices_[face[0]], &b = vertices_[face[1]], &c = vertices_[face[2]];
    const Vec3 cross = (b - a).cross(c - a);
    const double area2 = cross.norm();
    face_normals_[f] = area2 > 0 ? Vec3(cross / area2) : Vec3::Zero();
    vertex_normals_[face[0]] += cornerAngle(a, b, c) * face_normals_[f];
    vertex_normals_[face[1]] += cornerAngle(b, c, a) * face_normals_[f];
    vertex_normals_[face[2]] += cornerAngle(c, a, b) * face_normals_[f];
    for (int k = 0; k < 3; ++k) {
      const int u = face[k], w = face[(k + 1) % 3];
      const auto key = std::minmax(u, w);
      const auto [it, inserted] = edge_index.try_emplace(key, static_cast<int>(edge_normals_.size()));
      if (inserted) edge_normals_.push_back(Vec3::Zero());
      edge_normals_[it->second] += face_normals_[f];
      face_edges_[f][k] = it->second;
    }
  }
  pseudo_normal_sign_ = closed_surface ? *closed_surface : hasClosedConsistentSurface(mesh);

  std::vector<Vec3> centroids(face_count);
  for (int f = 0; f < face_count; ++f)
    centroids[f] = (vertices_[faces_[f][0]] + vertices_[faces_[f][1]] + vertices_[faces_[f][2]]) / 3.0;
  order_.resize(face_count);
  for (int f = 0; f < face_count; ++f) order_[f] = f;
  nodes_.reserve(2 * (face_count / kLeafFaces + 1));
  build(0, face_count, centroids);
}

int TriangleMeshDistance::build(int first, int count, const std::vector<Vec3>& centroids) {
  const int index = static_cast<int>(nodes_.size());
  nodes_.emplace_back();
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  Vec3 centre_lo = lo, centre_hi = hi;
  for (int i = first; i < first + count; ++i) {
    for (const int v : faces_[order_[i]]) {
      lo = lo.cwiseMin(vertices_[v]);
      hi = hi.cwiseMax(vertices_[v]);
    }
    centre_lo = centre_lo.cwiseMin(centroids[order_[i]]);
    centre_hi = centre_hi.cwiseMax(centroids[order_[i]]);
  }
  nodes_[index].lo = lo;
  nodes_[index].hi = hi;
  if (count <= kLeafFaces) {
    nodes_[index].first = first;
    nodes_[index].count = count;
    return index;
  }
  // Median split along the longest extent of the face centres.
  int axis = 0;
  (centre_hi - centre_lo).maxCoeff(&axis);
  const int half = count / 2;
  std::nth_element(order_.begin() + first, order_.begin() + first + half, order_.begin() + first + count,
                   [&](int f, int g) { return centroids[f][axis] < centroids[g][axis]; });
  const int left = build(first, half, centroids);
  const int right = build(first + half, count - half, centroids);
  nodes_[index].left = left;
  nodes_[index].right = right;
  return index;
}

TriangleMeshDistance::Nearest TriangleMeshDistance::nearest(const Vec3& p) const {
  double best = std::numeric_limits<double>::infinity();
  Nearest out;
  int stack[128];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& node = nodes_[stack[--top]];
    if (squaredDistanceToBox(p, node.lo, node.hi) >= best) continue;
    if (node.left < 0) {
      for (int i = node.first; i < node.first + node.count; ++i) {
        const auto& face = faces_[order_[i]];
        const TrianglePoint q = closestPointOnTriangle(p, vertices_[face[0]], vertices_[face[1]], vertices_[face[2]]);
        const double d2 = (p - q.point).squaredNorm();
        if (d2 < best) {
          best = d2;
          out.point = q.point;
          out.face = order_[i];
          out.feature = q.feature;
        }
      }
      continue;
    }
    // The nearer child last, so that it is searched first and tightens the bound.
    const Node &l = nodes_[node.left], &r = nodes_[node.right];
    const bool left_nearer = squaredDistanceToBox(p, l.lo, l.hi) <= squaredDistanceToBox(p, r.lo, r.hi);
    stack[top++] = left_nearer ? node.right : node.left;
    stack[top++] = left_nearer ? node.left : node.right;
  }
  out.distance = std::sqrt(best);
  return out;
}

double TriangleMeshDistance::signedDistance(const Vec3& p) const {
  const Nearest n = nearest(p);
  if (n.face < 0) return n.distance;  // p not finite: no face is nearer than infinity
  if (n.distance == 0.0) return 0.0;
  if (!pseudo_normal_sign_) return windingNumber(p) > 0.5 ? -n.distance : n.distance;
  const auto& face = faces_[n.face];
  Vec3 pseudo_normal;
  switch (n.feature) {
    case TriangleFeature::kVertexA: pseudo_normal = vertex_normals_[face[0]]; break;
    case TriangleFeature::kVertexB: pseudo_normal = vertex_normals_[face[1]]; break;
    case TriangleFeature::kVertexC: pseudo_normal = vertex_normals_[face[2]]; break;
    case TriangleFeature::kEdgeAB: pseudo_normal = edge_normals_[face_edges_[n.face][0]]; break;
    case TriangleFeature::kEdgeBC: pseudo_normal = edge_normals_[face_edges_[n.face][1]]; break;
    case TriangleFeature::kEdgeCA: pseudo_normal = edge_normals_[face_edges_[n.face][2]]; break;
    default: pseudo_normal = face_normals_[n.face]; break;
  }
  return (p - n.point).dot(pseudo_normal) < 0.0 ? -n.distance : n.distance;
}

double TriangleMeshDistance::windingNumber(const Vec3& p) const {
  double solid_angle = 0.0;
  for (const auto& f : faces_) {
    // Solid angle of the triangle seen from p (Van Oosterom and Strackee).
    const Vec3 ra = vertices_[f[0]] - p, rb = vertices_[f[1]] - p, rc = vertices_[f[2]] - p;
    const double la = ra.norm(), lb = rb.norm(), lc = rc.norm();
    const double numerator = ra.dot(rb.cross(rc));
    const double denominator = la * lb * lc + ra.dot(rb) * lc + rb.dot(rc) * la + rc.dot(ra) * lb;
    solid_angle += 2.0 * std::atan2(numerator, denominator);
  }
  return solid_angle / (4.0 * M_PI);
}

}  // namespace hoi
