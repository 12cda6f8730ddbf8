#include "object/deformation_graph.h"

#include <algorithm>
#include <cmath>
#include <unordered_map>
#include <Eigen/Cholesky>
#include <Eigen/Geometry>

#include "base/error.h"
#include "base/option_fields.h"
#include "base/state_stream.h"

namespace hoi {

void NonRigidOptions::validate() const { checkOptionRanges(*this); }

namespace {

constexpr int kCellBias = 1 << 20;
// The blend's weight sum below which the deformation fades to none: one node one spacing away.
const double kFullBlendWeight = std::exp(-0.5);

long long packCell(const Eigen::Vector3i& c) {
  return (static_cast<long long>(c.x() + kCellBias) << 42) | (static_cast<long long>(c.y() + kCellBias) << 21) |
         static_cast<long long>(c.z() + kCellBias);
}

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

Eigen::Matrix3d rotationFromVector(const Eigen::Vector3d& w) {
  const double angle = w.norm();
  if (angle < 1e-12) return Eigen::Matrix3d::Identity() + skew(w);
  return Eigen::AngleAxisd(angle, w / angle).toRotationMatrix();
}

// The nearest of some points within one distance.
class PointGrid {
 public:
  PointGrid(const std::vector<Eigen::Vector3f>& points, double reach_m) : reach_(reach_m) {
    points_.reserve(points.size());
    for (const Eigen::Vector3f& p : points) points_.push_back(p.allFinite() ? Eigen::Vector3d(p.cast<double>()) : Eigen::Vector3d::Constant(1e30));
    index_.build(points_, reach_m);
  }
  int nearest(const Eigen::Vector3d& x) const {
    int best = -1;
    double best_d2 = reach_ * reach_;
    index_.visitNear(x, [&](int i) {
      const double d2 = (points_[i] - x).squaredNorm();
      if (d2 < best_d2) best_d2 = d2, best = i;
    });
    return best;
  }

