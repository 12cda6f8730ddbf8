#include "io/openni_source.h"

#include <OpenNI.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <mutex>
#include <sstream>
#include <opencv2/imgproc.hpp>

#include "base/error.h"
#include "base/json_io.h"
#include "io/openni_device_name.h"
#include "io/sequence_folder.h"

namespace hoi {
namespace {

// OpenNI2 keeps library-wide state (its loaded drivers). It is initialised on first use and
// left up until the process ends: OpenNI::shutdown() unloads the drivers while they still own
// memory, and initialize() is cheap to call again (it returns at once when already up).
void ensureOpenNIInitialised() {
  static std::mutex mutex;  // guards OpenNI2's own global state, not ours
  std::lock_guard<std::mutex> lock(mutex);
  if (openni::OpenNI::initialize() != openni::STATUS_OK)
    throw InputError("OpenNI2", std::string("cannot initialise: ") + openni::OpenNI::getExtendedError(),
                     "check that libopenni2-0 and its drivers are installed");
}

struct OpenNIUser {
  OpenNIUser() { ensureOpenNIInitialised(); }
};

PinholeIntrinsics intrinsicsFromStream(const openni::VideoStream& stream) {
  const openni::VideoMode mode = stream.getVideoMode();
  PinholeIntrinsics k;
  k.width = mode.getResolutionX();
  k.height = mode.getResolutionY();
  const double hfov = stream.getHorizontalFieldOfView();
  const double vfov = stream.getVerticalFieldOfView();
  // Pinhole from the reported fields of view: f = (size / 2) / tan(fov / 2).
  k.fx = hfov > 0 ? 0.5 * k.width / std::tan(0.5 * hfov) : 525.0 * k.width / 640.0;
  k.fy = vfov > 0 ? 0.5 * k.height / std::tan(0.5 * vfov) : k.fx;
  k.cx = 0.5 * k.width - 0.5;
  k.cy = 0.5 * k.height - 0.5;
  return k;
}

// The name of the device a stream came from: the recording's "oniOriginalDevice" (OpenNI2's
// ONI_FILE_PROPERTY_ORIGINAL_DEVICE, not in its installed headers), else the device's own.
constexpr int kOriginalDeviceProperty = 0x00010001;
std::string deviceNameOf(openni::Device& device, openni::VideoStream& stream, bool is_file) {
  if (is_file) {
    char name[ONI_MAX_STR] = {};
    int size = sizeof(name);
    if (stream.getProperty(kOriginalDeviceProperty, name, &size) == openni::STATUS_OK)
      return std::string(name, strnlen(name, sizeof(name)));
    return {};
  }
  return device.getDeviceInfo().getName();
}

double depthScaleOf(openni::PixelFormat format, const std::string& where) {
  switch (format) {
    case openni::PIXEL_FORMAT_DEPTH_1_MM: return 0.001;
    case openni::PIXEL_FORMAT_DEPTH_100_UM: return 0.0001;
    default:
      throw InputError(where, "depth stream pixel format " + std::to_string(format) +
                                  " is not a 16-bit depth format");
  }
}

}  // namespace

std::vector<OpenNIDeviceDescription> listOpenNIDevices() {
  OpenNIUser user;
  openni::Array<openni::DeviceInfo> devices;
  openni::OpenNI::enumerateDevices(&devices);
  std::vector<OpenNIDeviceDescription> out;
  for (int i = 0; i < devices.getSize(); ++i)
    out.push_back({devices[i].getUri(), devices[i].getName(), devices[i].getVendor()});
  return out;
}

struct OpenNISource::Impl {
  OpenNIUser user;
  openni::Device device;
  openni::VideoStream depth;
  openni::VideoStream color;
  bool has_color = false;
  bool is_file = false;
  std::string origin;
  SequenceInfo info;
  int next_index = 0;

  ~Impl() {
    if (has_color) {
      color.stop();
      color.destroy();
    }
    if (depth.isValid()) {
      depth.stop();
      depth.destroy();
    }
    if (device.isValid()) device.close();
  }

