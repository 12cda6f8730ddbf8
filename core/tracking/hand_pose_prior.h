#pragma once
// A data-driven prior for the finger joints the depth does not see (docs/tracker.md, "Pose
// prior"). The finger DOFs of theta (8-27: abduction and three flexions per finger) are modelled
// as a Gaussian learned from recorded hand motion by probabilistic PCA (Tipping and Bishop 1999):
// the first K principal directions keep their own variances, the remaining directions share the
// mean of the discarded ones. The hand ICP adds
//   E_prior = |U (theta_f - mean)|^2,   U^T U = Sigma^-1,
// so a finger no data holds follows the fingers that are seen along the correlations of real
// hands (Tkach et al. 2016 track with such a PCA prior), instead of drifting where the temporal
// term leaves it.
#include <Eigen/Core>
#include <filesystem>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

#include "hand/hand_model.h"

namespace hoi {

inline constexpr int kFingerDofCount = kHandDofCount - fingerDofBase(0);
using FingerPose = Eigen::Matrix<double, kFingerDofCount, 1>;
using FingerMatrix = Eigen::Matrix<double, kFingerDofCount, kFingerDofCount>;

struct HandPosePriorOptions {
  int components = 8;  // K: principal directions with their own variance
  // Floor of every variance (rad^2): a DOF the recordings never moved must not become rigid.
  double min_variance_rad2 = 1e-3;
  void validate() const;  // throws InputError naming "pose prior.<field>"
};

class HandPosePrior {
 public:
  HandPosePrior() = default;
  // mean, the K principal directions (orthonormal columns), their variances and the shared
  // variance of the other directions. Throws InputError naming `source` on a malformed prior.
  HandPosePrior(FingerPose mean_rad, Eigen::MatrixXd components, Eigen::VectorXd variances_rad2,
                double residual_variance_rad2, std::string source, int frames);

  bool empty() const { return frames_ == 0; }
  const FingerPose& meanRad() const { return mean_rad_; }
  const Eigen::MatrixXd& components() const { return components_; }
  const Eigen::VectorXd& variancesRad2() const { return variances_rad2_; }
  double residualVarianceRad2() const { return residual_variance_rad2_; }
  const std::string& source() const { return source_; }
  int frames() const { return frames_; }
  // U with U^T U = Sigma^-1 (rows: the residuals of E_prior per unit weight).
  const FingerMatrix& whitening() const { return whitening_; }
  // (theta_f - mean)^T Sigma^-1 (theta_f - mean), theta_f the finger DOFs of theta.
  double mahalanobisSquared(const HandPose& theta) const;

  nlohmann::json toJson() const;
  static HandPosePrior fromJson(const nlohmann::json& json, const std::string& source);
  void save(const std::filesystem::path& path) const;  // atomic
  static HandPosePrior load(const std::filesystem::path& path);

 private:
  FingerPose mean_rad_ = FingerPose::Zero();
  Eigen::MatrixXd components_;
  Eigen::VectorXd variances_rad2_;
  double residual_variance_rad2_ = 1.0;
  std::string source_;
  int frames_ = 0;
  FingerMatrix whitening_ = FingerMatrix::Identity();
};

FingerPose fingerPose(const HandPose& theta);

// PCA of the finger DOFs of `poses`. Throws InputError when there are fewer poses than components + 1.
HandPosePrior learnHandPosePrior(const std::vector<HandPose>& poses, const HandPosePriorOptions& options,
                                 const std::string& source);

// The prior the project ships (resources/hand_pose_prior.json, compiled in): learned by
// `hoi learn-pose-prior` from the recorded hand-only motions of the ijcv16 data.
const HandPosePrior& shippedHandPosePrior();

}  // namespace hoi
