#include "hand/hand_model.h"

#include <array>

#include <algorithm>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>

#include "base/error.h"
#include "base/json_io.h"

namespace hoi {
namespace {

using Vec3 = Eigen::Vector3d;

Eigen::Isometry3d translation(double x, double y, double z) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = Vec3(x, y, z);
  return t;
}

Eigen::Isometry3d jointMotion(const HandJoint& joint, double value) {
  Eigen::Isometry3d m = Eigen::Isometry3d::Identity();
  if (joint.type == HandJoint::Type::kRotation)
    m.linear() = Eigen::AngleAxisd(value, joint.axis).toRotationMatrix();
  else
    m.translation() = value * joint.axis;
  return m;
}

// Exact signed distance to the convex hull of two spheres (a "round cone"; Quilez's formula).
// Falls back to the larger sphere when one sphere contains the other.
double roundConeDistance(const Vec3& p, const Vec3& a, const Vec3& b, double r1, double r2) {
  const Vec3 ba = b - a;
  const double l2 = ba.squaredNorm();
  const double rr = r1 - r2;
  if (l2 <= rr * rr) return r1 >= r2 ? (p - a).norm() - r1 : (p - b).norm() - r2;
  const double a2 = l2 - rr * rr;
  const double il2 = 1.0 / l2;
  const Vec3 pa = p - a;
  const double y = pa.dot(ba);
  const double z = y - l2;
  const double x2 = (pa * l2 - ba * y).squaredNorm();
  const double y2 = y * y * l2;
  const double z2 = z * z * l2;
  const double k = (rr > 0 ? 1.0 : rr < 0 ? -1.0 : 0.0) * rr * rr * x2;
  if ((z > 0 ? 1.0 : z < 0 ? -1.0 : 0.0) * a2 * z2 > k) return std::sqrt(x2 + z2) * il2 - r2;
  if ((y > 0 ? 1.0 : y < 0 ? -1.0 : 0.0) * a2 * y2 < k) return std::sqrt(x2 + y2) * il2 - r1;
  return (std::sqrt(x2 * a2 * il2) + y * rr) * il2 - r1;
}

// Signed distance to one of the two triangular faces of a three-sphere hull, or +inf when the
// point does not project onto that face. `side` picks the face (+1 / -1 along the centres' normal).
double wedgeFaceDistance(const Vec3& p, const Vec3 c[3], const double r[3], double side) {
  Vec3 n;
  if (!wedgeTangentNormal(c, r, side, &n)) return std::numeric_limits<double>::infinity();
  const Vec3 t[3] = {c[0] + r[0] * n, c[1] + r[1] * n, c[2] + r[2] * n};
  const double value = n.dot(p - t[0]);
  // Barycentric coordinates of p's projection on the tangent triangle.
  const Vec3 q = p - value * n;
  const Vec3 f1 = t[1] - t[0], f2 = t[2] - t[0], fq = q - t[0];
  const double d11 = f1.dot(f1), d12 = f1.dot(f2), d22 = f2.dot(f2);
  const double dq1 = fq.dot(f1), dq2 = fq.dot(f2);
  const double det = d11 * d22 - d12 * d12;
  if (std::abs(det) < 1e-18) return std::numeric_limits<double>::infinity();
  const double v = (d22 * dq1 - d12 * dq2) / det;
  const double w = (d11 * dq2 - d12 * dq1) / det;
  if (v < 0.0 || w < 0.0 || v + w > 1.0) return std::numeric_limits<double>::infinity();
  return value;
}

void requireJointIndex(int index, size_t count, const std::string& where) {
  if (index < -1 || index >= static_cast<int>(count))
    throw InputError(where, "joint index " + std::to_string(index) + " out of range");
}

}  // namespace