 private:
  std::vector<Eigen::Vector3d> points_;
  double reach_;
  CellIndex index_;
};

}  // namespace

DeformationGraph::DeformationGraph(const std::vector<Eigen::Vector3d>& surface_points, const NonRigidOptions& options)
    : options_(options) {
  options_.validate();
  extend(surface_points);
}

NonRigidOptions DeformationSnapshot::blendOptions(const std::string& where) const {
  NonRigidOptions options;
  options.node_spacing_m = node_spacing_m;
  options.node_neighbours = node_neighbours;
  options.graph_neighbours = graph_neighbours;
  try {
    options.validate();
  } catch (const InputError& e) {
    throw InputError(where + " (" + e.where() + ")", e.problem(), "write the deformation as hoi run does (docs/formats.md)");
  }
  return options;
}

DeformationGraph::DeformationGraph(const DeformationSnapshot& snapshot, const std::string& where)
    : options_(snapshot.blendOptions(where)) {
  nodes_ = snapshot.nodes;
  for (size_t j = 0; j < nodes_.size(); ++j) {
    DeformationNode& g = nodes_[j];
    const bool rotation_ok = g.rotation.allFinite() && (g.rotation.transpose() * g.rotation - Eigen::Matrix3d::Identity()).norm() < 1e-4 &&
                             g.rotation.determinant() > 0.0;
    if (!g.position.allFinite() || !g.translation.allFinite() || !rotation_ok)
      throw InputError(where + ": nodes[" + std::to_string(j) + "]", "is not a finite node with a rotation",
                       "write the deformation as hoi run does (docs/formats.md)");
    g.neighbours.clear();
  }
  rebuildIndex();
  connect();
}

DeformationSnapshot DeformationGraph::snapshot() const {
  DeformationSnapshot s;
  s.node_spacing_m = options_.node_spacing_m;
  s.node_neighbours = options_.node_neighbours;
  s.graph_neighbours = options_.graph_neighbours;
  s.nodes.reserve(nodes_.size());
  for (const DeformationNode& g : nodes_) {
    s.nodes.push_back(g);
    s.nodes.back().neighbours.clear();
  }
  return s;
}

void CellIndex::build(const std::vector<Eigen::Vector3d>& points, double cell_m) {
  start_.clear();
  members_.clear();
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = -lo;
  for (const Eigen::Vector3d& p : points)
    if (p.allFinite() && p.cwiseAbs().maxCoeff() < 1e6) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  if (!(lo.x() <= hi.x())) return;
  origin_ = lo;
  cell_ = cell_m;
  const Eigen::Vector3d extent = hi - lo;
  while (((extent / cell_).array() + 1.0).prod() > 2e6) cell_ *= 2.0;
  size_ = (extent / cell_).array().floor().cast<int>() + 1;
  std::vector<int> cell_of(points.size(), -1);
  start_.assign(static_cast<size_t>(size_.prod()) + 1, 0);
  for (size_t i = 0; i < points.size(); ++i) {
    if (!points[i].allFinite() || points[i].cwiseAbs().maxCoeff() >= 1e6) continue;
    const Eigen::Vector3i c = cellOf(points[i]).cwiseMax(0).cwiseMin(size_ - Eigen::Vector3i::Ones());
    cell_of[i] = c.x() + size_.x() * (c.y() + size_.y() * c.z());
    ++start_[cell_of[i] + 1];
  }
  for (size_t c = 1; c < start_.size(); ++c) start_[c] += start_[c - 1];
  members_.resize(start_.back());
  std::vector<int> fill(start_.begin(), start_.end() - 1);
  for (size_t i = 0; i < points.size(); ++i)
    if (cell_of[i] >= 0) members_[fill[cell_of[i]]++] = static_cast<int>(i);
}

void DeformationGraph::rebuildIndex() {
  std::vector<Eigen::Vector3d> positions;
  positions.reserve(nodes_.size());
  for (const DeformationNode& g : nodes_) positions.push_back(g.position);
  index_.build(positions, 2.0 * options_.node_spacing_m);
}

void DeformationGraph::addNode(const Eigen::Vector3d& position) {
  DeformationNode node;
  node.position = position;
  if (!nodes_.empty()) {
    // The new node continues the deformation around it: D near g is R (x - g) + g + t.
    const NodeBlend b = blend(position);
    if (b.count > 0) {
      int nearest = 0;
      for (int i = 1; i < b.count; ++i)
        if (b.weight[i] > b.weight[nearest]) nearest = i;
      node.rotation = nodes_[b.node[nearest]].rotation;
      node.translation = warp(position, b) - position;
    }
  }
  nodes_.push_back(std::move(node));
}

int DeformationGraph::extend(const std::vector<Eigen::Vector3d>& surface_points) {
  const double spacing2 = options_.node_spacing_m * options_.node_spacing_m;
  const int before = nodeCount();
  // Nodes added in this pass, by a grid of one spacing (the index of the blend is rebuilt after).
  std::unordered_multimap<long long, int> added;
  auto nearNew = [&](const Eigen::Vector3d& x) {
    const Eigen::Vector3i c = (x / options_.node_spacing_m).array().floor().cast<int>();
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const auto [first, last] = added.equal_range(packCell(c + Eigen::Vector3i(dx, dy, dz)));
          for (auto it = first; it != last; ++it)
            if ((nodes_[it->second].position - x).squaredNorm() < spacing2) return true;
        }
    return false;
  };
  auto nearOld = [&](const Eigen::Vector3d& x) {
    bool near = false;
    index_.visitNear(x, [&](int j) { near = near || (nodes_[j].position - x).squaredNorm() < spacing2; });
    return near;
  };
  for (const Eigen::Vector3d& p : surface_points) {
    if (!p.allFinite() || nearOld(p) || nearNew(p)) continue;
    addNode(p);
    added.insert({packCell((p / options_.node_spacing_m).array().floor().cast<int>()), nodeCount() - 1});
  }
  if (nodeCount() != before) {
    rebuildIndex();
    connect();
  }
  return nodeCount() - before;
}

void DeformationGraph::connect() {
  const int n = nodeCount(), k = std::min(options_.graph_neighbours, n - 1);
  std::vector<std::pair<double, int>> by_distance;
  for (int j = 0; j < n; ++j) {
    by_distance.clear();
    for (int i = 0; i < n; ++i)
      if (i != j) by_distance.push_back({(nodes_[i].position - nodes_[j].position).squaredNorm(), i});
    std::partial_sort(by_distance.begin(), by_distance.begin() + k, by_distance.end());
    nodes_[j].neighbours.clear();
    for (int i = 0; i < k; ++i) nodes_[j].neighbours.push_back(by_distance[i].second);
  }
}

