#include "tracking/hand_pose_prior.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "base/error.h"
#include "base/json_io.h"

namespace hoi {

extern const char* const kShippedHandPosePriorJson;  // hand_pose_prior_resource.cpp, made by CMake

namespace {

constexpr const char* kFormat = "hoi-hand-pose-prior/1";

std::vector<double> toVector(const Eigen::VectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); }

// A list of `expected` finite numbers (any count for -1); `where` names it in errors.
Eigen::VectorXd numbersFromArray(const nlohmann::json& array, int expected, const std::string& where) {
  if (!array.is_array() || (expected >= 0 && static_cast<int>(array.size()) != expected))
    throw InputError(where, "must be a list of " + (expected >= 0 ? std::to_string(expected) + " " : "") + "numbers",
                     "write the prior again with hoi learn-pose-prior");
  Eigen::VectorXd v(array.size());
  for (size_t i = 0; i < array.size(); ++i) {
    if (!array[i].is_number() || !std::isfinite(array[i].get<double>()))
      throw InputError(where + "[" + std::to_string(i) + "]", "must be a finite number");
    v[static_cast<Eigen::Index>(i)] = array[i].get<double>();
  }
  return v;
}

Eigen::VectorXd numbersFromJson(const nlohmann::json& json, const std::string& key, int expected, const std::string& where) {
  return numbersFromArray(requireField(json, key, where), expected, where + ": " + key);
}

}  // namespace

void HandPosePriorOptions::validate() const {
  requireInRange(components, 1, kFingerDofCount - 1, "pose prior.components");
  requireInRange(min_variance_rad2, 1e-8, 10.0, "pose prior.min_variance_rad2");
}

FingerPose fingerPose(const HandPose& theta) { return theta.tail<kFingerDofCount>(); }

HandPosePrior::HandPosePrior(FingerPose mean_rad, Eigen::MatrixXd components, Eigen::VectorXd variances_rad2,
                             double residual_variance_rad2, std::string source, int frames)
    : mean_rad_(std::move(mean_rad)),
      components_(std::move(components)),
      variances_rad2_(std::move(variances_rad2)),
      residual_variance_rad2_(residual_variance_rad2),
      source_(std::move(source)),
      frames_(frames) {
  const int k = static_cast<int>(components_.cols());
  if (components_.rows() != kFingerDofCount || k < 1 || k >= kFingerDofCount || variances_rad2_.size() != k)
    throw InputError(source_, "needs 1 to " + std::to_string(kFingerDofCount - 1) + " components of " +
                                  std::to_string(kFingerDofCount) + " values and one variance each");
  if (!mean_rad_.allFinite() || !components_.allFinite() || !variances_rad2_.allFinite() || !(variances_rad2_.minCoeff() > 0.0) ||
      !std::isfinite(residual_variance_rad2_) || !(residual_variance_rad2_ > 0.0) || frames_ < 1)
    throw InputError(source_, "holds a non-finite value, a variance that is not positive or no frames");
  const Eigen::MatrixXd gram = components_.transpose() * components_;
  if (!gram.isApprox(Eigen::MatrixXd::Identity(k, k), 1e-6))
    throw InputError(source_, "components are not orthonormal", "write the prior again with hoi learn-pose-prior");
  // Sigma^-1 = P diag(1/lambda) P^T + (I - P P^T) / sigma_r^2, and U = its symmetric square root:
  // the same projections, each scaled by one over its standard deviation.
  const FingerMatrix projection = components_ * components_.transpose();
  whitening_ = (FingerMatrix::Identity() - projection) / std::sqrt(residual_variance_rad2_);
  for (int c = 0; c < k; ++c)
    whitening_ += components_.col(c) * components_.col(c).transpose() / std::sqrt(variances_rad2_[c]);
}

double HandPosePrior::mahalanobisSquared(const HandPose& theta) const {
  return (whitening_ * (fingerPose(theta) - mean_rad_)).squaredNorm();
}