bool wedgeTangentNormal(const Vec3 c[3], const double r[3], double side, Vec3* normal) {
  const Vec3 e1 = c[1] - c[0], e2 = c[2] - c[0];
  Vec3 m = e1.cross(e2);
  const double m_norm = m.norm();
  if (m_norm < 1e-12) return false;
  m /= m_norm;
  Eigen::Matrix<double, 2, 3> a;
  a.row(0) = e1.transpose();
  a.row(1) = e2.transpose();
  const Eigen::Vector2d rhs(r[0] - r[1], r[0] - r[2]);
  // Minimum-norm particular solution in the centres' plane, plus t m with |n| = 1.
  const Vec3 n0 = a.transpose() * (a * a.transpose()).ldlt().solve(rhs);
  const double rest = 1.0 - n0.squaredNorm();
  if (rest <= 0.0) return false;
  *normal = n0 + side * std::sqrt(rest) * m;
  return true;
}

const std::array<std::string, kFingerCount>& fingerNames() {
  static const std::array<std::string, kFingerCount> names = {"thumb", "index", "middle", "ring", "pinky"};
  return names;
}

Eigen::Isometry3d wristFromTheta(const HandPose& theta) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = theta.head<3>();
  t.linear() = (Eigen::AngleAxisd(theta[3], Vec3::UnitX()) * Eigen::AngleAxisd(theta[4], Vec3::UnitY()) *
                Eigen::AngleAxisd(theta[5], Vec3::UnitZ())).toRotationMatrix();
  return t;
}

void setWristInTheta(HandPose& theta, const Eigen::Isometry3d& wrist, const HandPose& previous) {
  theta.head<3>() = wrist.translation();
  const Vec3 e = wrist.linear().eulerAngles(0, 1, 2);
  const Vec3 candidates[2] = {e, Vec3(e[0] + M_PI, M_PI - e[1], e[2] + M_PI)};
  double best = 1e18;
  for (const Vec3& c : candidates) {
    Vec3 unwrapped = c;
    for (int a = 0; a < 3; ++a) unwrapped[a] += 2.0 * M_PI * std::round((previous[3 + a] - c[a]) / (2.0 * M_PI));
    const double d = (unwrapped - previous.segment<3>(3)).squaredNorm();
    if (d < best) {
      best = d;
      theta.segment<3>(3) = unwrapped;
    }
  }
}

bool HandPoseLimits::contains(const HandPose& theta, double tolerance) const {
  return ((theta - lower).array() >= -tolerance).all() && ((upper - theta).array() >= -tolerance).all();
}