NodeBlend DeformationGraph::blend(const Eigen::Vector3d& x) const {
  NodeBlend b;
  if (nodes_.empty()) return b;
  const double s = options_.node_spacing_m, reach2 = 4.0 * s * s;
  std::array<std::pair<double, int>, NodeBlend::kMaxNodes> best;
  const int keep = std::min(options_.node_neighbours, NodeBlend::kMaxNodes);
  index_.visitNear(x, [&](int j) {
    const double d2 = (nodes_[j].position - x).squaredNorm();
    if (d2 >= reach2) return;
    if (b.count < keep) {
      best[b.count++] = {d2, j};
    } else {
      auto worst = std::max_element(best.begin(), best.begin() + keep);
      if (d2 < worst->first) *worst = {d2, j};
    }
  });
  double sum = 0.0;
  for (int i = 0; i < b.count; ++i) {
    b.node[i] = best[i].second;
    b.weight[i] = std::exp(-best[i].first / (2.0 * s * s));
    sum += b.weight[i];
  }
  const double norm = std::max(sum, kFullBlendWeight);
  for (int i = 0; i < b.count; ++i) b.weight[i] /= norm;
  return b;
}

Eigen::Vector3d DeformationGraph::warp(const Eigen::Vector3d& x) const { return warp(x, blend(x)); }

Eigen::Vector3d DeformationGraph::warp(const Eigen::Vector3d& x, const NodeBlend& b) const {
  Eigen::Vector3d y = x;
  for (int i = 0; i < b.count; ++i) {
    const DeformationNode& g = nodes_[b.node[i]];
    y += b.weight[i] * (g.rotation * (x - g.position) + g.position + g.translation - x);
  }
  return y;
}

Eigen::Vector3d DeformationGraph::warpNormal(const Eigen::Vector3d& n, const NodeBlend& b) const {
  Eigen::Vector3d m = n;
  for (int i = 0; i < b.count; ++i) m += b.weight[i] * (nodes_[b.node[i]].rotation * n - n);
  const double length = m.norm();
  return length > 1e-12 ? Eigen::Vector3d(m / length) : n;
}

std::vector<NodeBlend> DeformationGraph::blends(const std::vector<Eigen::Vector3d>& points) const {
  std::vector<NodeBlend> out(points.size());
  for (size_t i = 0; i < points.size(); ++i) out[i] = blend(points[i]);
  return out;
}

TriangleMesh DeformationGraph::warpMesh(const TriangleMesh& mesh) const { return warpMesh(mesh, blends(mesh.vertices)); }

TriangleMesh DeformationGraph::warpMesh(const TriangleMesh& mesh, const std::vector<NodeBlend>& vertex_blends) const {
  if (vertex_blends.size() != mesh.vertices.size())
    throw InputError("the deformed mesh", "has " + std::to_string(mesh.vertices.size()) + " vertices but " +
                                              std::to_string(vertex_blends.size()) + " blends");
  TriangleMesh out = mesh;
  for (size_t i = 0; i < out.vertices.size(); ++i) out.vertices[i] = warp(mesh.vertices[i], vertex_blends[i]);
  return out;
}

Eigen::Vector3d DeformationGraph::motionSince(const std::vector<DeformationNode>& before, const Eigen::Vector3d& y) const {
  const NodeBlend b = blend(y);
  Eigen::Vector3d motion = Eigen::Vector3d::Zero();
  for (int i = 0; i < b.count; ++i) {
    const int j = b.node[i];
    if (j >= static_cast<int>(before.size())) continue;
    const DeformationNode& now = nodes_[j];
    const DeformationNode& then = before[j];
    motion += b.weight[i] * ((now.rotation - then.rotation) * (y - now.position) + now.translation - then.translation);
  }
  return motion;
}

double DeformationGraph::maxNodeDisplacementM() const {
  double largest = 0.0;
  for (const DeformationNode& g : nodes_) largest = std::max(largest, g.translation.norm());
  return largest;
}

