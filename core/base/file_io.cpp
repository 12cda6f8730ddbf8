#include "base/file_io.h"

#include <fstream>
#include <sstream>
#include <system_error>

#include "base/error.h"

namespace hoi {

std::string readFileContents(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw InputError(path.string(), "file not found", "check the path");
  if (std::filesystem::is_directory(path, ec)) throw InputError(path.string(), "is a folder, expected a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string(), "cannot be opened for reading", "check its permissions");
  std::stringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) throw InputError(path.string(), "read error");
  return buffer.str();
}

}  // namespace hoi