HandModel HandModel::makeDefaultRightHand(double L, double W) {
  if (!(L > 0.08 && L < 0.35)) throw InputError("hand_length_m", "must be in (0.08, 0.35) m");
  if (!(W > 0.04 && W < 0.16)) throw InputError("palm_width_m", "must be in (0.04, 0.16) m");
  HandModel hand;
  hand.hand_length_m_ = L;
  hand.palm_width_m_ = W;
  auto& J = hand.joints_;
  auto addJoint = [&](const std::string& name, int parent, const Eigen::Isometry3d& offset,
                      HandJoint::Type type, const Vec3& axis, int dof) {
    J.push_back({name, parent, offset, type, axis, dof});
    return static_cast<int>(J.size()) - 1;
  };
  const auto R = HandJoint::Type::kRotation;
  const auto T = HandJoint::Type::kTranslation;
  const Eigen::Isometry3d I = Eigen::Isometry3d::Identity();
  // Hand frame: origin at the wrist, +y towards the fingers, +z dorsal (palm faces -z), thumb on -x.
  int j = addJoint("wrist_tx", -1, I, T, Vec3::UnitX(), 0);
  j = addJoint("wrist_ty", j, I, T, Vec3::UnitY(), 1);
  j = addJoint("wrist_tz", j, I, T, Vec3::UnitZ(), 2);
  j = addJoint("wrist_rx", j, I, R, Vec3::UnitX(), 3);
  j = addJoint("wrist_ry", j, I, R, Vec3::UnitY(), 4);
  j = addJoint("wrist_rz", j, I, R, Vec3::UnitZ(), 5);
  j = addJoint("wrist_abduction", j, I, R, Vec3::UnitZ(), 6);
  const int palm = addJoint("wrist_flexion", j, I, R, -Vec3::UnitX(), 7);

  auto addSphere = [&](int joint, const Vec3& centre, double radius) {
    hand.spheres_.push_back({joint, centre, radius});
    return static_cast<int>(hand.spheres_.size()) - 1;
  };
  auto addPill = [&](int a, int b) { hand.blocks_.push_back({{a, b, -1}}); };
  auto addWedge = [&](int a, int b, int c) { hand.blocks_.push_back({{a, b, c}}); };

  const double P = 0.46 * L;  // wrist to the middle knuckle
  // Palm: four spheres, two wedges.
  const int wrist_radial = addSphere(palm, Vec3(-0.25 * W, 0.10 * P, 0.0), 0.15 * W);
  const int wrist_ulnar = addSphere(palm, Vec3(0.25 * W, 0.10 * P, 0.0), 0.14 * W);
  const int palm_index = addSphere(palm, Vec3(-0.30 * W, 0.96 * P, 0.0), 0.105 * W);
  const int palm_pinky = addSphere(palm, Vec3(0.30 * W, 0.89 * P, 0.0), 0.095 * W);
  addWedge(wrist_radial, wrist_ulnar, palm_pinky);
  addWedge(wrist_radial, palm_pinky, palm_index);

  // Fingers index..pinky: knuckle x, knuckle y (fraction of P), length and radius scale.
  struct FingerShape { double x, y, length, scale; };
  const double middle_length = L - P;
  // Knuckle centres span 0.6 W (the rest of the width is the fingers' own radius), as in the
  // published hand of Tkach et al. (tests/core/hand compares the proportions).
  const FingerShape shapes[4] = {{-0.30 * W, 0.96 * P, 0.91 * middle_length, 1.0},
                                 {-0.10 * W, 1.00 * P, 1.00 * middle_length, 1.0},
                                 {0.10 * W, 0.97 * P, 0.95 * middle_length, 0.95},
                                 {0.30 * W, 0.89 * P, 0.76 * middle_length, 0.86}};
  // Thumb first (finger 0): its base sits near the wrist and points radially and palmwards.
  {
    const int dof = fingerDofBase(0);
    Eigen::Isometry3d base = translation(-0.30 * W, 0.20 * P, -0.02 * W);
    base.rotate(Eigen::AngleAxisd(50.0 * M_PI / 180.0, Vec3::UnitZ()));
    base.rotate(Eigen::AngleAxisd(-35.0 * M_PI / 180.0, Vec3::UnitX()));
    const double l1 = 0.25 * L, l2 = 0.17 * L, l3 = 0.135 * L;
    const double r_tip = 0.060 * W;
    int a = addJoint("thumb_abduction", palm, base, R, Vec3::UnitZ(), dof);
    int f1 = addJoint("thumb_flexion1", a, I, R, -Vec3::UnitX(), dof + 1);
    int f2 = addJoint("thumb_flexion2", f1, translation(0, l1, 0), R, -Vec3::UnitX(), dof + 2);
    int f3 = addJoint("thumb_flexion3", f2, translation(0, l2, 0), R, -Vec3::UnitX(), dof + 3);
    const int s_cmc = addSphere(f1, Vec3::Zero(), 0.13 * W);
    const int s_mcp = addSphere(f2, Vec3::Zero(), 0.095 * W);
    const int s_ip = addSphere(f3, Vec3::Zero(), 0.078 * W);
    const int s_tip = addSphere(f3, Vec3(0, l3 - r_tip, 0), r_tip);
    addWedge(wrist_radial, s_cmc, palm_index);
    addPill(s_cmc, s_mcp);
    addPill(s_mcp, s_ip);
    addPill(s_ip, s_tip);
    hand.fingertip_spheres_[0] = s_tip;
  }
  static const char* kNames[4] = {"index", "middle", "ring", "pinky"};
  for (int k = 0; k < 4; ++k) {
    const int finger = k + 1;
    const int dof = fingerDofBase(finger);
    const FingerShape& s = shapes[k];
    const double l1 = 0.46 * s.length, l2 = 0.30 * s.length, l3 = 0.24 * s.length;
    const double r_tip = 0.058 * W * s.scale;
    const std::string name = kNames[k];
    int a = addJoint(name + "_abduction", palm, translation(s.x, s.y, 0), R, Vec3::UnitZ(), dof);
    int f1 = addJoint(name + "_flexion1", a, I, R, -Vec3::UnitX(), dof + 1);
    int f2 = addJoint(name + "_flexion2", f1, translation(0, l1, 0), R, -Vec3::UnitX(), dof + 2);
    int f3 = addJoint(name + "_flexion3", f2, translation(0, l2, 0), R, -Vec3::UnitX(), dof + 3);
    const int s_mcp = addSphere(f1, Vec3::Zero(), 0.092 * W * s.scale);
    const int s_pip = addSphere(f2, Vec3::Zero(), 0.080 * W * s.scale);
    const int s_dip = addSphere(f3, Vec3::Zero(), 0.069 * W * s.scale);
    const int s_tip = addSphere(f3, Vec3(0, l3 - r_tip, 0), r_tip);
    addPill(s_mcp, s_pip);
    addPill(s_pip, s_dip);
    addPill(s_dip, s_tip);
    hand.fingertip_spheres_[finger] = s_tip;
  }
  addPill(palm_index, palm_pinky);  // knuckle ridge

  // Joint limits (rad; translations in m). Global rotation is unbounded in practice.
  HandPoseLimits& lim = hand.limits_;
  lim.lower.setConstant(-1e3);
  lim.upper.setConstant(1e3);
  lim.lower.head<3>().setConstant(-5.0);
  lim.upper.head<3>().setConstant(5.0);
  lim.lower[6] = -0.35; lim.upper[6] = 0.50;  // wrist abduction (radial/ulnar deviation)
  lim.lower[7] = -1.10; lim.upper[7] = 1.10;  // wrist flexion/extension
  const int t = fingerDofBase(0);
  lim.lower[t] = -0.60; lim.upper[t] = 0.90;
  lim.lower[t + 1] = -0.50; lim.upper[t + 1] = 1.20;
  lim.lower[t + 2] = -0.30; lim.upper[t + 2] = 1.20;
  lim.lower[t + 3] = -0.30; lim.upper[t + 3] = 1.40;
  for (int finger = 1; finger < kFingerCount; ++finger) {
    const int d = fingerDofBase(finger);
    lim.lower[d] = -0.35; lim.upper[d] = 0.35;
    lim.lower[d + 1] = -0.35; lim.upper[d + 1] = 1.60;
    lim.lower[d + 2] = 0.0; lim.upper[d + 2] = 1.90;
    lim.lower[d + 3] = 0.0; lim.upper[d + 3] = 1.40;
  }
  hand.validate("default hand");
  return hand;
}

