// An OpenNI2 driver (OniDriverAPI) that serves a sequence folder as a depth and colour camera: the
// virtual device behind `hoi convert SEQ OUT.oni`, and a camera without hardware for the
// workbench's capture and the tests (docs/formats.md, "OpenNI2").
//
// URI: hoi-sequence://ABSOLUTE_FOLDER[?speed=S][&unplug_after=N]
//   speed         frames per second as a multiple of the sequence's fps (default 1; 0: as fast as
//                 it can read them);
//   unplug_after  after N frames the device reports itself disconnected and stops (an unplug).
// The device plays the folder once, from frame 0, when every stream created on it has been started
// (so that a recorder attached before the start sees frame 0 of each), then stops delivering.
// With HOI_OPENNI_SEQUENCE=FOLDER in the environment it is listed as connected from the start.
#include <Driver/OniDriverAPI.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "io/openni_device_name.h"
#include "io/sequence_folder.h"

// ONI_EXPORT_DRIVER allocates the driver with OpenNI's own XnLib macros, which are not installed.
#define XN_NEW(type, arg) new type(arg)
#define XN_DELETE(pointer) delete (pointer)

namespace hoi::openni_driver {
namespace {

constexpr const char* kUriPrefix = "hoi-sequence://";

struct DeviceOptions {
  std::filesystem::path folder;
  double speed = 1.0;
  int unplug_after = -1;
};

std::optional<DeviceOptions> parseUri(const std::string& uri) {
  if (uri.rfind(kUriPrefix, 0) != 0) return std::nullopt;
  DeviceOptions options;
  const std::string rest = uri.substr(std::strlen(kUriPrefix));
  const size_t query = rest.find('?');
  options.folder = rest.substr(0, query);
  if (query == std::string::npos) return options;
  std::string parameters = rest.substr(query + 1);
  while (!parameters.empty()) {
    const size_t end = parameters.find('&');
    const std::string item = parameters.substr(0, end);
    parameters = end == std::string::npos ? std::string() : parameters.substr(end + 1);
    const size_t equals = item.find('=');
    if (equals == std::string::npos) return std::nullopt;
    const std::string key = item.substr(0, equals), value = item.substr(equals + 1);
    char* parsed_end = nullptr;
    const double number = std::strtod(value.c_str(), &parsed_end);
    if (parsed_end == value.c_str() || *parsed_end != '\0' || !std::isfinite(number) || number < 0) return std::nullopt;
    if (key == "speed")
      options.speed = number;
    else if (key == "unplug_after")
      options.unplug_after = static_cast<int>(number);
    else
      return std::nullopt;
  }
  return options;
}

class SequenceDevice;

class SequenceStream : public oni::driver::StreamBase {
 public:
  SequenceStream(SequenceDevice& device, OniSensorType type, OniVideoMode mode, const PinholeIntrinsics& k)
      : device_(device), type_(type), mode_(mode) {
    horizontal_fov_ = static_cast<float>(2.0 * std::atan(0.5 * k.width / k.fx));
    vertical_fov_ = static_cast<float>(2.0 * std::atan(0.5 * k.height / k.fy));
  }

  OniStatus start() override;
  void stop() override { started_ = false; }
  bool started() const { return started_; }
  OniSensorType type() const { return type_; }

  OniBool isPropertySupported(int id) override {
    return id == ONI_STREAM_PROPERTY_VIDEO_MODE || id == ONI_STREAM_PROPERTY_HORIZONTAL_FOV ||
           id == ONI_STREAM_PROPERTY_VERTICAL_FOV || id == ONI_STREAM_PROPERTY_CROPPING ||
           id == ONI_STREAM_PROPERTY_MIRRORING || (type_ == ONI_SENSOR_DEPTH && id == ONI_STREAM_PROPERTY_MAX_VALUE);
  }
  OniStatus getProperty(int id, void* data, int* size) override {
    switch (id) {
      // Cropping (off) and mirroring (off) are answered so that openni::Recorder records them:
      // OpenNI2's file player drops every frame of a stream whose recording has no cropping.
      case ONI_STREAM_PROPERTY_CROPPING: {
        const OniCropping none{FALSE, 0, 0, mode_.resolutionX, mode_.resolutionY};
        return copyOut(&none, sizeof(none), data, size);
      }
      case ONI_STREAM_PROPERTY_MIRRORING: {
        const OniBool off = FALSE;
        return copyOut(&off, sizeof(off), data, size);
      }
      case ONI_STREAM_PROPERTY_VIDEO_MODE: return copyOut(&mode_, sizeof(mode_), data, size);
      case ONI_STREAM_PROPERTY_HORIZONTAL_FOV: return copyOut(&horizontal_fov_, sizeof(float), data, size);
      case ONI_STREAM_PROPERTY_VERTICAL_FOV: return copyOut(&vertical_fov_, sizeof(float), data, size);
      case ONI_STREAM_PROPERTY_MAX_VALUE:
        if (type_ != ONI_SENSOR_DEPTH) return ONI_STATUS_NOT_SUPPORTED;
        return copyOut(&kMaxDepth, sizeof(int), data, size);
      default: return ONI_STATUS_NOT_SUPPORTED;
    }
  }
  OniStatus setProperty(int id, const void* data, int size) override {
    // The sequence has one mode: setting it is accepted only unchanged.
    if (id != ONI_STREAM_PROPERTY_VIDEO_MODE || size != static_cast<int>(sizeof(OniVideoMode))) return ONI_STATUS_NOT_SUPPORTED;
    const OniVideoMode& asked = *static_cast<const OniVideoMode*>(data);
    return asked.pixelFormat == mode_.pixelFormat && asked.resolutionX == mode_.resolutionX &&
                   asked.resolutionY == mode_.resolutionY && asked.fps == mode_.fps
               ? ONI_STATUS_OK
               : ONI_STATUS_NOT_SUPPORTED;
  }