void DeformationGraph::resetDeformation() {
  for (DeformationNode& g : nodes_) g.rotation.setIdentity(), g.translation.setZero();
}

Eigen::Isometry3d DeformationGraph::removeRigidPart() {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  if (nodes_.size() < 3) return T;
  Eigen::Matrix3Xd from(3, nodes_.size()), to(3, nodes_.size());
  for (size_t j = 0; j < nodes_.size(); ++j) {
    from.col(j) = nodes_[j].position;
    to.col(j) = nodes_[j].position + nodes_[j].translation;
  }
  T.matrix() = Eigen::umeyama(from, to, false);
  if (!T.matrix().allFinite()) return Eigen::Isometry3d::Identity();
  const Eigen::Isometry3d inverse = T.inverse();
  for (DeformationNode& g : nodes_) {
    g.rotation = inverse.linear() * g.rotation;
    g.translation = inverse * (g.position + g.translation) - g.position;
  }
  return T;
}

void DeformationGraph::saveState(StateWriter& out) const {
  out.write(static_cast<std::uint64_t>(nodes_.size()));
  for (const DeformationNode& g : nodes_) {
    out.write(g.position);
    out.write(g.rotation);
    out.write(g.translation);
    out.write(g.neighbours);
  }
}

void DeformationGraph::restoreState(StateReader& in) {
  std::uint64_t count = 0;
  in.read(count);
  if (count > 10000000) in.corrupt("the deformation graph's node count");
  nodes_.assign(count, DeformationNode{});
  for (DeformationNode& g : nodes_) {
    in.read(g.position);
    in.read(g.rotation);
    in.read(g.translation);
    in.read(g.neighbours);
    const bool rotation_ok = g.rotation.allFinite() && (g.rotation.transpose() * g.rotation - Eigen::Matrix3d::Identity()).norm() < 1e-6;
    if (!g.position.allFinite() || !g.translation.allFinite() || !rotation_ok) in.corrupt("a deformation graph node");
    for (int k : g.neighbours)
      if (k < 0 || k >= static_cast<int>(count)) in.corrupt("a deformation graph edge");
  }
  rebuildIndex();
}

void sampleMeshVertices(const TriangleMesh& mesh, int count, std::vector<Eigen::Vector3d>* points,
                        std::vector<Eigen::Vector3d>* normals) {
  points->clear();
  normals->clear();
  if (mesh.vertices.empty() || count <= 0) return;
  const std::vector<Eigen::Vector3d> vertex_normals = mesh.vertexNormals();
  const double stride = std::max(1.0, double(mesh.vertices.size()) / count);
  for (double i = 0.0; i < double(mesh.vertices.size()); i += stride) {
    const size_t v = static_cast<size_t>(i);
    points->push_back(mesh.vertices[v]);
    normals->push_back(vertex_normals[v]);
  }
}

