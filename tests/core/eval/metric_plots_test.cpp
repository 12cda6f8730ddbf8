#include "eval/metric_plots.h"

#include <gtest/gtest.h>

#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "core/test_support.h"

namespace hoi {
namespace {

ModeMetrics mode(const std::string& name, double step) {
  ModeMetrics m;
  m.mode = name;
  for (int tau = 0; tau <= 50; ++tau) m.pck[tau] = std::min(1.0, step * tau);
  m.frame_indices = {0, 1, 3};
  m.per_frame_px_error = {1.0, 2.5, 4.0};
  m.mean_px_error = 2.5;
  return m;
}

std::string readText(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(MetricPlots, WritesPngSvgAndCsvWithOneColumnPerMode) {
  test::TempDir dir;
  writeEvaluationPlots({mode("bl", 0.02), mode("full", 0.04)}, "ground truth", dir.path() / "plots");
  const cv::Mat png = cv::imread((dir / "plots/pck.png").string());
  ASSERT_FALSE(png.empty());
  EXPECT_EQ(png.cols, 800);
  // The two series are drawn in their colours (BGR): some pixels of each.
  int blue = 0, orange = 0;
  for (int y = 0; y < png.rows; ++y)
    for (int x = 0; x < png.cols; ++x) {
      const cv::Vec3b p = png.at<cv::Vec3b>(y, x);
      blue += p == cv::Vec3b(180, 119, 31);
      orange += p == cv::Vec3b(14, 127, 255);
    }
  EXPECT_GT(blue, 100);
  EXPECT_GT(orange, 100);
  const std::string csv = readText(dir / "plots/pck.csv");
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "tau_px,bl,full");
  EXPECT_NE(csv.find("\n25,0.5,1\n"), std::string::npos) << csv;
  const std::string svg = readText(dir / "plots/pck.svg");
  EXPECT_EQ(svg.rfind("<svg", 0), 0u);
  EXPECT_NE(svg.find("full (AUC"), std::string::npos);
  EXPECT_NE(readText(dir / "plots/per_frame_error.csv").find("\n3,4,4\n"), std::string::npos);
  EXPECT_FALSE(cv::imread((dir / "plots/per_frame_error.png").string()).empty());
}

}  // namespace
}  // namespace hoi