HandModel HandModel::scaled(double length_scale, double width_scale) const {
  if (!(length_scale > 0.5 && length_scale < 2.0)) throw InputError("length_scale", "must be in (0.5, 2)");
  if (!(width_scale > 0.5 && width_scale < 2.0)) throw InputError("width_scale", "must be in (0.5, 2)");
  HandModel hand = *this;
  const Vec3 scale(width_scale, length_scale, width_scale);
  for (HandJoint& joint : hand.joints_) joint.offset.translation() = joint.offset.translation().cwiseProduct(scale);
  for (HandSphere& sphere : hand.spheres_) {
    sphere.centre = sphere.centre.cwiseProduct(scale);
    sphere.radius *= width_scale;
  }
  hand.hand_length_m_ *= length_scale;
  hand.palm_width_m_ *= width_scale;
  hand.forearm_radius_m_ *= width_scale;
  return hand;
}

HandPose HandModel::restPose() const {
  HandPose theta = HandPose::Zero();
  theta.head<3>() = Vec3(0.0, 0.06, 0.45);
  theta[5] = M_PI;  // fingers up in the image, palm towards the camera
  for (int f = 0; f < kFingerCount; ++f)
    for (int k = 1; k <= 3; ++k) theta[fingerDofBase(f) + k] = 0.12;
  return limits_.clamp(theta);
}

