// PLY and OBJ meshes in and out (geometry/triangle_mesh.h). The readers are the project's own: a
// file a user gives (a scan, a CAD export, a fused model) is untrusted input, and every count,
// index and number in it is checked before it is used (tests/fuzz/fuzzed_readers.h fuzzes both).
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <optional>
#include <sstream>
#include <string_view>

#include "base/error.h"
#include "base/file_io.h"
#include "geometry/triangle_mesh.h"

namespace hoi {
namespace {

namespace fs = std::filesystem;

// --- PLY --------------------------------------------------------------------------------------

enum class PlyScalar { kInt8, kUint8, kInt16, kUint16, kInt32, kUint32, kFloat32, kFloat64 };

std::optional<PlyScalar> plyScalar(const std::string& name) {
  static const std::array<std::pair<const char*, PlyScalar>, 16> names = {{
      {"char", PlyScalar::kInt8},     {"int8", PlyScalar::kInt8},       {"uchar", PlyScalar::kUint8},
      {"uint8", PlyScalar::kUint8},   {"short", PlyScalar::kInt16},     {"int16", PlyScalar::kInt16},
      {"ushort", PlyScalar::kUint16}, {"uint16", PlyScalar::kUint16},   {"int", PlyScalar::kInt32},
      {"int32", PlyScalar::kInt32},   {"uint", PlyScalar::kUint32},     {"uint32", PlyScalar::kUint32},
      {"float", PlyScalar::kFloat32}, {"float32", PlyScalar::kFloat32}, {"double", PlyScalar::kFloat64},
      {"float64", PlyScalar::kFloat64},
  }};
  for (const auto& [n, type] : names)
    if (name == n) return type;
  return std::nullopt;
}

size_t plySize(PlyScalar type) {
  switch (type) {
    case PlyScalar::kInt8: case PlyScalar::kUint8: return 1;
    case PlyScalar::kInt16: case PlyScalar::kUint16: return 2;
    case PlyScalar::kFloat64: return 8;
    default: return 4;
  }
}

struct PlyProperty {
  std::string name;
  PlyScalar type = PlyScalar::kFloat32;
  std::optional<PlyScalar> list_count;  // set: a list of `type` items, its length of this type
};

struct PlyElement {
  std::string name;
  std::uint64_t count = 0;
  std::vector<PlyProperty> properties;
};

enum class PlyFormat { kAscii, kBinaryLittleEndian, kBinaryBigEndian };

// Where a value lies (element name, its index, the property): put into words only for an error, so
// that reading a large mesh builds no text.
struct PlyPlace {
  const std::string& element;
  std::uint64_t index;
  const std::string& property;
  std::string text() const { return element.substr(0, 40) + " " + std::to_string(index) + " " + property.substr(0, 40); }
};

// Reads the body's values one after another, in the file's format; every read checks the end.
class PlyBody {
 public:
  PlyBody(const std::string& text, size_t start, PlyFormat format, std::string source)
      : text_(text), pos_(start), format_(format), source_(std::move(source)) {}

  double scalar(PlyScalar type, const PlyPlace& at) {
    if (format_ == PlyFormat::kAscii) return asciiNumber(at);
    const size_t size = plySize(type);
    if (text_.size() - pos_ < size) throw InputError(source_, "ends inside " + at.text(), "the file is truncated");
    unsigned char bytes[8];
    std::memcpy(bytes, text_.data() + pos_, size);
    pos_ += size;
    if (format_ == PlyFormat::kBinaryBigEndian) std::reverse(bytes, bytes + size);
    switch (type) {
      case PlyScalar::kInt8: return static_cast<std::int8_t>(bytes[0]);
      case PlyScalar::kUint8: return bytes[0];
      case PlyScalar::kInt16: { std::int16_t v; std::memcpy(&v, bytes, 2); return v; }
      case PlyScalar::kUint16: { std::uint16_t v; std::memcpy(&v, bytes, 2); return v; }
      case PlyScalar::kInt32: { std::int32_t v; std::memcpy(&v, bytes, 4); return v; }
      case PlyScalar::kUint32: { std::uint32_t v; std::memcpy(&v, bytes, 4); return v; }
      case PlyScalar::kFloat32: { float v; std::memcpy(&v, bytes, 4); return v; }
      case PlyScalar::kFloat64: { double v; std::memcpy(&v, bytes, 8); return v; }
    }
    return 0.0;
  }
  size_t remaining() const { return text_.size() - pos_; }

