#include "io/openni_source.h"

#include <OpenNI.h>

#include <cmath>
#include <filesystem>
#include <mutex>
#include <opencv2/imgproc.hpp>

#include "base/error.h"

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
    if (is_file) {
      openni::PlaybackControl* playback = device.getPlaybackControl();
      playback->setRepeatEnabled(false);
      playback->setSpeed(-1.0f);  // manual: a frame is delivered per readFrame, no real-time clock
      info.frame_count = playback->getNumberOfFrames(depth);
    }
  }

  Frame readCurrent(int index) {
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
    if (has_color) {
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
  return std::unique_ptr<OpenNISource>(new OpenNISource(std::move(impl)));
}

std::unique_ptr<OpenNISource> OpenNISource::openDevice(const std::string& uri) {
  auto impl = std::make_unique<Impl>();
  openni::Array<openni::DeviceInfo> devices;
  openni::OpenNI::enumerateDevices(&devices);
  if (devices.getSize() == 0)
    throw InputError("OpenNI2 device", "no OpenNI2 device connected",
                     "plug in a depth camera (check `lsusb` and udev permissions) or play a "
                     "recording with an .oni file or a sequence folder");
  const std::string target = uri.empty() ? std::string(devices[0].getUri()) : uri;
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

}  // namespace hoi
