#pragma once
// Reading and writing JSON files with errors that name the file, and atomic writes.
#include <Eigen/Core>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

namespace hoi {

// Parses a JSON file; throws InputError naming the file (missing, unreadable, malformed + line).
nlohmann::json readJsonFile(const std::filesystem::path& path);
// The same, and a key that appears twice in one object is an error naming it (nlohmann would
// silently keep the last one). For hand-edited files such as fingertip labels.
nlohmann::json readJsonFileRejectingDuplicateKeys(const std::filesystem::path& path);

// Writes text to `path` atomically: a temporary file in the same folder, flushed, then renamed.
void writeFileAtomically(const std::filesystem::path& path, const std::string& contents);
// indent: spaces per level (2), or -1 for one line (large machine-written files).
void writeJsonFileAtomically(const std::filesystem::path& path, const nlohmann::json& json, int indent = 2);

// Typed field access that names "source: field" on a missing key or a wrong type.
const nlohmann::json& requireField(const nlohmann::json& object, const std::string& key,
                                   const std::string& context);
double requireNumber(const nlohmann::json& object, const std::string& key,
                     const std::string& context);
int requireInt(const nlohmann::json& object, const std::string& key, const std::string& context);
std::string requireString(const nlohmann::json& object, const std::string& key,
                          const std::string& context);

// Optional fields: `fallback` when the key is absent or null; InputError naming "context: key" when
// it holds another type (a number must also be finite).
std::string optionalString(const nlohmann::json& object, const std::string& key, const std::string& fallback,
                           const std::string& context);
double optionalNumber(const nlohmann::json& object, const std::string& key, double fallback, const std::string& context);
int optionalInt(const nlohmann::json& object, const std::string& key, int fallback, const std::string& context);
bool optionalBool(const nlohmann::json& object, const std::string& key, bool fallback, const std::string& context);

[[noreturn]] void throwJsonShapeError(const std::string& source, const std::string& library_message);
// Runs a reader's parsing of `source`; a value of the wrong type or shape that it met through
// nlohmann's own accessors (get<T>, at) becomes an InputError naming the file, never an internal
// error.
template <class Parse>
auto parseJsonReporting(const std::string& source, Parse&& parse) -> decltype(parse()) {
  try {
    return parse();
  } catch (const nlohmann::json::exception& e) {
    throwJsonShapeError(source, e.what());
  }
}

// 4x4 matrices as a list of four rows.
nlohmann::json matrixToJson(const Eigen::Matrix4d& m);
Eigen::Matrix4d matrixFromJson(const nlohmann::json& json, const std::string& context);

}  // namespace hoi
