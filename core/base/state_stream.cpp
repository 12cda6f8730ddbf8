#include "base/state_stream.h"

#include <cstring>

#include "base/error.h"

namespace hoi {

void StateWriter::append(const void* data, size_t size) {
  bytes_.append(static_cast<const char*>(data), size);
}

void StateWriter::write(const std::string& text) {
  write(static_cast<std::uint64_t>(text.size()));
  bytes_ += text;
}

StateReader::StateReader(const std::string& bytes, std::string where) : bytes_(bytes), where_(std::move(where)) {}

void StateReader::corrupt(const std::string& what) const {
  throw InputError(where_, "is truncated or corrupt (at byte " + std::to_string(offset_) + ", reading " + what + ")",
                   "delete it and run again without --resume");
}

void StateReader::mismatch(const std::string& what) const {
  throw InputError(where_, "was written by another run (" + what + " differs)",
                   "resume with the command that was interrupted, or run again without --resume");
}

void StateReader::take(void* data, size_t size) {
  if (size > bytes_.size() - offset_) corrupt(std::to_string(size) + " bytes");
  if (size > 0) std::memcpy(data, bytes_.data() + offset_, size);
  offset_ += size;
}

size_t StateReader::count(size_t min_element_bytes) {
  std::uint64_t n = 0;
  take(&n, sizeof(n));
  if (n > (bytes_.size() - offset_) / std::max<size_t>(1, min_element_bytes)) corrupt("a length of " + std::to_string(n));
  return static_cast<size_t>(n);
}

void StateReader::read(bool& value) {
  std::uint8_t byte = 0;
  take(&byte, 1);
  if (byte > 1) corrupt("a flag");
  value = byte == 1;
}

void StateReader::read(std::string& text) {
  text.resize(count(1));
  take(text.data(), text.size());
}

void StateReader::read(Eigen::Isometry3d& pose) {
  Eigen::Matrix4d m;
  read(m);
  const bool rigid = m.allFinite() && m.row(3).isApprox(Eigen::RowVector4d(0, 0, 0, 1)) &&
                     (m.topLeftCorner<3, 3>().transpose() * m.topLeftCorner<3, 3>()).isApprox(Eigen::Matrix3d::Identity(), 1e-6);
  if (!rigid) corrupt("a rigid transform");
  pose = Eigen::Isometry3d(m);
}

}  // namespace hoi
