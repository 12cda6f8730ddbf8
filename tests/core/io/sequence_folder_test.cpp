#include "io/sequence_folder.h"

#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include "core/test_support.h"
#include "base/error.h"

namespace hoi {
namespace {
namespace fs = std::filesystem;
using test::TempDir;

// Runs `action`, expects an InputError whose message contains every fragment.
template <typename Action>
void expectInputError(Action action, std::initializer_list<std::string> fragments) {
  try {
    action();
    FAIL() << "no InputError thrown";
  } catch (const InputError& e) {
    for (const auto& fragment : fragments)
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos)
          << "message \"" << e.what() << "\" lacks \"" << fragment << "\"";
  }
}

TEST(SequenceFolder, WriteThenReadRoundTrip) {
  TempDir dir;
  const auto written = test::writeSmallSequence(dir.path(), 3, true);
  SequenceFolderSource source(dir.path());
  EXPECT_EQ(source.info().frame_count, 3);
  EXPECT_TRUE(source.info().hasColor());
  EXPECT_EQ(source.info().cameras.depth.width, 32);
  EXPECT_NEAR(source.info().cameras.depth_to_color.translation().x(), 0.025, 1e-12);
  const Frame f2 = source.read(2);
  EXPECT_EQ(f2.index, 2);
  EXPECT_NEAR(f2.timestamp_s, 2.0 / 30.0, 1e-12);
  ASSERT_EQ(f2.depth.type(), CV_16UC1);
  EXPECT_EQ(f2.depth.at<uint16_t>(5, 7), 400 + 20 + 7);
  ASSERT_EQ(f2.color.type(), CV_8UC3);
  EXPECT_EQ(f2.color.at<cv::Vec3b>(1, 1), cv::Vec3b(20, 100, 200));
  source.verifyAllFrames();
}

TEST(SequenceFolder, NextWalksInOrderAndStops) {
  TempDir dir;
  test::writeSmallSequence(dir.path(), 2, false);
  SequenceFolderSource source(dir.path());
  EXPECT_FALSE(source.info().hasColor());
  EXPECT_EQ(source.next()->index, 0);
  EXPECT_EQ(source.next()->index, 1);
  EXPECT_FALSE(source.next().has_value());
}

TEST(SequenceFolder, MissingFolderNamesIt) {
  expectInputError([] { SequenceFolderSource("/nonexistent/hoi/seq"); },
                   {"/nonexistent/hoi/seq", "not found"});
}

TEST(SequenceFolder, MissingSequenceJsonNamesIt) {
  TempDir dir;
  expectInputError([&] { SequenceFolderSource source(dir.path()); }, {"sequence.json", "missing"});
}

TEST(SequenceFolder, MalformedJsonNamesFile) {
  TempDir dir;
  test::writeSmallSequence(dir.path(), 1, false);
  test::writeTextFile(dir / "sequence.json", "{\"format\": \"hoi-sequence/1\", \"fps\": 30,,}");
  expectInputError([&] { SequenceFolderSource source(dir.path()); }, {"sequence.json", "malformed JSON"});
}

TEST(SequenceFolder, MissingFieldIsNamed) {
  TempDir dir;
  test::writeSmallSequence(dir.path(), 1, false);
  test::writeTextFile(dir / "sequence.json", R"({"format": "hoi-sequence/1", "fps": 30, "frame_count": 1})");
  expectInputError([&] { SequenceFolderSource source(dir.path()); }, {"sequence.json", "depth", "missing"});
}

TEST(SequenceFolder, MissingFrameInTheMiddleIsNamed) {
  TempDir dir;
  test::writeSmallSequence(dir.path(), 5, false);
  fs::remove(dir.path() / "depth" / "000002.png");
  expectInputError([&] { SequenceFolderSource source(dir.path()); }, {"000002.png", "frame 2 of 5", "missing"});
}

TEST(SequenceFolder, EightBitDepthIsRejected) {
  TempDir dir;
  test::writeSmallSequence(dir.path(), 2, false);
  cv::imwrite((dir.path() / "depth" / "000001.png").string(), cv::Mat(24, 32, CV_8UC1, cv::Scalar(7)));
  SequenceFolderSource source(dir.path());
  EXPECT_NO_THROW(source.read(0));
  expectInputError([&] { source.read(1); }, {"000001.png", "16-bit"});
  expectInputError([&] { source.verifyAllFrames(); }, {"000001.png"});
}

TEST(SequenceFolder, WrongSizeDepthIsRejected) {
  TempDir dir;
  test::writeSmallSequence(dir.path(), 1, false);
  cv::imwrite((dir.path() / "depth" / "000000.png").string(), cv::Mat(10, 10, CV_16UC1, cv::Scalar(7)));
  SequenceFolderSource source(dir.path());
  expectInputError([&] { source.read(0); }, {"000000.png", "10x10", "32x24"});
}

// A header may declare any size: it is compared with sequence.json's before anything is decoded, so
// that a corrupt or hostile file cannot ask for gigapixels.
TEST(SequenceFolder, AnImageHeaderDeclaringAnotherSizeIsRefusedBeforeDecoding) {
  TempDir dir;
  test::writeSmallSequence(dir.path(), 1, true);
  std::string png = "\x89PNG\r\n\x1a\n";
  png += std::string("\0\0\0\x0dIHDR", 8);
  png += std::string("\x00\x01\x86\xa0\x00\x01\x86\xa0", 8);  // 100000 x 100000
  png += std::string("\x10\0\0\0\0", 5) + "no pixels follow";
  test::writeTextFile(dir.path() / "depth" / "000000.png", png);
  SequenceFolderSource source(dir.path());
  expectInputError([&] { source.read(0); }, {"depth/000000.png", "100000x100000", "32x24"});
  // A JPEG's frame header says its size too.
  cv::imwrite((dir.path() / "depth" / "000000.png").string(), cv::Mat(24, 32, CV_16UC1, cv::Scalar(7)));
  std::vector<unsigned char> jpeg;
  cv::imencode(".jpg", cv::Mat(30, 50, CV_8UC3, cv::Scalar(1, 2, 3)), jpeg);
  test::writeTextFile(dir.path() / "color" / "000000.png", std::string(jpeg.begin(), jpeg.end()));
  expectInputError([&] { source.read(0); }, {"color/000000.png", "50x30"});
  // Only the PNG decoder (and JPEG's, for colour) ever sees a frame's bytes: a valid image of
  // another format under the frame's name is refused, not handed to its decoder.
  std::vector<unsigned char> bmp;
  cv::imencode(".bmp", cv::Mat(24, 32, CV_8UC1, cv::Scalar(7)), bmp);
  test::writeTextFile(dir.path() / "depth" / "000000.png", std::string(bmp.begin(), bmp.end()));
  expectInputError([&] { source.read(0); }, {"depth/000000.png", "is not a PNG image"});
}

TEST(SequenceFolder, CorruptPngIsReported) {
  TempDir dir;
  test::writeSmallSequence(dir.path(), 1, true);
  test::writeTextFile(dir.path() / "color" / "000000.png", "\x89PNG\r\n\x1a\n truncated garbage");
  SequenceFolderSource source(dir.path());
  expectInputError([&] { source.read(0); }, {"color/000000.png", "cannot be read"});
}

TEST(SequenceFolder, OutOfRangeIndexIsAnError) {
  TempDir dir;
  test::writeSmallSequence(dir.path(), 1, false);
  SequenceFolderSource source(dir.path());
  EXPECT_THROW(source.read(1), InputError);
  EXPECT_THROW(source.read(-1), InputError);
}

TEST(SequenceFolderWriter, RefusesToOverwriteUnlessAsked) {
  TempDir dir;
  test::writeSmallSequence(dir.path(), 1, false);
  EXPECT_THROW(SequenceFolderWriter(dir.path(), test::smallSequenceInfo(false)), InputError);
  EXPECT_NO_THROW(SequenceFolderWriter(dir.path(), test::smallSequenceInfo(false), true));
}

TEST(SequenceFolderWriter, InterruptedRecordingStaysReadable) {
  TempDir dir;
  {
    SequenceFolderWriter writer(dir.path(), test::smallSequenceInfo(false));
    Frame frame;
    frame.depth = cv::Mat(24, 32, CV_16UC1, cv::Scalar(500));
    writer.write(frame);
    writer.write(frame);
    // No finish(): the destructor writes sequence.json with the frames so far.
  }
  SequenceFolderSource source(dir.path());
  EXPECT_EQ(source.info().frame_count, 2);
}

TEST(SequenceFolderWriter, RejectsFramesOfTheWrongShape) {
  TempDir dir;
  SequenceFolderWriter writer(dir.path(), test::smallSequenceInfo(false));
  Frame frame;
  frame.depth = cv::Mat(24, 32, CV_8UC1);
  EXPECT_THROW(writer.write(frame), InputError);
}

}  // namespace
}  // namespace hoi
