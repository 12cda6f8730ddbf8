#pragma once
// Plots of the evaluation (paper Fig. 5): the PCK curve over 0..50 px and the per-frame pixel error,
// one line per mode, as PNG (OpenCV) and SVG, and the numbers behind them as CSV.
#include <filesystem>
#include <opencv2/core/mat.hpp>
#include <string>
#include <vector>

#include "eval/metrics.h"

namespace hoi {

struct LineSeries {
  std::string name;
  std::vector<double> x, y;
};
struct LineChart {
  std::string title, x_label, y_label;
  double x_min = 0, x_max = 1, y_min = 0, y_max = 1;
  std::vector<LineSeries> series;
};

// Colour of series k (the same in PNG and SVG): RGB in 0..255.
std::array<int, 3> seriesColour(size_t k);

LineChart pckChart(const std::vector<ModeMetrics>& modes, const std::string& reference_name);
LineChart perFrameErrorChart(const std::vector<ModeMetrics>& modes, const std::string& reference_name);

// The chart as an 8-bit BGR image (what writeChartPng encodes; the workbench shows it).
cv::Mat renderChart(const LineChart& chart, int width = 800, int height = 500);
// Throws InputError naming the file when it cannot be written (all writes are atomic).
void writeChartPng(const LineChart& chart, const std::filesystem::path& path, int width = 800, int height = 500);
std::string chartToSvg(const LineChart& chart, int width = 800, int height = 500);
void writeChartSvg(const LineChart& chart, const std::filesystem::path& path, int width = 800, int height = 500);

// pck.csv: tau_px then one column per mode; per_frame_error.csv: frame then one column per mode
// (empty where a mode has no value for the frame).
void writePckCsv(const std::vector<ModeMetrics>& modes, const std::filesystem::path& path);
void writePerFrameErrorCsv(const std::vector<ModeMetrics>& modes, const std::filesystem::path& path);

// Writes pck.{png,svg,csv} and per_frame_error.{png,svg,csv} into `folder` (created if needed).
void writeEvaluationPlots(const std::vector<ModeMetrics>& modes, const std::string& reference_name,
                          const std::filesystem::path& folder);

}  // namespace hoi