  void start(const std::string& where) {
    if (!device.hasSensor(openni::SENSOR_DEPTH))
      throw InputError(where, "has no depth stream");
    if (depth.create(device, openni::SENSOR_DEPTH) != openni::STATUS_OK)
      throw InputError(where, std::string("cannot open the depth stream: ") +
                                  openni::OpenNI::getExtendedError());
    if (device.hasSensor(openni::SENSOR_COLOR) &&
        color.create(device, openni::SENSOR_COLOR) == openni::STATUS_OK)
      has_color = true;
    if (!is_file && has_color &&
        device.isImageRegistrationModeSupported(openni::IMAGE_REGISTRATION_DEPTH_TO_COLOR))
      device.setImageRegistrationMode(openni::IMAGE_REGISTRATION_DEPTH_TO_COLOR);
    if (depth.start() != openni::STATUS_OK)
      throw InputError(where, std::string("cannot start the depth stream: ") +
                                  openni::OpenNI::getExtendedError());
    if (has_color && color.start() != openni::STATUS_OK) has_color = false;

    info.name = std::filesystem::path(where).stem().string();
    info.cameras.depth = intrinsicsFromStream(depth);
    info.depth_scale_m = depthScaleOf(depth.getVideoMode().getPixelFormat(), where);
    const int fps = depth.getVideoMode().getFps();
    info.fps = fps > 0 ? fps : 30.0;
    if (has_color) info.cameras.color = intrinsicsFromStream(color);
    // With registration on (devices) or in recordings made with it, depth and colour share a
    // viewpoint: identity extrinsics.
    info.cameras.depth_to_color = Eigen::Isometry3d::Identity();
    info.frame_count = -1;
    // A hoi sequence served by the project's virtual device, or recorded from it: its own cameras,
    // depth unit and name (io/openni_device_name.h).
    if (const std::optional<SequenceInfo> named = sequenceInfoFromOpenNIDeviceName(
            deviceNameOf(device, depth, is_file), info.cameras.depth.width, info.cameras.depth.height,
            has_color ? info.cameras.color->width : 0, has_color ? info.cameras.color->height : 0)) {
      info.name = named->name;
      info.cameras = named->cameras;
      info.depth_scale_m = named->depth_scale_m;
      info.fps = named->fps;
    }
    if (is_file) {
      openni::PlaybackControl* playback = device.getPlaybackControl();
      playback->setRepeatEnabled(false);
      playback->setSpeed(-1.0f);  // manual: a frame is delivered per readFrame, no real-time clock
      info.frame_count = playback->getNumberOfFrames(depth);
    }
  }

  // A recording made by recordSequenceToOni: the sequence.json beside it gives what the file
  // cannot hold (the intrinsics, the raw depth unit, depth_to_color, the name).
  void useSequenceSidecar(const std::string& oni_path) {
    const std::filesystem::path sidecar = oniSequenceSidecar(oni_path);
    if (!std::filesystem::exists(sidecar)) return;
    const SequenceInfo described = sequenceInfoFromJson(readJsonFile(sidecar), sidecar.string());
    const bool same_sizes =
        described.cameras.depth.width == info.cameras.depth.width && described.cameras.depth.height == info.cameras.depth.height &&
        described.hasColor() == has_color &&
        (!has_color || (described.cameras.color->width == info.cameras.color->width &&
                        described.cameras.color->height == info.cameras.color->height));
    if (!same_sizes)
      throw InputError(sidecar.string(), "describes other image sizes than the recording " + oni_path,
                       "delete it (the recording is then read with the cameras OpenNI2 reports) or record again");
    info.name = described.name;
    info.cameras = described.cameras;
    info.depth_scale_m = described.depth_scale_m;
    info.fps = described.fps;
  }

  // Waits up to kFrameWaitMs for a frame of `stream`: readFrame alone blocks for ever when OpenNI2's
  // player drops a recording's frames (a stream recorded without a cropping property) or the file
  // is damaged.
  static constexpr int kFrameWaitMs = 5000;
  bool frameArrives(openni::VideoStream& stream) {
    openni::VideoStream* streams[] = {&stream};
    int ready = -1;
    return openni::OpenNI::waitForAnyStream(streams, 1, &ready, kFrameWaitMs) == openni::STATUS_OK;
  }