PosedHand HandModel::pose(const HandPose& theta) const {
  for (int i = 0; i < kHandDofCount; ++i)
    if (!std::isfinite(theta[i]))
      throw InputError("theta[" + std::to_string(i) + "]", "is NaN or infinite",
                       "the hand pose must be finite; check the tracker output or the pose file");
  PosedHand posed;
  posed.joint_frames.resize(joints_.size());
  for (size_t j = 0; j < joints_.size(); ++j) {
    const HandJoint& joint = joints_[j];
    const Eigen::Isometry3d parent =
        joint.parent < 0 ? Eigen::Isometry3d::Identity() : posed.joint_frames[joint.parent];
    posed.joint_frames[j] = parent * joint.offset * jointMotion(joint, theta[joint.dof]);
  }
  posed.centres.resize(spheres_.size());
  for (size_t s = 0; s < spheres_.size(); ++s)
    posed.centres[s] = posed.joint_frames[spheres_[s].joint] * spheres_[s].centre;
  return posed;
}

Eigen::Matrix<double, 3, kHandDofCount> HandModel::pointJacobian(const PosedHand& posed, int joint,
                                                                 const Vec3& p) const {
  Eigen::Matrix<double, 3, kHandDofCount> jacobian = Eigen::Matrix<double, 3, kHandDofCount>::Zero();
  // Walk from the point's joint to the root: each joint on the way moves the point.
  for (int j = joint; j >= 0; j = joints_[j].parent) {
    const HandJoint& hj = joints_[j];
    const Eigen::Isometry3d& frame = posed.joint_frames[j];
    const Vec3 axis = frame.linear() * hj.axis;
    if (hj.type == HandJoint::Type::kRotation)
      jacobian.col(hj.dof) += axis.cross(p - frame.translation());
    else
      jacobian.col(hj.dof) += axis;
  }
  return jacobian;
}

double HandModel::blockSignedDistance(const PosedHand& posed, int block, const Vec3& p,
                                      Vec3* closest) const {
  const HandBlock& b = blocks_[block];
  auto centre = [&](int k) { return posed.centres[b.spheres[k]]; };
  auto radius = [&](int k) { return spheres_[b.spheres[k]].radius; };
  auto evaluate = [&](const Vec3& q) {
    if (!b.isWedge()) return roundConeDistance(q, centre(0), centre(1), radius(0), radius(1));
    const Vec3 c[3] = {centre(0), centre(1), centre(2)};
    const double r[3] = {radius(0), radius(1), radius(2)};
    // Outside: the nearest of the three edge round cones and the two tangent faces (exact).
    // Inside (within a cone, or between both faces): the shallowest negative candidate (an
    // approximation within a few tenths of a millimetre for hand-sized wedges). A point outside
    // one face is "below" the opposite face too, so negative face values alone do not mean inside.
    const double cones[3] = {roundConeDistance(q, c[0], c[1], r[0], r[1]),
                             roundConeDistance(q, c[1], c[2], r[1], r[2]),
                             roundConeDistance(q, c[2], c[0], r[2], r[0])};
    const double faces[2] = {wedgeFaceDistance(q, c, r, 1.0), wedgeFaceDistance(q, c, r, -1.0)};
    const bool between_faces = std::isfinite(faces[0]) && std::isfinite(faces[1]) && faces[0] < 0 && faces[1] < 0;
    const bool in_cone = cones[0] < 0 || cones[1] < 0 || cones[2] < 0;
    if (between_faces || in_cone) {
      double inside = -std::numeric_limits<double>::infinity();
      for (double d : cones) if (d < 0) inside = std::max(inside, d);
      if (between_faces) inside = std::max(inside, std::max(faces[0], faces[1]));
      return inside;
    }
    double outside = std::min({cones[0], cones[1], cones[2]});
    for (double d : faces) if (d >= 0) outside = std::min(outside, d);
    return outside;
  };
  const double d = evaluate(p);
  if (closest) {
    // Central differences of the distance field give the direction to the closest point.
    const double h = 1e-7;
    Vec3 g;
    for (int a = 0; a < 3; ++a) {
      Vec3 e = Vec3::Zero();
      e[a] = h;
      g[a] = (evaluate(p + e) - evaluate(p - e)) / (2.0 * h);
    }
    const double n = g.norm();
    *closest = n > 1e-12 ? Vec3(p - d * g / n) : p;
  }
  return d;
}