 private:
  double asciiNumber(const PlyPlace& at) {
    while (pos_ < text_.size() && std::isspace(static_cast<unsigned char>(text_[pos_]))) ++pos_;
    size_t end = pos_;
    while (end < text_.size() && !std::isspace(static_cast<unsigned char>(text_[end]))) ++end;
    if (end == pos_) throw InputError(source_, "ends inside " + at.text(), "the file is truncated");
    const std::string token = text_.substr(pos_, end - pos_);
    pos_ = end;
    char* stop = nullptr;
    errno = 0;
    const double value = std::strtod(token.c_str(), &stop);
    if (stop != token.c_str() + token.size())
      throw InputError(source_, at.text() + " is \"" + token.substr(0, 40) + "\", not a number");
    return value;
  }

  const std::string& text_;
  size_t pos_;
  PlyFormat format_;
  std::string source_;
};

TriangleMesh readPly(const std::string& text, const std::string& source, double scale) {
  // The header: lines up to end_header.
  size_t pos = 0;
  const auto next_line = [&]() -> std::optional<std::string> {
    if (pos >= text.size()) return std::nullopt;
    size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    std::string line = text.substr(pos, end - pos);
    pos = std::min(text.size(), end + 1);
    if (!line.empty() && line.back() == '\r') line.pop_back();
    return line;
  };
  const std::optional<std::string> magic = next_line();
  if (!magic || *magic != "ply") throw InputError(source, "is not a PLY file (no \"ply\" on its first line)");
  std::optional<PlyFormat> format;
  std::vector<PlyElement> elements;
  bool ended = false;
  for (int line_number = 2; !ended; ++line_number) {
    const std::optional<std::string> line = next_line();
    if (!line) throw InputError(source, "has no end_header", "the file is truncated or not a PLY file");
    std::istringstream words(*line);
    std::string keyword;
    words >> keyword;
    const std::string where = "header line " + std::to_string(line_number);
    if (keyword == "end_header") {
      ended = true;
    } else if (keyword == "comment" || keyword == "obj_info" || keyword.empty()) {
    } else if (keyword == "format") {
      std::string name;
      words >> name;
      if (name == "ascii") format = PlyFormat::kAscii;
      else if (name == "binary_little_endian") format = PlyFormat::kBinaryLittleEndian;
      else if (name == "binary_big_endian") format = PlyFormat::kBinaryBigEndian;
      else throw InputError(source + ": " + where, "format \"" + name.substr(0, 40) + "\" is not ascii or binary");
    } else if (keyword == "element") {
      PlyElement element;
      std::string count;
      words >> element.name >> count;
      char* stop = nullptr;
      errno = 0;
      const unsigned long long n = std::strtoull(count.c_str(), &stop, 10);
      if (count.empty() || count[0] == '-' || *stop != '\0' || errno == ERANGE)
        throw InputError(source + ": " + where, "element " + element.name.substr(0, 40) + " has no count");
      element.count = n;
      elements.push_back(std::move(element));
    } else if (keyword == "property") {
      if (elements.empty()) throw InputError(source + ": " + where, "has a property before any element");
      PlyProperty property;
      std::string type;
      words >> type;
      if (type == "list") {
        std::string count_type, item_type;
        words >> count_type >> item_type;
        property.list_count = plyScalar(count_type);
        const std::optional<PlyScalar> item = plyScalar(item_type);
        if (!property.list_count || !item) throw InputError(source + ": " + where, "has a list of an unknown type");
        property.type = *item;
      } else {
        const std::optional<PlyScalar> scalar = plyScalar(type);
        if (!scalar) throw InputError(source + ": " + where, "type \"" + type.substr(0, 40) + "\" is not a PLY type");
        property.type = *scalar;
      }
      words >> property.name;
      elements.back().properties.push_back(std::move(property));
    } else {
      throw InputError(source + ": " + where, "\"" + keyword.substr(0, 40) + "\" is not a PLY header keyword");
    }
  }
  if (!format) throw InputError(source, "has no format line in its header");

  // Counts the body cannot hold are refused before anything is allocated.
  PlyBody body(text, pos, *format, source);
  for (const PlyElement& e : elements) {
    size_t least = 0;  // bytes an element takes at the least
    for (const PlyProperty& p : e.properties)
      least += *format == PlyFormat::kAscii ? 2 : (p.list_count ? plySize(*p.list_count) : plySize(p.type));
    if (least > 0 && e.count > body.remaining() / least)
      throw InputError(source, "announces " + std::to_string(e.count) + " " + e.name.substr(0, 40) + " elements but holds " +
                                   std::to_string(body.remaining()) + " bytes after its header",
                       "the file is truncated or its header is wrong");
  }

  TriangleMesh mesh;
  for (const PlyElement& e : elements) {
    if (e.properties.empty()) continue;  // takes no bytes, whatever its count
    const bool vertices = e.name == "vertex", faces = e.name == "face";
    int x = -1, y = -1, z = -1, indices = -1;
    for (int k = 0; k < static_cast<int>(e.properties.size()); ++k) {
      const PlyProperty& p = e.properties[k];
      if (vertices && !p.list_count) {
        if (p.name == "x") x = k;
        if (p.name == "y") y = k;
        if (p.name == "z") z = k;
      }
      if (faces && p.list_count && (p.name == "vertex_indices" || p.name == "vertex_index")) indices = k;
    }
    if (vertices && (x < 0 || y < 0 || z < 0)) throw InputError(source, "vertex element lacks x, y or z");
    if (vertices) mesh.vertices.reserve(e.count);
    std::vector<int> polygon;
    for (std::uint64_t i = 0; i < e.count; ++i) {
      Eigen::Vector3d v = Eigen::Vector3d::Zero();
      for (int k = 0; k < static_cast<int>(e.properties.size()); ++k) {
        const PlyProperty& p = e.properties[k];
        const PlyPlace at{e.name, i, p.name};
        if (!p.list_count) {
          const double value = body.scalar(p.type, at);
          if (k == x) v.x() = value;
          if (k == y) v.y() = value;
          if (k == z) v.z() = value;
          continue;
        }
        const double count = body.scalar(*p.list_count, at);
        if (!(count >= 0.0 && count == std::floor(count) && count <= static_cast<double>(body.remaining())))
          throw InputError(source, at.text() + " has a length of " + formatNumber(count), "the file is corrupt");
        polygon.clear();
        for (int item = 0; item < static_cast<int>(count); ++item) {
          const double index = body.scalar(p.type, at);
          if (k != indices) continue;
          if (!(index >= 0.0 && index < static_cast<double>(std::numeric_limits<int>::max()) && index == std::floor(index)))
            throw InputError(source, at.text() + " holds vertex index " + formatNumber(index));
          polygon.push_back(static_cast<int>(index));
        }
        for (size_t t = 1; t + 1 < polygon.size(); ++t)  // fan-triangulate polygons
          mesh.faces.push_back({polygon[0], polygon[t], polygon[t + 1]});
      }
      if (vertices) mesh.vertices.push_back(scale * v);
    }
  }
  return mesh;
}

// --- OBJ --------------------------------------------------------------------------------------

TriangleMesh readObj(const std::string& text, const std::string& source, double scale) {
  TriangleMesh mesh;
  std::istringstream lines(text);
  std::string line;
  std::vector<int> polygon;
  for (int line_number = 1; std::getline(lines, line); ++line_number) {
    if (const size_t hash = line.find('#'); hash != std::string::npos) line.resize(hash);
    std::istringstream words(line);
    std::string keyword;
    words >> keyword;
    const std::string where = source + ": line " + std::to_string(line_number);
    if (keyword == "v") {
      Eigen::Vector3d v;
      for (int a = 0; a < 3; ++a) {
        std::string token;
        words >> token;
        char* stop = nullptr;
        v[a] = std::strtod(token.c_str(), &stop);
        if (token.empty() || *stop != '\0') throw InputError(where, "a vertex needs three numbers");
      }
      mesh.vertices.push_back(scale * v);
    } else if (keyword == "f") {
      polygon.clear();
      std::string ref;
      while (words >> ref) {
        const std::string first = ref.substr(0, ref.find('/'));  // i, i/t, i/t/n, i//n
        char* stop = nullptr;
        errno = 0;
        const long index = std::strtol(first.c_str(), &stop, 10);
        if (first.empty() || *stop != '\0' || errno == ERANGE || index == 0)
          throw InputError(where, "face vertex \"" + ref.substr(0, 40) + "\" is not a vertex number (1-based, or negative)");
        // Negative: counted back from the last vertex so far. Positive ones may point ahead; the
        // whole mesh's validate() checks them against the final count.
        const long resolved = index > 0 ? index - 1 : static_cast<long>(mesh.vertices.size()) + index;
        if (resolved < 0 || resolved > std::numeric_limits<int>::max())
          throw InputError(where, "face uses vertex " + std::to_string(index) + " of " + std::to_string(mesh.vertices.size()) + " so far");
        polygon.push_back(static_cast<int>(resolved));
      }
      for (size_t t = 1; t + 1 < polygon.size(); ++t) mesh.faces.push_back({polygon[0], polygon[t], polygon[t + 1]});
    }
  }
  return mesh;
}

}  // namespace

TriangleMesh loadTriangleMesh(const fs::path& path, double scale_to_m) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw InputError(path.string(), "mesh file not found");
  if (fs::is_directory(path, ec)) throw InputError(path.string(), "is a folder, expected a PLY or OBJ file");
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  if (ext != ".ply" && ext != ".obj") throw InputError(path.string(), "unknown mesh extension \"" + ext + "\"", "use .ply or .obj");
  const std::string text = readFileContents(path);
  TriangleMesh mesh = ext == ".ply" ? readPly(text, path.string(), scale_to_m) : readObj(text, path.string(), scale_to_m);
  mesh.validate(path.string());
  return mesh;
}