namespace {

// dD(x)/d(dtheta_j, dt_j) = w_j [ -[R_j (x - g_j)]x, I ] for each node j of x's blend, with
// R_j <- exp([dtheta]) R_j and t_j <- t_j + dt (canonical frame).
using SampleJacobian = std::array<Eigen::Matrix<double, 3, 6>, NodeBlend::kMaxNodes>;
SampleJacobian sampleJacobian(const DeformationGraph& graph, const Eigen::Vector3d& x, const NodeBlend& b) {
  SampleJacobian J;
  for (int i = 0; i < b.count; ++i) {
    const DeformationNode& node = graph.nodes()[b.node[i]];
    J[i] << -b.weight[i] * skew(node.rotation * (x - node.position)), b.weight[i] * Eigen::Matrix3d::Identity();
  }
  return J;
}

// The block-sparse normal equations H dx = -gradient over 6 unknowns a node, on a pattern fixed for
// one solve (the pairs of nodes some residual couples).
class BlockNormalEquations {
 public:
  BlockNormalEquations(int nodes, const std::vector<std::pair<int, int>>& pairs) : nodes_(nodes) {
    // Each node's row of the upper triangle, (j, j) first, sorted: per-row lists are short.
    std::vector<std::vector<int>> rows(nodes);
    for (int j = 0; j < nodes; ++j) rows[j].push_back(j);
    for (auto [i, j] : pairs) {
      if (i > j) std::swap(i, j);
      if (i != j) rows[i].push_back(j);
    }
    for (int i = 0; i < nodes; ++i) {
      std::sort(rows[i].begin(), rows[i].end());
      rows[i].erase(std::unique(rows[i].begin(), rows[i].end()), rows[i].end());
      diagonal_.push_back(static_cast<int>(pairs_.size()));
      for (int j : rows[i]) pairs_.push_back({i, j});
    }
    blocks_.resize(pairs_.size());
    gradient_.resize(6 * nodes);
  }
  void clear() {
    for (auto& b : blocks_) b.setZero();
    gradient_.setZero();
  }
  Eigen::Matrix<double, 6, 6>& block(int i, int j) {
    if (i > j) std::swap(i, j);
    // pairs_ is sorted, so node i's pairs are the run from diagonal_[i], (i, i) first.
    int p = diagonal_[i];
    while (pairs_[p].second != j) ++p;
    return blocks_[p];
  }
  // One sample's residuals: J_a^T M J_b on the blocks of its nodes a, b and J_a^T v on the gradient.
  void addSample(const SampleJacobian& J, const NodeBlend& blend, const Eigen::Matrix3d& M, const Eigen::Vector3d& v) {
    for (int a = 0; a < blend.count; ++a) {
      gradient_.segment<6>(6 * blend.node[a]).noalias() += J[a].transpose() * v;
      const Eigen::Matrix<double, 6, 3> JtM = J[a].transpose() * M;
      for (int b = 0; b < blend.count; ++b) {
        if (blend.node[a] > blend.node[b]) continue;
        block(blend.node[a], blend.node[b]).noalias() += JtM * J[b];
      }
    }
  }
  // E_rest of node j: residuals s * log(R_j) (Jacobian s I, to first order) and t_j (I).
  void addRest(int j, const Eigen::Vector3d& turn_m, const Eigen::Vector3d& translation, double spacing, double weight) {
    gradient_.segment<3>(6 * j) += weight * spacing * turn_m;
    gradient_.segment<3>(6 * j + 3) += weight * translation;
    Eigen::Matrix<double, 6, 6>& b = block(j, j);
    b.diagonal().head<3>().array() += weight * spacing * spacing;
    b.diagonal().tail<3>().array() += weight;
  }
  // An edge residual e (3) with Jacobian blocks A (on node j) and B (on node k).
  void addEdge(int j, int k, const Eigen::Matrix<double, 3, 6>& A, const Eigen::Matrix<double, 3, 6>& B,
               const Eigen::Vector3d& e, double weight) {
    gradient_.segment<6>(6 * j) += weight * A.transpose() * e;
    gradient_.segment<6>(6 * k) += weight * B.transpose() * e;
    block(j, j).noalias() += weight * A.transpose() * A;
    block(k, k).noalias() += weight * B.transpose() * B;
    if (j < k) block(j, k).noalias() += weight * A.transpose() * B;
    else block(k, j).noalias() += weight * B.transpose() * A;
  }
  // Solves (H + lambda (diag(H) + mean diag)) dx = -gradient by conjugate gradients preconditioned
  // with the inverse 6x6 diagonal blocks (a Gauss-Newton step needs no exact solve, and a sparse
  // Cholesky of the surface's graph fills in fivefold); false when the system is not positive.
  bool solve(double lambda, int max_iterations, Eigen::VectorXd* step) const {
    using Matrix6 = Eigen::Matrix<double, 6, 6>;
    double mean_diagonal = 0.0;
    for (int j = 0; j < nodes_; ++j) mean_diagonal += blocks_[diagonal_[j]].diagonal().sum();
    mean_diagonal /= 6.0 * nodes_;
    if (!(mean_diagonal > 0.0) || !std::isfinite(mean_diagonal)) return false;
    std::vector<Matrix6> damped(nodes_), preconditioner(nodes_);
    for (int j = 0; j < nodes_; ++j) {
      damped[j] = blocks_[diagonal_[j]];
      damped[j].diagonal() += lambda * (damped[j].diagonal().array() + mean_diagonal).matrix();
      Eigen::LLT<Matrix6> llt(damped[j]);
      if (llt.info() != Eigen::Success) return false;
      preconditioner[j] = llt.solve(Matrix6::Identity());
    }
    auto multiply = [&](const Eigen::VectorXd& x, Eigen::VectorXd& y) {
      for (int j = 0; j < nodes_; ++j) y.segment<6>(6 * j).noalias() = damped[j] * x.segment<6>(6 * j);
      for (size_t p = 0; p < pairs_.size(); ++p) {
        const auto [i, j] = pairs_[p];
        if (i == j) continue;
        y.segment<6>(6 * i).noalias() += blocks_[p] * x.segment<6>(6 * j);
        y.segment<6>(6 * j).noalias() += blocks_[p].transpose() * x.segment<6>(6 * i);
      }
    };
    auto precondition = [&](const Eigen::VectorXd& r, Eigen::VectorXd& z) {
      for (int j = 0; j < nodes_; ++j) z.segment<6>(6 * j).noalias() = preconditioner[j] * r.segment<6>(6 * j);
    };
    const int n = 6 * nodes_;
    Eigen::VectorXd x = Eigen::VectorXd::Zero(n), r = -gradient_, z(n), p(n), q(n);
    const double stop = 1e-8 * r.squaredNorm();
    precondition(r, z);
    p = z;
    double rz = r.dot(z);
    for (int k = 0; k < max_iterations && r.squaredNorm() > stop; ++k) {
      multiply(p, q);
      const double curvature = p.dot(q);
      if (!(curvature > 0.0)) return false;
      const double alpha = rz / curvature;
      x += alpha * p;
      r -= alpha * q;
      precondition(r, z);
      const double rz_next = r.dot(z);
      p = z + (rz_next / rz) * p;
      rz = rz_next;
    }
    *step = x;
    return step->allFinite();
  }

