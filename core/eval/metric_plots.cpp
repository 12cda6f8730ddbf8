#include "eval/metric_plots.h"

#include <cmath>
#include <cstdio>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "base/error.h"
#include "base/json_io.h"

namespace hoi {

namespace {

// Plot area inside the image, in pixels.
struct Frame2d {
  double left, top, right, bottom;
  double px(const LineChart& c, double x) const { return left + (x - c.x_min) / (c.x_max - c.x_min) * (right - left); }
  double py(const LineChart& c, double y) const { return bottom - (y - c.y_min) / (c.y_max - c.y_min) * (bottom - top); }
};
Frame2d plotArea(int width, int height) { return {70.0, 55.0, width - 150.0, height - 55.0}; }

std::vector<double> niceTicks(double lo, double hi) {
  const double span = hi - lo;
  if (!(span > 0)) return {lo};
  const double raw = span / 5.0;
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  double step = magnitude;
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * magnitude >= raw) {
      step = m * magnitude;
      break;
    }
  std::vector<double> ticks;
  for (double t = std::ceil(lo / step) * step; t <= hi + 1e-9 * span; t += step) ticks.push_back(t);
  return ticks;
}

std::string number(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", std::abs(v) < 1e-12 ? 0.0 : v);
  return text;
}

std::string xmlEscape(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '&') out += "&amp;";
    else if (c == '<') out += "&lt;";
    else if (c == '>') out += "&gt;";
    else out += c;
  }
  return out;
}

std::string modeColumns(const std::vector<ModeMetrics>& modes) {
  std::string header;
  for (const auto& m : modes) header += "," + m.mode;
  return header;
}

}  // namespace

std::array<int, 3> seriesColour(size_t k) {
  static const std::array<std::array<int, 3>, 6> palette{{
      {31, 119, 180}, {255, 127, 14}, {44, 160, 44}, {214, 39, 40}, {148, 103, 189}, {140, 86, 75}}};
  return palette[k % palette.size()];
}

LineChart pckChart(const std::vector<ModeMetrics>& modes, const std::string& reference_name) {
  LineChart chart{"Percentage of correct fingertips (against " + reference_name + ")", "error threshold (px)",
                  "fraction of fingertips", 0, 50, 0, 1, {}};
  for (const auto& m : modes) {
    LineSeries s;
    char name[96];
    std::snprintf(name, sizeof name, "%s (AUC %.3f)", m.mode.c_str(), m.pck_auc);
    s.name = name;
    for (int tau = 0; tau <= 50; ++tau) {
      s.x.push_back(tau);
      s.y.push_back(m.pck[tau]);
    }
    chart.series.push_back(std::move(s));
  }
  return chart;
}

LineChart perFrameErrorChart(const std::vector<ModeMetrics>& modes, const std::string& reference_name) {
  LineChart chart{"Fingertip pixel error per frame (against " + reference_name + ")", "frame", "mean error (px)",
                  0, 1, 0, 1, {}};
  double x_max = 1, y_max = 1, x_min = 1e300;
  for (const auto& m : modes) {
    LineSeries s;
    char name[96];
    std::snprintf(name, sizeof name, "%s (mean %.2f px)", m.mode.c_str(), m.mean_px_error);
    s.name = name;
    for (size_t k = 0; k < m.frame_indices.size(); ++k) {
      s.x.push_back(m.frame_indices[k]);
      s.y.push_back(m.per_frame_px_error[k]);
      x_min = std::min(x_min, s.x.back());
      x_max = std::max(x_max, s.x.back());
      y_max = std::max(y_max, s.y.back());
    }
    chart.series.push_back(std::move(s));
  }
  chart.x_min = x_min < x_max ? x_min : 0;
  chart.x_max = x_max;
  chart.y_max = y_max * 1.05;
  return chart;
}

