#include "base/json_io.h"

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>
#include <system_error>
#include <vector>
#include <unistd.h>

#include "base/error.h"
#include "base/file_io.h"

namespace hoi {
namespace fs = std::filesystem;

namespace {

// Parse errors, and numbers too large for a double (out_of_range 406), which the parser throws too.
[[noreturn]] void throwMalformed(const fs::path& path, const nlohmann::json::exception& e) {
  throw InputError(path.string(), std::string("malformed JSON: ") + e.what(), "fix or regenerate the file");
}

}  // namespace

nlohmann::json readJsonFile(const fs::path& path) {
  const std::string text = readFileContents(path);
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throwMalformed(path, e);
  }
}

nlohmann::json readJsonFileRejectingDuplicateKeys(const fs::path& path) {
  const std::string text = readFileContents(path);
  std::vector<std::set<std::string>> keys_per_open_object;
  std::string duplicate;
  const nlohmann::json::parser_callback_t track_keys = [&](int, nlohmann::json::parse_event_t event,
                                                           nlohmann::json& parsed) {
    using Event = nlohmann::json::parse_event_t;
    if (event == Event::object_start) keys_per_open_object.emplace_back();
    if (event == Event::object_end && !keys_per_open_object.empty()) keys_per_open_object.pop_back();
    if (event == Event::key && !keys_per_open_object.empty() &&
        !keys_per_open_object.back().insert(parsed.get<std::string>()).second && duplicate.empty())
      duplicate = parsed.get<std::string>();
    return true;
  };
  nlohmann::json json;
  try {
    json = nlohmann::json::parse(text, track_keys);
  } catch (const nlohmann::json::exception& e) {
    throwMalformed(path, e);
  }
  if (!duplicate.empty())
    throw InputError(path.string(), "key \"" + duplicate + "\" appears twice in one object",
                     "keep one entry per key");
  return json;
}

void writeFileAtomically(const fs::path& path, const std::string& contents) {
  const fs::path dir = path.has_parent_path() ? path.parent_path() : fs::path(".");
  const fs::path temp = dir / ("." + path.filename().string() + ".tmp" + std::to_string(::getpid()));
  {
    std::ofstream out(temp, std::ios::binary | std::ios::trunc);
    if (!out) throw InputError(temp.string(), "cannot be created", "check that the folder is writable");
    out << contents;
    out.flush();
    if (!out) {
      std::error_code ignored;
      fs::remove(temp, ignored);
      throw InputError(temp.string(), "write failed", "check free disk space");
    }
  }
  // fsync so that a crash after rename cannot leave an empty file.
  if (FILE* f = std::fopen(temp.c_str(), "rb")) {
    ::fsync(fileno(f));
    std::fclose(f);
  }
  std::error_code ec;
  fs::rename(temp, path, ec);
  if (ec) {
    fs::remove(temp, ec);
    throw InputError(path.string(), "cannot be replaced: " + ec.message());
  }
}

void writeJsonFileAtomically(const fs::path& path, const nlohmann::json& json, int indent) {
  writeFileAtomically(path, json.dump(indent) + "\n");
}

const nlohmann::json& requireField(const nlohmann::json& object, const std::string& key,
                                   const std::string& context) {
  if (!object.is_object()) throw InputError(context, "must be a JSON object");
  const auto it = object.find(key);
  if (it == object.end()) throw InputError(context + ": " + key, "missing field");
  return *it;
}

double requireNumber(const nlohmann::json& object, const std::string& key,
                     const std::string& context) {
  const auto& value = requireField(object, key, context);
  if (!value.is_number()) throw InputError(context + ": " + key, "must be a number");
  const double number = value.get<double>();
  if (!std::isfinite(number)) throw InputError(context + ": " + key, "must be finite");
  return number;
}

int requireInt(const nlohmann::json& object, const std::string& key, const std::string& context) {
  const auto& value = requireField(object, key, context);
  if (!value.is_number_integer()) throw InputError(context + ": " + key, "must be an integer");
  return value.get<int>();
}

std::string requireString(const nlohmann::json& object, const std::string& key,
                          const std::string& context) {
  const auto& value = requireField(object, key, context);
  if (!value.is_string()) throw InputError(context + ": " + key, "must be a string");
  return value.get<std::string>();
}

namespace {
const nlohmann::json* presentField(const nlohmann::json& object, const std::string& key, const std::string& context) {
  if (!object.is_object()) throw InputError(context, "must be a JSON object");
  const auto it = object.find(key);
  return it == object.end() || it->is_null() ? nullptr : &*it;
}
}  // namespace

std::string optionalString(const nlohmann::json& object, const std::string& key, const std::string& fallback,
                           const std::string& context) {
  const nlohmann::json* value = presentField(object, key, context);
  if (!value) return fallback;
  if (!value->is_string()) throw InputError(context + ": " + key, "must be a string, got " + std::string(value->type_name()));
  return value->get<std::string>();
}

double optionalNumber(const nlohmann::json& object, const std::string& key, double fallback, const std::string& context) {
  const nlohmann::json* value = presentField(object, key, context);
  if (!value) return fallback;
  if (!value->is_number()) throw InputError(context + ": " + key, "must be a number, got " + std::string(value->type_name()));
  const double number = value->get<double>();
  if (!std::isfinite(number)) throw InputError(context + ": " + key, "must be finite");
  return number;
}

int optionalInt(const nlohmann::json& object, const std::string& key, int fallback, const std::string& context) {
  const nlohmann::json* value = presentField(object, key, context);
  if (!value) return fallback;
  if (!value->is_number_integer()) throw InputError(context + ": " + key, "must be an integer, got " + std::string(value->type_name()));
  return value->get<int>();
}

bool optionalBool(const nlohmann::json& object, const std::string& key, bool fallback, const std::string& context) {
  const nlohmann::json* value = presentField(object, key, context);
  if (!value) return fallback;
  if (!value->is_boolean()) throw InputError(context + ": " + key, "must be true or false, got " + std::string(value->type_name()));
  return value->get<bool>();
}

void throwJsonShapeError(const std::string& source, const std::string& library_message) {
  throw InputError(source, "holds a value of the wrong type or shape (" + library_message + ")",
                   "fix the file: docs/formats.md lists each field and its type");
}

nlohmann::json matrixToJson(const Eigen::Matrix4d& m) {
  nlohmann::json rows = nlohmann::json::array();
  for (int r = 0; r < 4; ++r) rows.push_back({m(r, 0), m(r, 1), m(r, 2), m(r, 3)});
  return rows;
}

Eigen::Matrix4d matrixFromJson(const nlohmann::json& json, const std::string& context) {
  if (!json.is_array() || json.size() != 4)
    throw InputError(context, "must be a list of 4 rows of 4 numbers");
  Eigen::Matrix4d m;
  for (int r = 0; r < 4; ++r) {
    const auto& row = json[r];
    if (!row.is_array() || row.size() != 4)
      throw InputError(context, "row " + std::to_string(r) + " must have 4 numbers");
    for (int c = 0; c < 4; ++c) {
      if (!row[c].is_number())
        throw InputError(context, "entry (" + std::to_string(r) + "," + std::to_string(c) +
                                      ") is not a number");
      m(r, c) = row[c].get<double>();
    }
  }
  return m;
}

}  // namespace hoi
