#include "object/distance_grid.h"

#include <algorithm>
#include <atomic>
#include <limits>
#include <cmath>

#include "base/error.h"

namespace hoi {
namespace {

class DistanceGridShape : public ObjectShape {
 public:
  DistanceGridShape(std::shared_ptr<const ObjectShape> model, double spacing_m, double margin_m)
      : model_(std::move(model)), spacing_(spacing_m), margin_(margin_m), inverse_spacing_(1.0 / spacing_m) {
    if (!(std::isfinite(spacing_m) && spacing_m > 0.0))
      throw InputError("distance grid", "spacing " + formatNumber(spacing_m) + " m is not positive", "give a spacing > 0");
    if (!(std::isfinite(margin_m) && margin_m > 0.0))
      throw InputError("distance grid", "margin " + formatNumber(margin_m) + " m is not positive", "give a margin > 0");
    const TriangleMesh& mesh = model_->mesh();
    if (mesh.empty()) throw InputError("distance grid of " + model_->name(), "the model has no surface");
    Eigen::Vector3d lo = mesh.vertices.front(), hi = lo;
    for (const auto& v : mesh.vertices) {
      lo = lo.cwiseMin(v);
      hi = hi.cwiseMax(v);
    }
    // Nodes on multiples of the spacing: the same model saved and read back (single-precision
    // vertices, a box that moves by 1e-8 m) gets the same lattice, and so the same field, cell faces
    // (where the normal turns) included.
    long long nodes = 1;
    for (int a = 0; a < 3; ++a) {
      const double first = std::floor((lo[a] - margin_m) * inverse_spacing_);
      const double last = std::ceil((hi[a] + margin_m) * inverse_spacing_);
      if (!(std::isfinite(first) && std::isfinite(last) && last - first < 1e7))
        throw InputError("distance grid of " + model_->name(), "spans too far at " + formatNumber(spacing_m) + " m spacing");
      origin_[a] = first * spacing_m;
      size_[a] = static_cast<int>(last - first) + 1;
      nodes *= size_[a];
    }
    if (nodes > kMaxDistanceGridNodes)
      throw InputError("distance grid of " + model_->name(),
                       std::to_string(nodes) + " nodes at " + formatNumber(spacing_m) + " m spacing",
                       "give a coarser spacing or a smaller margin");
    values_ = std::make_unique<std::atomic<float>[]>(static_cast<size_t>(nodes));
    for (long long k = 0; k < nodes; ++k) values_[k].store(std::numeric_limits<float>::quiet_NaN(), std::memory_order_relaxed);
  }

  std::string name() const override { return model_->name(); }
  const TriangleMesh& mesh() const override { return model_->mesh(); }
  DistanceQuery distanceQuery() const override { return {DistanceQuery::kGrid, spacing_, margin_}; }

  double signedDistance(const Eigen::Vector3d& p) const override {
    const Eigen::Vector3d g = (p - origin_) * inverse_spacing_;
    int i[3];
    double t[3];
    for (int a = 0; a < 3; ++a) {
      const double f = std::floor(g[a]);
      if (!(f >= 0.0 && f < size_[a] - 1)) return model_->signedDistance(p);  // beyond the grid (or NaN)
      i[a] = static_cast<int>(f);
      t[a] = g[a] - f;
    }
    double c[8];
    for (int k = 0; k < 8; ++k) c[k] = node(i[0] + (k & 1), i[1] + ((k >> 1) & 1), i[2] + (k >> 2));
    const double c00 = c[0] + t[0] * (c[1] - c[0]), c10 = c[2] + t[0] * (c[3] - c[2]);
    const double c01 = c[4] + t[0] * (c[5] - c[4]), c11 = c[6] + t[0] * (c[7] - c[6]);
    const double c0 = c00 + t[1] * (c10 - c00), c1 = c01 + t[1] * (c11 - c01);
    return c0 + t[2] * (c1 - c0);
  }

 private:
  // The model's distance at node (x, y, z), sampled the first time a query needs it. Concurrent
  // queries may sample a node twice; both store the same value.
  double node(int x, int y, int z) const {
    std::atomic<float>& slot = values_[(static_cast<size_t>(z) * size_[1] + y) * size_[0] + x];
    float value = slot.load(std::memory_order_relaxed);
    if (std::isnan(value)) {
      value = static_cast<float>(model_->signedDistance(origin_ + spacing_ * Eigen::Vector3d(x, y, z)));
      slot.store(value, std::memory_order_relaxed);
    }
    return value;
  }

  std::shared_ptr<const ObjectShape> model_;
  double spacing_, margin_, inverse_spacing_;
  Eigen::Vector3d origin_;
  int size_[3] = {0, 0, 0};
  std::unique_ptr<std::atomic<float>[]> values_;  // NaN: not sampled yet
};

}  // namespace

std::unique_ptr<ObjectShape> makeDistanceGridShape(std::shared_ptr<const ObjectShape> model, double spacing_m,
                                                   double margin_m) {
  if (!model) throw InputError("distance grid", "has no model");
  return std::make_unique<DistanceGridShape>(std::move(model), spacing_m, margin_m);
}

}  // namespace hoi