cv::Mat renderChart(const LineChart& chart, int width, int height) {
  cv::Mat image(height, width, CV_8UC3, cv::Scalar(255, 255, 255));
  const Frame2d area = plotArea(width, height);
  const auto bgr = [](std::array<int, 3> c) { return cv::Scalar(c[2], c[1], c[0]); };
  const cv::Scalar grid(225, 225, 225), ink(40, 40, 40);
  const int font = cv::FONT_HERSHEY_SIMPLEX;
  for (double t : niceTicks(chart.x_min, chart.x_max)) {
    const int x = static_cast<int>(std::lround(area.px(chart, t)));
    cv::line(image, {x, int(area.top)}, {x, int(area.bottom)}, grid, 1);
    cv::putText(image, number(t), {x - 10, int(area.bottom) + 18}, font, 0.4, ink, 1, cv::LINE_AA);
  }
  for (double t : niceTicks(chart.y_min, chart.y_max)) {
    const int y = static_cast<int>(std::lround(area.py(chart, t)));
    cv::line(image, {int(area.left), y}, {int(area.right), y}, grid, 1);
    cv::putText(image, number(t), {int(area.left) - 45, y + 4}, font, 0.4, ink, 1, cv::LINE_AA);
  }
  cv::rectangle(image, {int(area.left), int(area.top)}, {int(area.right), int(area.bottom)}, ink, 1);
  for (size_t k = 0; k < chart.series.size(); ++k) {
    const LineSeries& s = chart.series[k];
    std::vector<cv::Point> points;
    for (size_t i = 0; i < s.x.size(); ++i)
      points.emplace_back(int(std::lround(area.px(chart, s.x[i]))), int(std::lround(area.py(chart, s.y[i]))));
    if (points.size() > 1) cv::polylines(image, points, false, bgr(seriesColour(k)), 2, cv::LINE_AA);
    const int ly = int(area.top) + 10 + 20 * int(k);
    cv::line(image, {int(area.right) + 10, ly}, {int(area.right) + 30, ly}, bgr(seriesColour(k)), 2, cv::LINE_AA);
    cv::putText(image, s.name, {int(area.right) + 34, ly + 4}, font, 0.35, ink, 1, cv::LINE_AA);
  }
  cv::putText(image, chart.title, {int(area.left), 22}, font, 0.5, ink, 1, cv::LINE_AA);
  cv::putText(image, chart.x_label, {int((area.left + area.right) / 2) - 50, height - 15}, font, 0.45, ink, 1,
              cv::LINE_AA);
  cv::putText(image, chart.y_label, {5, int(area.top) - 8}, font, 0.4, ink, 1, cv::LINE_AA);
  return image;
}

void writeChartPng(const LineChart& chart, const std::filesystem::path& path, int width, int height) {
  std::vector<uchar> png;
  if (!cv::imencode(".png", renderChart(chart, width, height), png)) throw InputError(path.string(), "PNG encoding failed");
  writeFileAtomically(path, std::string(png.begin(), png.end()));
}