HandSurfaceQuery HandModel::querySurface(const PosedHand& posed, const Vec3& p) const {
  HandSurfaceQuery best;
  best.signed_distance = std::numeric_limits<double>::infinity();
  // A block lies inside the ball around its spheres' mean that holds them all, so its signed
  // distance is at least the distance to that ball. The block nearest by that bound is evaluated
  // first; then, in order, every block whose bound is below the best distance so far. The result
  // is the full minimum's: the first block of the smallest distance.
  constexpr size_t kMaxBoundedBlocks = 64;
  const size_t count = blocks_.size();
  std::array<double, kMaxBoundedBlocks> lower;
  size_t first = 0;
  if (count <= kMaxBoundedBlocks) {
    for (size_t b = 0; b < count; ++b) {
      const HandBlock& block = blocks_[b];
      const int n = block.isWedge() ? 3 : 2;
      Vec3 mean = Vec3::Zero();
      for (int k = 0; k < n; ++k) mean += posed.centres[block.spheres[k]];
      mean /= n;
      double reach = 0.0;
      for (int k = 0; k < n; ++k)
        reach = std::max(reach, (posed.centres[block.spheres[k]] - mean).norm() + spheres_[block.spheres[k]].radius);
      lower[b] = (p - mean).norm() - reach;
      if (lower[b] < lower[first]) first = b;
    }
  }
  auto consider = [&](size_t b) {
    const double d = blockSignedDistance(posed, static_cast<int>(b), p);
    if (d < best.signed_distance || (d == best.signed_distance && static_cast<int>(b) < best.block)) {
      best.signed_distance = d;
      best.block = static_cast<int>(b);
    }
  };
  if (count <= kMaxBoundedBlocks) {
    if (count > 0) consider(first);
    for (size_t b = 0; b < count; ++b)
      if (b != first && !(lower[b] > best.signed_distance)) consider(b);
  } else {
    for (size_t b = 0; b < count; ++b) consider(b);
  }
  blockSignedDistance(posed, best.block, p, &best.closest_point);
  const Vec3 offset = p - best.closest_point;
  if (offset.norm() > 1e-12)
    best.normal = best.signed_distance >= 0 ? Vec3(offset.normalized()) : Vec3(-offset.normalized());
  return best;
}

std::vector<Vec3> HandModel::sampleFingertipSurface(const PosedHand& posed, int finger, int count) const {
  const int s = fingertip_spheres_[finger];
  const Vec3 c = posed.centres[s];
  const double r = spheres_[s].radius;
  std::vector<Vec3> out;
  out.reserve(count);
  const double golden = M_PI * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < count; ++i) {
    const double z = 1.0 - 2.0 * (i + 0.5) / count;
    const double rho = std::sqrt(std::max(0.0, 1.0 - z * z));
    const double phi = golden * i;
    out.push_back(c + r * Vec3(rho * std::cos(phi), rho * std::sin(phi), z));
  }
  return out;
}

