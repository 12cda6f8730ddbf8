#include "io/openni_device_name.h"

#include <Eigen/Geometry>
#include <cmath>
#include <sstream>

namespace hoi {
namespace {

std::string numbers(std::initializer_list<double> values) {
  std::ostringstream out;
  out.precision(9);
  bool first = true;
  for (double v : values) {
    out << (first ? "" : ",") << v;
    first = false;
  }
  return out.str();
}

bool readNumbers(const std::string& text, double* values, int count) {
  std::istringstream in(text);
  for (int i = 0; i < count; ++i) {
    if (!(in >> values[i])) return false;
    if (i + 1 < count && in.get() != ',') return false;
  }
  in >> std::ws;
  return in.eof();
}

}  // namespace

std::string openNIDeviceName(const SequenceInfo& info) {
  std::ostringstream out;
  out.precision(9);
  const PinholeIntrinsics& d = info.cameras.depth;
  out << kOpenNIDeviceNameTag << ' ' << info.depth_scale_m << ' ' << info.fps << ' ' << numbers({d.fx, d.fy, d.cx, d.cy});
  if (info.cameras.color) {
    const PinholeIntrinsics& c = *info.cameras.color;
    const Eigen::AngleAxisd rotation(info.cameras.depth_to_color.linear());
    const Eigen::Vector3d r = rotation.angle() * rotation.axis(), t = info.cameras.depth_to_color.translation();
    out << ' ' << numbers({c.fx, c.fy, c.cx, c.cy}) << ' ' << numbers({r.x(), r.y(), r.z(), t.x(), t.y(), t.z()});
  }
  std::string name = out.str() + ' ';
  const size_t room = name.size() < 255 ? 255 - name.size() : 0;
  return name + info.name.substr(0, room);
}

std::optional<SequenceInfo> sequenceInfoFromOpenNIDeviceName(const std::string& name, int depth_width, int depth_height,
                                                             int color_width, int color_height) {
  std::istringstream in(name);
  std::string tag, scale, fps, depth;
  if (!(in >> tag >> scale >> fps >> depth) || tag != kOpenNIDeviceNameTag) return std::nullopt;
  SequenceInfo info;
  double d[4];
  if (!readNumbers(scale, &info.depth_scale_m, 1) || !readNumbers(fps, &info.fps, 1) || !readNumbers(depth, d, 4))
    return std::nullopt;
  info.cameras.depth = PinholeIntrinsics{depth_width, depth_height, d[0], d[1], d[2], d[3]};
  std::string rest;
  std::getline(in >> std::ws, rest);
  if (color_width > 0) {
    std::istringstream parts(rest);
    std::string colour, pose;
    double c[4], p[6];
    if (!(parts >> colour >> pose) || !readNumbers(colour, c, 4) || !readNumbers(pose, p, 6)) return std::nullopt;
    info.cameras.color = PinholeIntrinsics{color_width, color_height, c[0], c[1], c[2], c[3]};
    const Eigen::Vector3d r(p[0], p[1], p[2]);
    Eigen::Isometry3d depth_to_color = Eigen::Isometry3d::Identity();
    if (r.norm() > 0.0) depth_to_color.linear() = Eigen::AngleAxisd(r.norm(), r.normalized()).toRotationMatrix();
    depth_to_color.translation() = Eigen::Vector3d(p[3], p[4], p[5]);
    info.cameras.depth_to_color = depth_to_color;
    std::getline(parts >> std::ws, rest);
  }
  info.name = rest;
  try {
    info.frame_count = 0;
    info.validate("OpenNI2 device name");
  } catch (...) {
    return std::nullopt;
  }
  return info;
}

}  // namespace hoi