std::string chartToSvg(const LineChart& chart, int width, int height) {
  const Frame2d area = plotArea(width, height);
  std::ostringstream svg;
  svg << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << width << "\" height=\"" << height
      << "\" font-family=\"sans-serif\" font-size=\"11\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  for (double t : niceTicks(chart.x_min, chart.x_max)) {
    const double x = area.px(chart, t);
    svg << "<line x1=\"" << x << "\" y1=\"" << area.top << "\" x2=\"" << x << "\" y2=\"" << area.bottom
        << "\" stroke=\"#e1e1e1\"/><text x=\"" << x << "\" y=\"" << area.bottom + 16 << "\" text-anchor=\"middle\">"
        << number(t) << "</text>\n";
  }
  for (double t : niceTicks(chart.y_min, chart.y_max)) {
    const double y = area.py(chart, t);
    svg << "<line x1=\"" << area.left << "\" y1=\"" << y << "\" x2=\"" << area.right << "\" y2=\"" << y
        << "\" stroke=\"#e1e1e1\"/><text x=\"" << area.left - 6 << "\" y=\"" << y + 4 << "\" text-anchor=\"end\">"
        << number(t) << "</text>\n";
  }
  svg << "<rect x=\"" << area.left << "\" y=\"" << area.top << "\" width=\"" << area.right - area.left
      << "\" height=\"" << area.bottom - area.top << "\" fill=\"none\" stroke=\"#282828\"/>\n";
  for (size_t k = 0; k < chart.series.size(); ++k) {
    const LineSeries& s = chart.series[k];
    const auto c = seriesColour(k);
    char colour[16];
    std::snprintf(colour, sizeof colour, "#%02x%02x%02x", c[0], c[1], c[2]);
    svg << "<polyline fill=\"none\" stroke=\"" << colour << "\" stroke-width=\"2\" points=\"";
    for (size_t i = 0; i < s.x.size(); ++i) svg << area.px(chart, s.x[i]) << "," << area.py(chart, s.y[i]) << " ";
    const double ly = area.top + 10 + 20 * double(k);
    svg << "\"/>\n<line x1=\"" << area.right + 10 << "\" y1=\"" << ly << "\" x2=\"" << area.right + 30 << "\" y2=\""
        << ly << "\" stroke=\"" << colour << "\" stroke-width=\"2\"/><text x=\"" << area.right + 34 << "\" y=\""
        << ly + 4 << "\">" << xmlEscape(s.name) << "</text>\n";
  }
  svg << "<text x=\"" << area.left << "\" y=\"22\" font-size=\"14\">" << xmlEscape(chart.title) << "</text>\n"
      << "<text x=\"" << (area.left + area.right) / 2 << "\" y=\"" << height - 12 << "\" text-anchor=\"middle\">"
      << xmlEscape(chart.x_label) << "</text>\n"
      << "<text x=\"5\" y=\"" << area.top - 8 << "\">" << xmlEscape(chart.y_label) << "</text>\n</svg>\n";
  return svg.str();
}

void writeChartSvg(const LineChart& chart, const std::filesystem::path& path, int width, int height) {
  writeFileAtomically(path, chartToSvg(chart, width, height));
}

void writePckCsv(const std::vector<ModeMetrics>& modes, const std::filesystem::path& path) {
  std::ostringstream csv;
  csv << "tau_px" << modeColumns(modes) << "\n";
  for (int tau = 0; tau <= 50; ++tau) {
    csv << tau;
    for (const auto& m : modes) csv << "," << m.pck[tau];
    csv << "\n";
  }
  writeFileAtomically(path, csv.str());
}

void writePerFrameErrorCsv(const std::vector<ModeMetrics>& modes, const std::filesystem::path& path) {
  std::map<int, std::vector<std::string>> rows;
  for (size_t k = 0; k < modes.size(); ++k)
    for (size_t i = 0; i < modes[k].frame_indices.size(); ++i) {
      auto& row = rows[modes[k].frame_indices[i]];
      row.resize(modes.size());
      row[k] = number(modes[k].per_frame_px_error[i]);
    }
  std::ostringstream csv;
  csv << "frame" << modeColumns(modes) << "\n";
  for (auto& [frame, row] : rows) {
    row.resize(modes.size());
    csv << frame;
    for (const auto& v : row) csv << "," << v;
    csv << "\n";
  }
  writeFileAtomically(path, csv.str());
}

void writeEvaluationPlots(const std::vector<ModeMetrics>& modes, const std::string& reference_name,
                          const std::filesystem::path& folder) {
  std::error_code ec;
  std::filesystem::create_directories(folder, ec);
  if (ec) throw InputError(folder.string(), "cannot be created: " + ec.message(), "choose a writable folder");
  const LineChart pck = pckChart(modes, reference_name);
  const LineChart per_frame = perFrameErrorChart(modes, reference_name);
  writeChartPng(pck, folder / "pck.png");
  writeChartSvg(pck, folder / "pck.svg");
  writePckCsv(modes, folder / "pck.csv");
  writeChartPng(per_frame, folder / "per_frame_error.png");
  writeChartSvg(per_frame, folder / "per_frame_error.svg");
  writePerFrameErrorCsv(modes, folder / "per_frame_error.csv");
}

}  // namespace hoi