int HandModel::forearmJoint() const {
  int forearm = 0;
  for (size_t j = 0; j < joints_.size(); ++j)
    if (joints_[j].dof <= 5) forearm = static_cast<int>(j);
  return forearm;
}

void HandModel::validate(const std::string& source) const {
  if (joints_.empty()) throw InputError(source, "hand has no joints");
  for (size_t j = 0; j < joints_.size(); ++j) {
    const std::string where = source + ": joints[" + std::to_string(j) + "]";
    if (joints_[j].parent >= static_cast<int>(j))
      throw InputError(where + ".parent", "must name an earlier joint");
    requireJointIndex(joints_[j].parent, joints_.size(), where + ".parent");
    if (joints_[j].dof < 0 || joints_[j].dof >= kHandDofCount)
      throw InputError(where + ".dof", "must be in 0..27");
    if (std::abs(joints_[j].axis.norm() - 1.0) > 1e-6) throw InputError(where + ".axis", "must be a unit vector");
  }
  for (size_t s = 0; s < spheres_.size(); ++s) {
    const std::string where = source + ": spheres[" + std::to_string(s) + "]";
    if (spheres_[s].joint < 0 || spheres_[s].joint >= static_cast<int>(joints_.size()))
      throw InputError(where + ".joint", "out of range");
    if (!(spheres_[s].radius > 0.0)) throw InputError(where + ".radius", "must be positive");
  }
  for (size_t b = 0; b < blocks_.size(); ++b)
    for (int k = 0; k < 3; ++k) {
      const int s = blocks_[b].spheres[k];
      if ((k < 2 && s < 0) || s >= static_cast<int>(spheres_.size()))
        throw InputError(source + ": blocks[" + std::to_string(b) + "]", "sphere index out of range");
    }
  for (int f = 0; f < kFingerCount; ++f)
    if (fingertip_spheres_[f] < 0 || fingertip_spheres_[f] >= static_cast<int>(spheres_.size()))
      throw InputError(source + ": fingertips", "index out of range");
  if (((limits_.upper - limits_.lower).array() < 0).any())
    throw InputError(source + ": limits", "a lower limit exceeds its upper limit");
}

nlohmann::json HandModel::toJson() const {
  nlohmann::json j;
  j["format"] = "hoi-hand/1";
  j["hand_length_m"] = hand_length_m_;
  j["palm_width_m"] = palm_width_m_;
  if (forearm_radius_m_ > 0.0) j["forearm_radius_m"] = forearm_radius_m_;
  for (const auto& joint : joints_) {
    const Eigen::Vector3d t = joint.offset.translation();
    const Eigen::Quaterniond q(joint.offset.linear());
    j["joints"].push_back({{"name", joint.name},
                           {"parent", joint.parent},
                           {"offset_translation_m", {t.x(), t.y(), t.z()}},
                           {"offset_rotation_wxyz", {q.w(), q.x(), q.y(), q.z()}},
                           {"type", joint.type == HandJoint::Type::kRotation ? "rotation" : "translation"},
                           {"axis", {joint.axis.x(), joint.axis.y(), joint.axis.z()}},
                           {"dof", joint.dof}});
  }
  for (const auto& s : spheres_)
    j["spheres"].push_back({{"joint", s.joint}, {"centre_m", {s.centre.x(), s.centre.y(), s.centre.z()}},
                            {"radius_m", s.radius}});
  for (const auto& b : blocks_) j["blocks"].push_back({b.spheres[0], b.spheres[1], b.spheres[2]});
  j["fingertip_spheres"] = fingertip_spheres_;
  j["limits"]["lower"] = std::vector<double>(limits_.lower.data(), limits_.lower.data() + kHandDofCount);
  j["limits"]["upper"] = std::vector<double>(limits_.upper.data(), limits_.upper.data() + kHandDofCount);
  return j;
}