 private:
  int nodes_;
  std::vector<std::pair<int, int>> pairs_;
  std::vector<int> diagonal_;  // each node's own block
  std::vector<Eigen::Matrix<double, 6, 6>> blocks_;
  Eigen::VectorXd gradient_;
};

double huberCost(double r, double h) { return std::abs(r) <= h ? r * r : 2.0 * h * std::abs(r) - h * h; }

struct SolveTerms {
  const DeformationGraph& graph;
  const NonRigidInput& input;
  const NonRigidOptions& options;
  const std::vector<NodeBlend>& blends;
  const PointGrid& live;

  // Each sample's data: the nearest object point within max_correspondence_m of the warped sample,
  // for those facing the camera by min_facing_cosine or more (-1: none; grazing samples at the
  // silhouette would take the points behind them). Fixed for one linearisation and the steps tried from it,
  // so that a step cannot lower the energy by carrying samples away from the data.
  std::vector<int> correspondences() const {
    const Eigen::Matrix3d R = input.camera_from_object.linear();
    std::vector<int> pairs(input.model_points.size(), -1);
    if (options.data_weight <= 0.0) return pairs;
    for (size_t i = 0; i < input.model_points.size(); ++i) {
      const NodeBlend& b = blends[i];
      if (b.count == 0) continue;
      const Eigen::Vector3d p = input.camera_from_object * graph.warp(input.model_points[i], b);
      const Eigen::Vector3d n = R * graph.warpNormal(input.model_normals[i], b);
      if (n.dot(p) < -options.min_facing_cosine * p.norm()) pairs[i] = live.nearest(p);  // facing the camera (at the origin)
    }
    return pairs;
  }