  // One frame of the sequence (CV_16UC1 depth, or BGR colour sent as RGB888).
  void deliver(const cv::Mat& image, int index, std::uint64_t timestamp_us) {
    OniFrame* frame = getServices().acquireFrame();
    if (!frame) return;
    const size_t row_bytes = image.cols * image.elemSize();
    cv::Mat out(image.rows, image.cols, image.type(), frame->data, row_bytes);
    if (type_ == ONI_SENSOR_COLOR)
      cv::cvtColor(image, out, cv::COLOR_BGR2RGB);
    else
      image.copyTo(out);
    frame->dataSize = static_cast<int>(row_bytes * image.rows);
    frame->sensorType = type_;
    frame->timestamp = timestamp_us;
    frame->frameIndex = index;
    frame->width = image.cols;
    frame->height = image.rows;
    frame->videoMode = mode_;
    frame->croppingEnabled = FALSE;
    frame->cropOriginX = frame->cropOriginY = 0;
    frame->stride = static_cast<int>(row_bytes);
    raiseNewFrame(frame);
    getServices().releaseFrame(frame);
  }

 private:
  static constexpr int kMaxDepth = 65535;
  static OniStatus copyOut(const void* value, int value_size, void* data, int* size) {
    if (*size < value_size) return ONI_STATUS_BAD_PARAMETER;
    std::memcpy(data, value, value_size);
    *size = value_size;
    return ONI_STATUS_OK;
  }
  SequenceDevice& device_;
  OniSensorType type_;
  OniVideoMode mode_;
  float horizontal_fov_ = 0.0f, vertical_fov_ = 0.0f;
  std::atomic<bool> started_{false};
};

class SequenceDriver;

class SequenceDevice : public oni::driver::DeviceBase {
 public:
  SequenceDevice(SequenceDriver& driver, OniDeviceInfo info, DeviceOptions options, SequenceInfo sequence)
      : driver_(driver), info_(info), options_(std::move(options)), sequence_(std::move(sequence)) {
    const PinholeIntrinsics& d = sequence_.cameras.depth;
    depth_mode_ = {sequence_.depth_scale_m == 0.001 ? ONI_PIXEL_FORMAT_DEPTH_1_MM : ONI_PIXEL_FORMAT_DEPTH_100_UM, d.width,
                   d.height, static_cast<int>(std::lround(sequence_.fps))};
    sensors_.push_back({ONI_SENSOR_DEPTH, 1, &depth_mode_});
    if (sequence_.cameras.color) {
      const PinholeIntrinsics& c = *sequence_.cameras.color;
      color_mode_ = {ONI_PIXEL_FORMAT_RGB888, c.width, c.height, depth_mode_.fps};
      sensors_.push_back({ONI_SENSOR_COLOR, 1, &color_mode_});
    }
  }
  ~SequenceDevice() override {
    stopping_ = true;
    if (player_.joinable()) player_.join();
  }

  OniStatus getSensorInfoList(OniSensorInfo** infos, int* count) override {
    *infos = sensors_.data();
    *count = static_cast<int>(sensors_.size());
    return ONI_STATUS_OK;
  }
  oni::driver::StreamBase* createStream(OniSensorType type) override {
    std::lock_guard<std::mutex> lock(mutex_);
    if (type == ONI_SENSOR_DEPTH)
      streams_.push_back(std::make_unique<SequenceStream>(*this, type, depth_mode_, sequence_.cameras.depth));
    else if (type == ONI_SENSOR_COLOR && sequence_.cameras.color)
      streams_.push_back(std::make_unique<SequenceStream>(*this, type, color_mode_, *sequence_.cameras.color));
    else
      return nullptr;
    return streams_.back().get();
  }
  void destroyStream(oni::driver::StreamBase* stream) override {
    std::lock_guard<std::mutex> lock(mutex_);
    for (auto it = streams_.begin(); it != streams_.end(); ++it)
      if (it->get() == stream) {
        (*it)->stop();
        streams_.erase(it);
        return;
      }
  }

