// widgets/image_markers.h: what the depth and colour views draw over a frame, without a widget.
#include <gtest/gtest.h>

#include "eval/metric_plots.h"
#include "io/ground_truth.h"
#include "pipeline/results_io.h"
#include "widgets/finger_palette.h"
#include "widgets/image_markers.h"

namespace hoi {
namespace {

PinholeIntrinsics depthCamera() {
  PinholeIntrinsics c;
  c.width = 320;
  c.height = 240;
  c.fx = c.fy = 200.0;
  c.cx = 160.0;
  c.cy = 120.0;
  return c;
}

ResultFrameSummary runFrame(double x_px) {
  ResultFrameSummary r;
  for (int f = 0; f < kFingerCount; ++f) {
    r.tips_px[f] = Eigen::Vector2d(x_px + 10 * f, 50);
    r.tips_m[f] = Eigen::Vector3d(0.01 * f, 0, 0.5);
  }
  return r;
}

TEST(ImageMarkers, EachRunDrawsItsTipsInItsPlotColourAndNamesItsModeAtTheThumb) {
  const ResultFrameSummary bl = runFrame(100), full = runFrame(200);
  ImageMarkerInputs in;
  in.runs = {{"bl", &bl}, {"full", &full}};
  in.depth_camera = depthCamera();
  const ImageMarkers m = imageMarkersOf(in);
  ASSERT_EQ(m.colour.size(), 2u * kFingerCount);
  ASSERT_EQ(m.depth.size(), 2u * kFingerCount);
  const auto c1 = seriesColour(1);
  EXPECT_EQ(m.colour[kFingerCount].colour, QColor(c1[0], c1[1], c1[2]));
  EXPECT_EQ(m.colour[0].label, "bl");
  EXPECT_EQ(m.colour[kFingerCount].label, "full");
  EXPECT_TRUE(m.colour[1].label.isEmpty());
  EXPECT_DOUBLE_EQ(m.colour[3].pixel.x(), 130.0);
  // The depth image gets the 3D tips projected by the depth camera: x = 0.02 m at 0.5 m -> 160 + 8.
  EXPECT_NEAR(m.depth[2].pixel.x(), 168.0, 1e-9);
  EXPECT_NEAR(m.depth[2].pixel.y(), 120.0, 1e-9);
}

TEST(ImageMarkers, ARunThatDoesNotCoverTheFrameDrawsNothing) {
  const ResultFrameSummary full = runFrame(200);
  ImageMarkerInputs in;
  in.runs = {{"bl", nullptr}, {"full", &full}};
  in.depth_camera = depthCamera();
  const ImageMarkers m = imageMarkersOf(in);
  ASSERT_EQ(m.colour.size(), static_cast<size_t>(kFingerCount));
  EXPECT_EQ(m.colour[0].label, "full");
  const auto c1 = seriesColour(1);  // still the second run's colour
  EXPECT_EQ(m.colour[0].colour, QColor(c1[0], c1[1], c1[2]));
}

TEST(ImageMarkers, TheTruthUsesTheFingerPaletteIsHollowWhereHiddenAndStepsBackWhileLabelling) {
  GroundTruthFrame gt;
  for (int f = 0; f < kFingerCount; ++f) {
    gt.tips_px[f] = Eigen::Vector2d(20 + f, 30);
    gt.tips_m[f] = Eigen::Vector3d(0, 0, 0.5);
    gt.tips_visible[f] = f != 2;
  }
  ImageMarkerInputs in;
  in.truth = &gt;
  in.depth_camera = depthCamera();
  ImageMarkers m = imageMarkersOf(in);
  ASSERT_EQ(m.colour.size(), static_cast<size_t>(kFingerCount));
  EXPECT_EQ(m.colour[4].colour, fingerColour(4));
  EXPECT_TRUE(m.colour[2].hollow);
  EXPECT_TRUE(m.depth[2].hollow);
  EXPECT_FALSE(m.colour[1].hollow);
  EXPECT_EQ(m.colour[0].label, "thumb");
  EXPECT_DOUBLE_EQ(m.colour[0].radius, 4.0);
  in.labelling = true;
  m = imageMarkersOf(in);
  EXPECT_TRUE(m.colour[0].label.isEmpty());
  EXPECT_LT(m.colour[0].radius, 4.0);
}

}  // namespace
}  // namespace hoi
