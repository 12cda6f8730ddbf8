#include "io/openni_source.h"

#include <gtest/gtest.h>

#include "core/test_support.h"
#include "base/error.h"
#include "io/open_frame_source.h"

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

TEST(OpenFrameSource, DispatchesOnTheSpec) {
  EXPECT_THROW(openFrameSource(""), InputError);
  EXPECT_THROW(openFrameSource("/nonexistent/x.ONI"), InputError);
  test::TempDir dir;
  test::writeSmallSequence(dir.path(), 1, false);
  EXPECT_EQ(openFrameSource(dir.path().string())->info().frame_count, 1);
}

}  // namespace
}  // namespace hoi
