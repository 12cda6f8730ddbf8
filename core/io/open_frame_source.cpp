#include "io/open_frame_source.h"

#include <filesystem>

#include "base/error.h"
#include "io/openni_source.h"
#include "io/sequence_folder.h"

namespace hoi {

std::unique_ptr<FrameSource> openFrameSource(const std::string& spec) {
  if (spec.empty()) throw InputError("input", "no sequence given", "name a folder, an .oni file or 'device'");
  if (spec == "device") return OpenNISource::openDevice();
  if (spec.rfind("device:", 0) == 0) return OpenNISource::openDevice(spec.substr(7));
  const std::filesystem::path path(spec);
  std::string extension = path.extension().string();
  for (auto& c : extension) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (extension == ".oni") return OpenNISource::openFile(spec);
  return std::make_unique<SequenceFolderSource>(path);
}

}  // namespace hoi