nlohmann::json HandPosePrior::toJson() const {
  nlohmann::json components = nlohmann::json::array();
  for (int c = 0; c < components_.cols(); ++c) components.push_back(toVector(components_.col(c)));
  return {{"format", kFormat},
          {"source", source_},
          {"frames", frames_},
          {"dofs", "theta[8..27]: per finger (thumb, index, middle, ring, pinky) abduction, flexion 1, 2, 3"},
          {"mean_rad", toVector(mean_rad_)},
          {"components", components},
          {"variances_rad2", toVector(variances_rad2_)},
          {"residual_variance_rad2", residual_variance_rad2_}};
}

HandPosePrior HandPosePrior::fromJson(const nlohmann::json& json, const std::string& where) {
  if (!json.is_object()) throw InputError(where, "is not a JSON object", "give a pose prior written by hoi learn-pose-prior");
  if (requireString(json, "format", where) != kFormat)
    throw InputError(where + ": format", std::string("must be \"") + kFormat + "\"");
  const FingerPose mean = numbersFromJson(json, "mean_rad", kFingerDofCount, where);
  const Eigen::VectorXd variances = numbersFromJson(json, "variances_rad2", -1, where);
  const nlohmann::json& list = requireField(json, "components", where);
  if (!list.is_array() || list.size() != static_cast<size_t>(variances.size()))
    throw InputError(where + ": components", "must hold one list per variance");
  Eigen::MatrixXd components(kFingerDofCount, variances.size());
  for (size_t c = 0; c < list.size(); ++c)
    components.col(static_cast<Eigen::Index>(c)) =
        numbersFromArray(list[c], kFingerDofCount, where + ": components[" + std::to_string(c) + "]");
  return HandPosePrior(mean, components, variances, requireNumber(json, "residual_variance_rad2", where),
                       requireString(json, "source", where), requireInt(json, "frames", where));
}

void HandPosePrior::save(const std::filesystem::path& path) const { writeJsonFileAtomically(path, toJson()); }

HandPosePrior HandPosePrior::load(const std::filesystem::path& path) { return fromJson(readJsonFile(path), path.string()); }

HandPosePrior learnHandPosePrior(const std::vector<HandPose>& poses, const HandPosePriorOptions& options,
                                 const std::string& source) {
  options.validate();
  const int n = static_cast<int>(poses.size());
  if (n < options.components + 1)
    throw InputError(source, "has " + std::to_string(n) + " poses, fewer than components + 1 = " + std::to_string(options.components + 1),
                     "learn from more frames");
  FingerPose mean = FingerPose::Zero();
  for (const HandPose& theta : poses) {
    if (!theta.allFinite()) throw InputError(source, "holds a pose with NaN or infinity");
    mean += fingerPose(theta) / n;
  }
  FingerMatrix covariance = FingerMatrix::Zero();
  for (const HandPose& theta : poses) {
    const FingerPose centred = fingerPose(theta) - mean;
    covariance += centred * centred.transpose() / std::max(1, n - 1);
  }
  const Eigen::SelfAdjointEigenSolver<FingerMatrix> eigen(covariance);  // ascending eigenvalues
  const int k = options.components;
  Eigen::MatrixXd components(kFingerDofCount, k);
  Eigen::VectorXd variances(k);
  for (int c = 0; c < k; ++c) {
    components.col(c) = eigen.eigenvectors().col(kFingerDofCount - 1 - c);
    variances[c] = std::max(options.min_variance_rad2, eigen.eigenvalues()[kFingerDofCount - 1 - c]);
  }
  // Probabilistic PCA's maximum-likelihood noise: the mean of the discarded eigenvalues.
  const double residual = eigen.eigenvalues().head(kFingerDofCount - k).cwiseMax(0.0).mean();
  return HandPosePrior(mean, components, variances, std::max(options.min_variance_rad2, residual), source, n);
}

const HandPosePrior& shippedHandPosePrior() {
  static const HandPosePrior prior =
      HandPosePrior::fromJson(nlohmann::json::parse(kShippedHandPosePriorJson), "resources/hand_pose_prior.json");
  return prior;
}

}  // namespace hoi
