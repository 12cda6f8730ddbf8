#pragma once
// .oni playback and live RGB-D devices through OpenNI2, behind the FrameSource interface.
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

class OpenNISource : public FrameSource {
 public:
  // Plays a .oni recording. Throws InputError naming the path when it does not exist or is not a
  // recording OpenNI2 can play.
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
