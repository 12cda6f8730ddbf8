#pragma once
// Whole files in: what every reader of a user's file starts from.
#include <filesystem>
#include <string>

namespace hoi {

// The bytes of `path`. Throws InputError naming it when it is missing, a folder or unreadable.
std::string readFileContents(const std::filesystem::path& path);

}  // namespace hoi