  // The energy at the graph's state for the given data pairs; with `equations`, its linearisation.
  double evaluate(const std::vector<int>& pairs, BlockNormalEquations* equations, NonRigidResult* stats) const {
    const Eigen::Matrix3d R = input.camera_from_object.linear();
    const Eigen::Matrix3d Rt = R.transpose();
    // The counts first (each term is normalised by its own), then the sums and the linearisation.
    int data_count = 0, pen_count = 0;
    std::vector<Eigen::Vector3d> warped(input.model_points.size());
    for (size_t i = 0; i < input.model_points.size(); ++i) {
      if (blends[i].count == 0) continue;
      warped[i] = input.camera_from_object * graph.warp(input.model_points[i], blends[i]);
      if (pairs[i] >= 0) ++data_count;
      if (options.penetration_weight > 0.0)
        for (const HandSphereObstacle& s : input.hand_spheres)
          if ((warped[i] - s.centre_camera).squaredNorm() < s.radius_m * s.radius_m) ++pen_count;
    }
    const double data_scale = data_count > 0 ? options.data_weight / data_count : 0.0;
    const double pen_scale = pen_count > 0 ? options.penetration_weight / pen_count : 0.0;
    double data_sum = 0.0, data_sq = 0.0, pen_sum = 0.0;
    for (size_t i = 0; i < input.model_points.size(); ++i) {
      const NodeBlend& b = blends[i];
      if (b.count == 0) continue;
      const Eigen::Vector3d& p = warped[i];
      // For the linearisation: sum_ab J_a^T M J_b and J_a^T v of the sample's residuals, with
      // J_a = dD/d(node a) (sampleJacobian) and M, v in the canonical frame.
      Eigen::Matrix3d M = Eigen::Matrix3d::Zero();
      Eigen::Vector3d v = Eigen::Vector3d::Zero();
      bool linearise = false;
      if (pairs[i] >= 0) {
        const Eigen::Vector3d n = R * graph.warpNormal(input.model_normals[i], b);
        // The point-to-point part holds the surface where the plane leaves it free to slide.
        const Eigen::Vector3d offset = p - input.live_points[pairs[i]].cast<double>();
        const double r = n.dot(offset);
        data_sum += huberCost(r, options.huber_m) + options.point_to_point_weight * offset.squaredNorm();
        data_sq += r * r;
        if (equations) {
          const double w = std::abs(r) <= options.huber_m ? 1.0 : options.huber_m / std::abs(r);
          const Eigen::Vector3d nc = Rt * n;
          M += data_scale * (w * nc * nc.transpose() + options.point_to_point_weight * Eigen::Matrix3d::Identity());
          v += data_scale * (w * r * nc + options.point_to_point_weight * (Rt * offset));
          linearise = true;
        }
      }
      if (pen_scale > 0.0)
        for (const HandSphereObstacle& s : input.hand_spheres) {
          const Eigen::Vector3d offset = p - s.centre_camera;
          const double distance = offset.norm();
          if (distance >= s.radius_m) continue;
          const double e = s.radius_m - distance;  // e = r - |p - c|, de/dp = -u^T
          pen_sum += e * e;
          if (equations && distance > 1e-9) {
            const Eigen::Vector3d u = Rt * (offset / distance);
            M += pen_scale * u * u.transpose();
            v -= pen_scale * e * u;
            linearise = true;
          }
        }
      if (linearise) equations->addSample(sampleJacobian(graph, input.model_points[i], b), b, M, v);
    }
    double energy = data_scale * data_sum + pen_scale * pen_sum;

    // E_rigid: node j's transform applied to neighbour k's position, against k's own.
    int edges = 0;
    for (const DeformationNode& g : graph.nodes()) edges += static_cast<int>(g.neighbours.size());
    const double rigid_scale = edges > 0 ? options.rigidity_weight / edges : 0.0;
    if (rigid_scale > 0.0)
      for (int j = 0; j < graph.nodeCount(); ++j) {
        const DeformationNode& gj = graph.nodes()[j];
        for (int k : gj.neighbours) {
          const DeformationNode& gk = graph.nodes()[k];
          const Eigen::Vector3d arm = gj.rotation * (gk.position - gj.position);
          const Eigen::Vector3d e = arm + gj.position + gj.translation - gk.position - gk.translation;
          energy += rigid_scale * e.squaredNorm();
          if (equations) {
            Eigen::Matrix<double, 3, 6> A, B;
            A << -skew(arm), Eigen::Matrix3d::Identity();
            B << Eigen::Matrix3d::Zero(), -Eigen::Matrix3d::Identity();
            equations->addEdge(j, k, A, B, e, rigid_scale);
          }
        }
      }
    // E_rest: each node's transform against none, its turn measured as the motion of a point one
    // spacing away (m); W_rigid carries the object's rigid motion, D only what bends.
    const double rest_scale = options.rest_weight / graph.nodeCount(), s = options.node_spacing_m;
    if (rest_scale > 0.0)
      for (int j = 0; j < graph.nodeCount(); ++j) {
        const DeformationNode& g = graph.nodes()[j];
        const Eigen::AngleAxisd turn(g.rotation);
        const Eigen::Vector3d w = turn.angle() * turn.axis() * s;
        energy += rest_scale * (g.translation.squaredNorm() + w.squaredNorm());
        if (equations) equations->addRest(j, w, g.translation, s, rest_scale);
      }
    if (stats) {
      stats->correspondences = data_count;
      stats->penetrating = pen_count;
      stats->data_rms_mm = data_count > 0 ? 1000.0 * std::sqrt(data_sq / data_count) : 0.0;
    }
    return energy;
  }
};

}  // namespace