HandModel HandModel::fromJson(const nlohmann::json& j, const std::string& source) {
  try {
    if (requireString(j, "format", source) != "hoi-hand/1")
      throw InputError(source + ": format", "expected \"hoi-hand/1\"");
    HandModel hand;
    hand.hand_length_m_ = requireNumber(j, "hand_length_m", source);
    hand.palm_width_m_ = requireNumber(j, "palm_width_m", source);
    if (j.contains("forearm_radius_m")) {
      hand.forearm_radius_m_ = requireNumber(j, "forearm_radius_m", source);
      if (!(hand.forearm_radius_m_ > 0.005 && hand.forearm_radius_m_ < 0.1))
        throw InputError(source + ": forearm_radius_m", "must be in (0.005, 0.1) m");
    }
    auto vec3 = [&](const nlohmann::json& v, const std::string& where) {
      if (!v.is_array() || v.size() != 3) throw InputError(where, "must be 3 numbers");
      return Vec3(v[0].get<double>(), v[1].get<double>(), v[2].get<double>());
    };
    for (const auto& jj : requireField(j, "joints", source)) {
      HandJoint joint;
      joint.name = optionalString(jj, "name", "", source + ": joints");
      joint.parent = jj.at("parent").get<int>();
      const auto& qj = jj.at("offset_rotation_wxyz");
      const Eigen::Quaterniond q(qj.at(0).get<double>(), qj.at(1).get<double>(), qj.at(2).get<double>(),
                                 qj.at(3).get<double>());
      joint.offset = Eigen::Isometry3d::Identity();
      joint.offset.linear() = q.normalized().toRotationMatrix();
      joint.offset.translation() = vec3(jj.at("offset_translation_m"), source + ": joints.offset_translation_m");
      joint.type = jj.at("type").get<std::string>() == "translation" ? HandJoint::Type::kTranslation
                                                                     : HandJoint::Type::kRotation;
      joint.axis = vec3(jj.at("axis"), source + ": joints.axis");
      joint.dof = jj.at("dof").get<int>();
      hand.joints_.push_back(joint);
    }
    for (const auto& sj : requireField(j, "spheres", source))
      hand.spheres_.push_back({sj.at("joint").get<int>(), vec3(sj.at("centre_m"), source + ": spheres.centre_m"),
                               sj.at("radius_m").get<double>()});
    for (const auto& bj : requireField(j, "blocks", source))
      hand.blocks_.push_back({{bj.at(0).get<int>(), bj.at(1).get<int>(), bj.at(2).get<int>()}});
    const auto tips = requireField(j, "fingertip_spheres", source).get<std::vector<int>>();
    if (tips.size() != kFingerCount) throw InputError(source + ": fingertip_spheres", "must list 5 spheres");
    std::copy(tips.begin(), tips.end(), hand.fingertip_spheres_.begin());
    const auto lower = j.at("limits").at("lower").get<std::vector<double>>();
    const auto upper = j.at("limits").at("upper").get<std::vector<double>>();
    if (lower.size() != kHandDofCount || upper.size() != kHandDofCount)
      throw InputError(source + ": limits", "need 28 lower and 28 upper values");
    hand.limits_.lower = Eigen::Map<const HandPose>(lower.data());
    hand.limits_.upper = Eigen::Map<const HandPose>(upper.data());
    hand.validate(source);
    return hand;
  } catch (const nlohmann::json::exception& e) {
    throw InputError(source, std::string("malformed hand model: ") + e.what());
  }
}

void HandModel::save(const std::filesystem::path& path) const { writeJsonFileAtomically(path, toJson()); }

HandModel HandModel::load(const std::filesystem::path& path) {
  return fromJson(readJsonFile(path), path.string());
}

}  // namespace hoi