void saveTriangleMeshPly(const TriangleMesh& mesh, const fs::path& path) {
  std::string body = "ply\nformat binary_little_endian 1.0\nelement vertex " + std::to_string(mesh.vertices.size()) +
                     "\nproperty float x\nproperty float y\nproperty float z\nelement face " +
                     std::to_string(mesh.faces.size()) + "\nproperty list uchar int vertex_indices\nend_header\n";
  body.reserve(body.size() + 12 * mesh.vertices.size() + 13 * mesh.faces.size());
  const auto append = [&body](const void* data, size_t size) { body.append(static_cast<const char*>(data), size); };
  for (const auto& v : mesh.vertices) {
    const float xyz[3] = {static_cast<float>(v.x()), static_cast<float>(v.y()), static_cast<float>(v.z())};
    append(xyz, sizeof(xyz));
  }
  for (const auto& f : mesh.faces) {
    const unsigned char three = 3;
    append(&three, 1);
    const std::int32_t indices[3] = {f[0], f[1], f[2]};
    append(indices, sizeof(indices));
  }
  // Atomically: a temporary beside it, renamed over it.
  const fs::path temporary = path.string() + ".tmp" + std::to_string(::getpid());
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    out.write(body.data(), static_cast<std::streamsize>(body.size()));
    if (!out) {
      std::error_code ec;
      fs::remove(temporary, ec);
      throw InputError(path.string(), "cannot be written", "check that the folder is writable");
    }
  }
  std::error_code ec;
  fs::rename(temporary, path, ec);
  if (ec) {
    fs::remove(temporary, ec);
    throw InputError(path.string(), "cannot be written", "check that the folder is writable");
  }
}

}  // namespace hoi
