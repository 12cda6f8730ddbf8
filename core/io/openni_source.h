#pragma once
// .oni playback and live RGB-D devices through OpenNI2, behind the FrameSource interface.
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "io/frame_source.h"

namespace hoi {

struct OpenNIDeviceDescription {
  std::string uri;
  std::string name;
  std::string vendor;
};

// Lists the OpenNI2 devices that are connected now (file-playback drivers list none).
std::vector<OpenNIDeviceDescription> listOpenNIDevices();

// The URI of the project's virtual OpenNI2 device serving a sequence folder (app/openni_driver):
// hoi-sequence://ABSOLUTE_FOLDER, with "?speed=S" (a multiple of the sequence's fps, 0: as fast as
// it reads) and "&unplug_after=N" (it reports an unplug after N frames) where given.
std::string virtualDeviceUri(const std::filesystem::path& folder, double speed = 1.0, int unplug_after = -1);

// Records every frame of a sequence folder to an .oni file through openni::Recorder, played by the
// virtual device (depth lossless, its raw units kept; colour uncompressed RGB888), and writes the
// folder's sequence.json beside it as OUT.oni.sequence.json (oniSequenceSidecar): an .oni holds
// neither the intrinsics nor a depth unit other than 1 mm or 0.1 mm, and OpenNISource::openFile
// reads them from there. progress(done, total). Returns the frames recorded. Throws InputError
// naming the folder, the file, or the virtual device when OpenNI2 cannot load it.
std::filesystem::path oniSequenceSidecar(const std::filesystem::path& oni);
int recordSequenceToOni(const std::filesystem::path& folder, const std::filesystem::path& oni,
                        const std::function<void(int, int)>& progress = {});

class OpenNISource : public FrameSource {
 public:
  // Plays a .oni recording, with the cameras of its sequence.json sidecar where it has one
  // (recordSequenceToOni). Throws InputError naming the path when it does not exist or is not a
  // recording OpenNI2 can play, or the sidecar when it is bad or describes other image sizes.
  static std::unique_ptr<OpenNISource> openFile(const std::string& oni_path);
  // Opens a live device: `uri` from listOpenNIDevices(), or empty for the first one. Throws
  // InputError "no OpenNI2 device connected" with what to do when there is none.
  static std::unique_ptr<OpenNISource> openDevice(const std::string& uri = {});

  ~OpenNISource() override;
  OpenNISource(const OpenNISource&) = delete;
  OpenNISource& operator=(const OpenNISource&) = delete;

  const SequenceInfo& info() const override;
  bool isSeekable() const override;
  Frame read(int index) override;
  // For a live device, waits up to 2 s for a frame and throws InputError when none comes
  // (device unplugged or stalled).
  std::optional<Frame> next() override;
  std::string describe() const override;

 private:
  struct Impl;
  explicit OpenNISource(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace hoi