NonRigidResult solveDeformation(DeformationGraph& graph, const NonRigidInput& input, const NonRigidOptions& options) {
  options.validate();
  if (input.model_points.size() != input.model_normals.size())
    throw InputError("the deformation solve", "has " + std::to_string(input.model_points.size()) + " model points but " +
                                                  std::to_string(input.model_normals.size()) + " normals");
  NonRigidResult result;
  if (graph.empty()) return result;
  if (!input.model_blends.empty() && input.model_blends.size() != input.model_points.size())
    throw InputError("the deformation solve", "has " + std::to_string(input.model_points.size()) + " model points but " +
                                                  std::to_string(input.model_blends.size()) + " blends");
  std::vector<NodeBlend> searched;
  if (input.model_blends.empty()) searched = graph.blends(input.model_points);
  const std::vector<NodeBlend>& blends = input.model_blends.empty() ? searched : input.model_blends;
  std::vector<std::pair<int, int>> coupled;
  for (size_t i = 0; i < blends.size(); ++i) {
    for (int a = 0; a < blends[i].count; ++a)
      for (int b = a + 1; b < blends[i].count; ++b) coupled.push_back({blends[i].node[a], blends[i].node[b]});
  }
  for (int j = 0; j < graph.nodeCount(); ++j)
    for (int k : graph.nodes()[j].neighbours) coupled.push_back({j, k});
  const PointGrid live(input.live_points, options.max_correspondence_m);
  const SolveTerms terms{graph, input, options, blends, live};
  BlockNormalEquations equations(graph.nodeCount(), coupled);

  double lambda = options.damping;
  std::vector<int> pairs = terms.correspondences();
  equations.clear();
  double energy = terms.evaluate(pairs, &equations, &result);
  result.energy_before = energy;
  if (result.correspondences == 0 && result.penetrating == 0) {  // nothing to fit: the deformation stays
    result.energy_after = energy;
    result.max_node_displacement_mm = 1000.0 * graph.maxNodeDisplacementM();
    return result;
  }
  std::vector<DeformationNode> saved;
  Eigen::VectorXd step;
  for (int iteration = 0; iteration < options.max_iterations; ++iteration) {
    if (!equations.solve(lambda, options.cg_iterations, &step)) break;
    saved = graph.nodes();
    for (int j = 0; j < graph.nodeCount(); ++j) {
      DeformationNode& g = graph.mutableNodes()[j];
      g.rotation = rotationFromVector(step.segment<3>(6 * j)) * g.rotation;
      g.translation += step.segment<3>(6 * j + 3);
    }
    result.iterations = iteration + 1;
    if (terms.evaluate(pairs, nullptr, nullptr) < energy) {
      lambda = std::max(lambda / 3.0, 1e-9);
      if (step.norm() < 1e-7) break;
      // Relinearise at the new state, with its own correspondences.
      pairs = terms.correspondences();
      equations.clear();
      energy = terms.evaluate(pairs, &equations, nullptr);
    } else {
      graph.mutableNodes() = saved;  // the same linearisation, more damping
      lambda *= 10.0;
      if (step.norm() < 1e-7) break;
    }
  }
  pairs = terms.correspondences();
  result.energy_after = terms.evaluate(pairs, nullptr, &result);
  result.max_node_displacement_mm = 1000.0 * graph.maxNodeDisplacementM();
  return result;
}

}  // namespace hoi