  // Starts playing once every stream created so far is started.
  void streamStarted() {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const auto& s : streams_)
      if (!s->started()) return;
    if (!player_.joinable()) player_ = std::thread([this] { play(); });
  }

 private:
  void play();
  SequenceDriver& driver_;
  OniDeviceInfo info_;
  DeviceOptions options_;
  SequenceInfo sequence_;
  OniVideoMode depth_mode_{}, color_mode_{};
  std::vector<OniSensorInfo> sensors_;
  std::mutex mutex_;
  std::vector<std::unique_ptr<SequenceStream>> streams_;
  std::thread player_;
  std::atomic<bool> stopping_{false};
};

OniStatus SequenceStream::start() {
  started_ = true;
  device_.streamStarted();
  return ONI_STATUS_OK;
}

class SequenceDriver : public oni::driver::DriverBase {
 public:
  explicit SequenceDriver(OniDriverServices* services) : DriverBase(services) {}

  OniStatus initialize(oni::driver::DeviceConnectedCallback connected, oni::driver::DeviceDisconnectedCallback disconnected,
                       oni::driver::DeviceStateChangedCallback state_changed, void* cookie) override {
    DriverBase::initialize(connected, disconnected, state_changed, cookie);
    if (const char* folder = std::getenv("HOI_OPENNI_SEQUENCE"); folder && *folder) {
      std::error_code error;
      const std::filesystem::path absolute = std::filesystem::absolute(folder, error);
      if (!error) tryDevice((kUriPrefix + absolute.string()).c_str());
    }
    return ONI_STATUS_OK;
  }

  OniStatus tryDevice(const char* uri) override {
    const std::optional<DeviceOptions> options = parseUri(uri);
    if (!options) return ONI_STATUS_ERROR;
    std::lock_guard<std::mutex> lock(mutex_);
    if (known_.count(uri)) return ONI_STATUS_OK;
    SequenceInfo sequence;
    try {
      sequence = SequenceFolderSource(options->folder).info();
    } catch (const std::exception& e) {
      getServices().errorLoggerAppend("hoi-sequence: %s", e.what());
      return ONI_STATUS_ERROR;
    }
    OniDeviceInfo info{};
    std::strncpy(info.uri, uri, ONI_MAX_STR - 1);
    std::strncpy(info.vendor, "hoi", ONI_MAX_STR - 1);
    std::strncpy(info.name, openNIDeviceName(sequence).c_str(), ONI_MAX_STR - 1);
    known_[uri] = {info, *options, sequence};
    deviceConnected(&known_[uri].info);
    return ONI_STATUS_OK;
  }

  oni::driver::DeviceBase* deviceOpen(const char* uri, const char* /*mode*/) override {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto it = known_.find(uri);
    if (it == known_.end()) return nullptr;
    return new SequenceDevice(*this, it->second.info, it->second.options, it->second.sequence);
  }
  void deviceClose(oni::driver::DeviceBase* device) override { delete device; }
  void shutdown() override {}

  // The device was "unplugged": OpenNI2 hears of it, and it is no longer listed.
  void unplug(const OniDeviceInfo& info) {
    OniDeviceInfo copy = info;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      known_.erase(info.uri);
    }
    deviceDisconnected(&copy);
  }

 private:
  struct Known {
    OniDeviceInfo info;
    DeviceOptions options;
    SequenceInfo sequence;
  };
  std::mutex mutex_;
  std::map<std::string, Known> known_;
};

void SequenceDevice::play() {
  SequenceFolderSource source(options_.folder);
  const auto start = std::chrono::steady_clock::now();
  const double period_s = options_.speed > 0.0 ? 1.0 / (sequence_.fps * options_.speed) : 0.0;
  for (int k = 0; k < sequence_.frame_count && !stopping_; ++k) {
    if (options_.unplug_after >= 0 && k >= options_.unplug_after) {
      driver_.unplug(info_);
      return;
    }
    Frame frame;
    try {
      frame = source.read(k);
    } catch (const std::exception&) {
      driver_.unplug(info_);  // a frame that cannot be read ends the stream as an unplug would
      return;
    }
    const auto timestamp_us = static_cast<std::uint64_t>(std::llround(1e6 * k / sequence_.fps));
    {
      std::lock_guard<std::mutex> lock(mutex_);
      for (const auto& stream : streams_) {
        if (!stream->started()) continue;
        if (stream->type() == ONI_SENSOR_DEPTH) stream->deliver(frame.depth, k, timestamp_us);
        if (stream->type() == ONI_SENSOR_COLOR && !frame.color.empty()) stream->deliver(frame.color, k, timestamp_us);
      }
    }
    if (period_s > 0.0) std::this_thread::sleep_until(start + std::chrono::duration<double>(period_s * (k + 1)));
  }
}

}  // namespace
}  // namespace hoi::openni_driver

ONI_EXPORT_DRIVER(hoi::openni_driver::SequenceDriver)