  Frame readCurrent(int index) {
    if (is_file && !frameArrives(depth))
      throw InputError(origin, "delivers no depth frame " + std::to_string(index) + " within 5 s",
                       "the recording is damaged, or its driver wrote streams OpenNI2's player drops (one "
                       "without a cropping property); record it again");
    openni::VideoFrameRef depth_frame;
    if (depth.readFrame(&depth_frame) != openni::STATUS_OK || !depth_frame.isValid())
      throw InputError(origin, "stopped delivering depth frames at frame " + std::to_string(index),
                       is_file ? "the recording may be truncated"
                               : "the device may have been unplugged; reconnect it");
    Frame frame;
    frame.index = index;
    frame.timestamp_s = depth_frame.getTimestamp() * 1e-6;
    cv::Mat wrapped(depth_frame.getHeight(), depth_frame.getWidth(), CV_16UC1,
                    const_cast<void*>(depth_frame.getData()),
                    static_cast<size_t>(depth_frame.getStrideInBytes()));
    frame.depth = wrapped.clone();
    if (has_color && (!is_file || frameArrives(color))) {
      openni::VideoFrameRef color_frame;
      if (color.readFrame(&color_frame) == openni::STATUS_OK && color_frame.isValid() &&
          color_frame.getVideoMode().getPixelFormat() == openni::PIXEL_FORMAT_RGB888) {
        cv::Mat rgb(color_frame.getHeight(), color_frame.getWidth(), CV_8UC3,
                    const_cast<void*>(color_frame.getData()),
                    static_cast<size_t>(color_frame.getStrideInBytes()));
        cv::cvtColor(rgb, frame.color, cv::COLOR_RGB2BGR);
      }
    }
    return frame;
  }
};

OpenNISource::OpenNISource(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
OpenNISource::~OpenNISource() = default;

std::unique_ptr<OpenNISource> OpenNISource::openFile(const std::string& oni_path) {
  std::error_code ec;
  if (!std::filesystem::exists(oni_path, ec))
    throw InputError(oni_path, "OpenNI2 recording not found", "check the path of the .oni file");
  if (std::filesystem::is_directory(oni_path, ec))
    throw InputError(oni_path, "is a folder, expected an .oni recording");
  auto impl = std::make_unique<Impl>();
  impl->is_file = true;
  impl->origin = oni_path;
  if (impl->device.open(oni_path.c_str()) != openni::STATUS_OK || !impl->device.isFile())
    throw InputError(oni_path, std::string("OpenNI2 cannot play this file: ") +
                                   openni::OpenNI::getExtendedError(),
                     "is it an .oni recording?");
  impl->start(oni_path);
  impl->useSequenceSidecar(oni_path);
  return std::unique_ptr<OpenNISource>(new OpenNISource(std::move(impl)));
}

std::unique_ptr<OpenNISource> OpenNISource::openDevice(const std::string& uri) {
  auto impl = std::make_unique<Impl>();
  std::string target = uri;  // a URI given is opened as it is: drivers may know it without listing it
  if (target.empty()) {
    openni::Array<openni::DeviceInfo> devices;
    openni::OpenNI::enumerateDevices(&devices);
    if (devices.getSize() == 0)
      throw InputError("OpenNI2 device", "no OpenNI2 device connected",
                       "plug in a depth camera (check `lsusb` and udev permissions) or play a "
                       "recording with an .oni file or a sequence folder");
    target = devices[0].getUri();
  }
  impl->origin = "OpenNI2 device " + target;
  if (impl->device.open(target.c_str()) != openni::STATUS_OK)
    throw InputError(impl->origin, std::string("cannot be opened: ") +
                                       openni::OpenNI::getExtendedError(),
                     "check that no other program uses the camera");
  impl->start(impl->origin);
  return std::unique_ptr<OpenNISource>(new OpenNISource(std::move(impl)));
}

const SequenceInfo& OpenNISource::info() const { return impl_->info; }
bool OpenNISource::isSeekable() const { return impl_->is_file; }

Frame OpenNISource::read(int index) {
  if (!impl_->is_file)
    throw InputError(impl_->origin, "a live device cannot seek", "record it to a folder first");
  if (index < 0 || index >= impl_->info.frame_count)
    throw InputError(impl_->origin, "frame " + std::to_string(index) + " is out of range");
  openni::PlaybackControl* playback = impl_->device.getPlaybackControl();
  playback->seek(impl_->depth, index);
  if (impl_->has_color) playback->seek(impl_->color, index);
  impl_->next_index = index + 1;
  return impl_->readCurrent(index);
}

std::optional<Frame> OpenNISource::next() {
  if (impl_->is_file) {
    if (impl_->next_index >= impl_->info.frame_count) return std::nullopt;
    const int index = impl_->next_index++;
    return impl_->readCurrent(index);
  }
  openni::VideoStream* streams[] = {&impl_->depth};
  int ready = -1;
  if (openni::OpenNI::waitForAnyStream(streams, 1, &ready, 2000) != openni::STATUS_OK)
    throw InputError(impl_->origin, "no frame for 2 s", "the camera may have been unplugged");
  return impl_->readCurrent(impl_->next_index++);
}

std::string OpenNISource::describe() const {
  return impl_->is_file ? "OpenNI2 recording " + impl_->origin : impl_->origin;
}

std::string virtualDeviceUri(const std::filesystem::path& folder, double speed, int unplug_after) {
  std::string uri = "hoi-sequence://" + std::filesystem::absolute(folder).lexically_normal().string();
  char separator = '?';
  if (speed != 1.0) {
    std::ostringstream s;
    s << speed;
    uri += separator + ("speed=" + s.str());
    separator = '&';
  }
  if (unplug_after >= 0) uri += separator + ("unplug_after=" + std::to_string(unplug_after));
  return uri;
}

std::filesystem::path oniSequenceSidecar(const std::filesystem::path& oni) { return oni.string() + ".sequence.json"; }

namespace {

// One recording of the folder's frames into `oni`, the virtual device playing at `speed`.
void recordOnce(const std::filesystem::path& folder, const SequenceInfo& sequence, const std::filesystem::path& oni,
                double speed, const std::function<void(int, int)>& progress) {
  const std::string uri = virtualDeviceUri(folder, speed);
  openni::Device device;
  if (device.open(uri.c_str()) != openni::STATUS_OK)
    throw InputError("OpenNI2 virtual device " + uri, std::string("cannot be opened: ") + openni::OpenNI::getExtendedError(),
                     "run the hoi of a build (it loads build/openni2, where the driver libHoiSequence.so.0 is)");
  openni::VideoStream depth, color;
  const bool has_color = sequence.hasColor();
  if (depth.create(device, openni::SENSOR_DEPTH) != openni::STATUS_OK ||
      (has_color && color.create(device, openni::SENSOR_COLOR) != openni::STATUS_OK))
    throw InputError(uri, std::string("cannot open its streams: ") + openni::OpenNI::getExtendedError());
  openni::Recorder recorder;
  if (recorder.create(oni.c_str()) != openni::STATUS_OK)
    throw InputError(oni.string(), "cannot be created", "check that its folder exists and is writable");
  recorder.attach(depth, false);
  if (has_color) recorder.attach(color, false);
  recorder.start();
  depth.start();  // the device plays from frame 0 once both streams run
  if (has_color) color.start();
  // Until the last frame reached both streams (the recorder sees every frame as it arrives).
  const int last = sequence.frame_count - 1;
  int depth_seen = -1, color_seen = has_color ? -1 : last;
  while (depth_seen < last || color_seen < last) {
    openni::VideoStream* streams[] = {&depth, &color};
    int ready = -1;
    if (openni::OpenNI::waitForAnyStream(streams, has_color ? 2 : 1, &ready, 5000) != openni::STATUS_OK) {
      recorder.stop();
      throw InputError(uri, "stopped after frame " + std::to_string(std::min(depth_seen, color_seen)) + " of " +
                                std::to_string(sequence.frame_count),
                       "check the frames of the folder with hoi info");
    }
    openni::VideoFrameRef frame;
    if (streams[ready]->readFrame(&frame) != openni::STATUS_OK) continue;
    (ready == 0 ? depth_seen : color_seen) = frame.getFrameIndex();
    if (progress && ready == 0) progress(depth_seen + 1, sequence.frame_count);
  }
  recorder.stop();
  recorder.destroy();  // writes the seek tables and closes the file
  depth.stop();
  if (has_color) color.stop();
}

// The frames of the stream of each kind an .oni holds (the fewest over its depth and colour).
int framesRecorded(const std::filesystem::path& oni, bool has_color) {
  openni::Device device;
  if (device.open(oni.c_str()) != openni::STATUS_OK) return 0;
  openni::VideoStream depth, color;
  if (depth.create(device, openni::SENSOR_DEPTH) != openni::STATUS_OK) return 0;
  openni::PlaybackControl* playback = device.getPlaybackControl();
  int frames = playback ? playback->getNumberOfFrames(depth) : 0;
  if (has_color) frames = color.create(device, openni::SENSOR_COLOR) == openni::STATUS_OK
                              ? std::min(frames, playback->getNumberOfFrames(color))
                              : 0;
  return frames;
}

}  // namespace

int recordSequenceToOni(const std::filesystem::path& folder, const std::filesystem::path& oni,
                        const std::function<void(int, int)>& progress) {
  const SequenceInfo sequence = SequenceFolderSource(folder).info();  // throws naming the folder
  OpenNIUser user;
  // OpenNI2's recorder now and then drops a frame of a device that plays as fast as it can while the
  // machine is busy (4 of 5 frames, once in some hundred runs): the file is counted, and recorded
  // again, the last time at the sequence's own rate.
  int recorded = 0;
  for (const double speed : {0.0, 0.0, 1.0}) {
    recordOnce(folder, sequence, oni, speed, progress);
    recorded = framesRecorded(oni, sequence.hasColor());
    if (recorded == sequence.frame_count) break;
  }
  if (recorded != sequence.frame_count)
    throw InputError(oni.string(), "holds " + std::to_string(recorded) + " of the folder's " +
                                       std::to_string(sequence.frame_count) + " frames after three recordings",
                     "check the folder's frames with hoi info, and free the machine's load");
  writeJsonFileAtomically(oniSequenceSidecar(oni), sequenceInfoToJson(sequence));
  return sequence.frame_count;
}

}  // namespace hoi
