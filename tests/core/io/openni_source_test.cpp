#include "io/openni_source.h"

#include <gtest/gtest.h>

#include "core/test_support.h"
#include "base/error.h"
#include "io/open_frame_source.h"
#include "io/sequence_folder.h"

#include <cmath>
#include <OpenNI.h>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

namespace hoi {
namespace {

TEST(OpenNISource, MissingOniFileIsNamed) {
  try {
    OpenNISource::openFile("/nonexistent/capture.oni");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "/nonexistent/capture.oni");
    EXPECT_NE(std::string(e.what()).find("not found"), std::string::npos);
  }
}

TEST(OpenNISource, FileThatIsNotARecordingIsRejected) {
  test::TempDir dir;
  test::writeTextFile(dir / "fake.oni", "this is not an OpenNI recording");
  try {
    OpenNISource::openFile((dir / "fake.oni").string());
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("fake.oni"), std::string::npos);
  }
}

TEST(OpenNISource, NoDeviceGivesAClearError) {
  if (!listOpenNIDevices().empty()) GTEST_SKIP() << "a camera is connected; this test needs none";
  try {
    OpenNISource::openDevice();
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no OpenNI2 device connected"), std::string::npos);
  }
}

bool sameImage(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() && cv::norm(a, b, cv::NORM_INF) == 0.0;
}

// The project's virtual device (app/openni_driver, loaded from build/openni2) serves a folder as a
// live camera: its cameras and depth unit as the folder's, its depth bytes as the folder's frames.
TEST(OpenNISource, TheVirtualDeviceServesASequenceFolderLive) {
  test::TempDir dir;
  const SequenceInfo written = test::writeSmallSequence(dir.path(), 6, true);
  SequenceFolderSource folder(dir.path());
  auto device = OpenNISource::openDevice(virtualDeviceUri(dir.path()));
  const SequenceInfo& info = device->info();
  EXPECT_EQ(info.frame_count, -1);
  EXPECT_DOUBLE_EQ(info.depth_scale_m, written.depth_scale_m);
  EXPECT_DOUBLE_EQ(info.cameras.depth.cx, written.cameras.depth.cx);
  ASSERT_TRUE(info.cameras.color.has_value());
  EXPECT_DOUBLE_EQ(info.cameras.color->fy, written.cameras.color->fy);
  EXPECT_NEAR(info.cameras.depth_to_color.translation().x(), written.cameras.depth_to_color.translation().x(), 1e-9);
  int compared = 0;
  for (int k = 0; k < 3; ++k) {
    const std::optional<Frame> frame = device->next();
    ASSERT_TRUE(frame.has_value());
    const int index = static_cast<int>(std::lround(frame->timestamp_s * written.fps));  // the folder's frame it is
    ASSERT_GE(index, 0);
    ASSERT_LT(index, 6);
    EXPECT_TRUE(sameImage(frame->depth, folder.read(index).depth)) << "frame " << index;
    ++compared;
  }
  EXPECT_EQ(compared, 3);
}

// unplug_after=N: after N frames the device reports itself gone, and reading says so.
TEST(OpenNISource, AnUnpluggedDeviceEndsTheStreamWithAMessage) {
  test::TempDir dir;
  test::writeSmallSequence(dir.path(), 30, false);
  auto device = OpenNISource::openDevice(virtualDeviceUri(dir.path(), 1.0, 3));
  int read = 0;
  try {
    while (device->next()) ++read;
    FAIL() << "the stream went on past the unplug";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("unplugged"), std::string::npos) << e.what();
  }
  EXPECT_GE(read, 1);
  EXPECT_LE(read, 3);
}

// folder -> .oni (openni::Recorder from the virtual device) -> frames: the depth bytes, the colour
// and the cameras come back as they were.
TEST(OpenNISource, AFolderRecordedToOniReadsBackUnchanged) {
  test::TempDir dir;
  const SequenceInfo written = test::writeSmallSequence(dir / "seq", 5, true);
  const std::filesystem::path oni = dir / "seq.oni";
  EXPECT_EQ(recordSequenceToOni(dir / "seq", oni), 5);
  EXPECT_TRUE(std::filesystem::exists(oniSequenceSidecar(oni)));
  auto recording = OpenNISource::openFile(oni.string());
  const SequenceInfo& info = recording->info();
  ASSERT_EQ(info.frame_count, 5);
  EXPECT_EQ(info.name, written.name);
  EXPECT_DOUBLE_EQ(info.depth_scale_m, written.depth_scale_m);
  EXPECT_DOUBLE_EQ(info.cameras.depth.fx, written.cameras.depth.fx);
  SequenceFolderSource folder(dir / "seq");
  for (int i = 0; i < 5; ++i) {
    const std::optional<Frame> frame = recording->next();
    ASSERT_TRUE(frame.has_value());
    const Frame original = folder.read(i);
    EXPECT_TRUE(sameImage(frame->depth, original.depth)) << "depth of frame " << i;
    EXPECT_TRUE(sameImage(frame->color, original.color)) << "colour of frame " << i;
  }
  EXPECT_FALSE(recording->next().has_value());
  // A sidecar that describes other images is refused by name.
  SequenceInfo other = written;
  other.cameras.depth.width = 64;
  test::writeTextFile(oniSequenceSidecar(oni), sequenceInfoToJson(other).dump());
  try {
    OpenNISource::openFile(oni.string());
    FAIL() << "a sidecar of other sizes was used";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("seq.oni.sequence.json"), std::string::npos) << e.what();
  }
}

// A recording whose frames OpenNI2's own player drops (OpenNI2's DummyDevice, whose streams have no
// cropping property) ends with a message naming it instead of waiting for ever.
TEST(OpenNISource, ARecordingWhoseFramesNeverComeIsAnErrorNotAHang) {
  ASSERT_EQ(openni::OpenNI::initialize(), openni::STATUS_OK);
  openni::Device dummy;
  if (dummy.open("Dummy") != openni::STATUS_OK) GTEST_SKIP() << "OpenNI2's DummyDevice driver is not installed";
  test::TempDir dir;
  const std::string oni = (dir / "dummy.oni").string();
  {
    openni::VideoStream depth;
    ASSERT_EQ(depth.create(dummy, openni::SENSOR_DEPTH), openni::STATUS_OK);
    openni::Recorder recorder;
    ASSERT_EQ(recorder.create(oni.c_str()), openni::STATUS_OK);
    recorder.attach(depth, false);
    recorder.start();
    depth.start();
    for (int i = 0; i < 3; ++i) {
      openni::VideoFrameRef frame;
      depth.readFrame(&frame);
    }
    recorder.stop();
    recorder.destroy();
    depth.stop();
    depth.destroy();
  }
  dummy.close();
  auto recording = OpenNISource::openFile(oni);
  try {
    recording->next();
    FAIL() << "a frame came from a recording OpenNI2 cannot play";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("delivers no depth frame 0"), std::string::npos) << e.what();
  }
}

TEST(OpenFrameSource, DispatchesOnTheSpec) {
  EXPECT_THROW(openFrameSource(""), InputError);
  EXPECT_THROW(openFrameSource("/nonexistent/x.ONI"), InputError);
  test::TempDir dir;
  test::writeSmallSequence(dir.path(), 1, false);
  EXPECT_EQ(openFrameSource(dir.path().string())->info().frame_count, 1);
}

}  // namespace
}  // namespace hoi
