#pragma once
// A pipeline's state as bytes, for checkpoints (`hoi run --resume`, docs/formats.md): numbers in
// the machine's own representation, so that a state restored continues bit for bit as the run that
// wrote it would have. A checkpoint is read back on the machine that wrote it; the reader checks
// every length against the bytes left and names the checkpoint when they do not add up.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

namespace hoi {

class StateWriter {
 public:
  template <class T, std::enable_if_t<std::is_arithmetic_v<T>, int> = 0>
  void write(T value) {
    append(&value, sizeof(T));
  }
  void write(const std::string& text);
  template <class T, std::enable_if_t<std::is_arithmetic_v<T>, int> = 0>
  void write(const std::vector<T>& values) {
    write(static_cast<std::uint64_t>(values.size()));
    append(values.data(), values.size() * sizeof(T));
  }
  template <class Scalar, int Rows, int Cols, int Options>
  void write(const Eigen::Matrix<Scalar, Rows, Cols, Options>& m) {
    static_assert(Rows > 0 && Cols > 0, "fixed-size matrices only");
    append(m.data(), sizeof(Scalar) * Rows * Cols);
  }
  void write(const Eigen::Isometry3d& pose) { write(pose.matrix()); }
  template <class T, size_t N>
  void write(const std::array<T, N>& values) {
    for (const T& v : values) write(v);
  }
  template <class T>
  void write(const std::optional<T>& value) {
    write(value.has_value());
    if (value) write(*value);
  }
  template <class T>
  void write(const std::deque<T>& values) {
    write(static_cast<std::uint64_t>(values.size()));
    for (const T& v : values) write(v);
  }
  // Elements that are not plain numbers (vertices, faces).
  template <class T>
  void writeEach(const std::vector<T>& values) {
    write(static_cast<std::uint64_t>(values.size()));
    for (const T& v : values) write(v);
  }

  const std::string& bytes() const { return bytes_; }

 private:
  void append(const void* data, size_t size);
  std::string bytes_;
};

class StateReader {
 public:
  // where: the checkpoint, for the errors.
  StateReader(const std::string& bytes, std::string where);

  template <class T, std::enable_if_t<std::is_arithmetic_v<T>, int> = 0>
  void read(T& value) {
    take(&value, sizeof(T));
  }
  void read(bool& value);  // a byte other than 0 or 1 is corruption
  void read(std::string& text);
  template <class T, std::enable_if_t<std::is_arithmetic_v<T>, int> = 0>
  void read(std::vector<T>& values) {
    values.resize(count(sizeof(T)));
    take(values.data(), values.size() * sizeof(T));
  }
  template <class Scalar, int Rows, int Cols, int Options>
  void read(Eigen::Matrix<Scalar, Rows, Cols, Options>& m) {
    take(m.data(), sizeof(Scalar) * Rows * Cols);
  }
  void read(Eigen::Isometry3d& pose);  // checked to be rigid
  template <class T, size_t N>
  void read(std::array<T, N>& values) {
    for (T& v : values) read(v);
  }
  template <class T>
  void read(std::optional<T>& value) {
    bool present = false;
    read(present);
    value.reset();
    if (present) read(value.emplace());
  }
  template <class T>
  void read(std::deque<T>& values) {
    values.resize(count(1));
    for (T& v : values) read(v);
  }
  template <class T>
  void readEach(std::vector<T>& values) {
    values.resize(count(1));
    for (T& v : values) read(v);
  }
  // Throws unless `value` is what was read next: a section's tag, a size that must match.
  template <class T>
  void expect(const T& value, const std::string& what) {
    T read_value{};
    read(read_value);
    if (!(read_value == value)) mismatch(what);
  }

  bool atEnd() const { return offset_ == bytes_.size(); }
  // Throws the corruption error naming `what`.
  [[noreturn]] void corrupt(const std::string& what) const;
  [[noreturn]] void mismatch(const std::string& what) const;

 private:
  void take(void* data, size_t size);
  // A length, checked against the bytes left at min_element_bytes each.
  size_t count(size_t min_element_bytes);
  const std::string& bytes_;
  std::string where_;
  size_t offset_ = 0;
};

}  // namespace hoi
