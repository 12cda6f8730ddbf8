// hoi-workbench: inspect RGB-D sequences frame by frame.
#include <QApplication>
#include <QCommandLineParser>
#include <QSurfaceFormat>
#include <QTimer>
#include <QVTKOpenGLNativeWidget.h>
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <optional>
#include <vector>

#include "widgets/session.h"
#include "workbench/main_window.h"

namespace {

bool environmentSet(const char* name) {
  const char* value = std::getenv(name);
  return value != nullptr && value[0] != '\0';
}

bool asksOnlyForHelpOrVersion(int argc, char** argv) {
  for (int i = 1; i < argc; ++i)
    for (const char* flag : {"-h", "--help", "--help-all", "-v", "--version"})
      if (std::strcmp(argv[i], flag) == 0) return true;
  return false;
}

// What the command line asks for, checked.
struct WorkbenchArguments {
  QStringList positional;
  int frame = 0;
  QStringList results;
  QString labels, panels, view = "window", screenshot, export_folder;
  std::optional<int> last;
  bool labelling = false, focus_hand = false;
  int profile_frames = 0;         // --profile-scrub K
  double profile_pace_fps = 0.0;  // --profile-pace
  bool batch() const { return !screenshot.isEmpty() || profile_frames > 0 || !export_folder.isEmpty(); }
};

// Parses argv (exits for --help and --version); nullopt after printing what is wrong.
std::optional<WorkbenchArguments> parseArguments(const QApplication& app) {
  QCommandLineParser parser;
  parser.setApplicationDescription("Hand-object interaction workbench");
  parser.addHelpOption();
  parser.addVersionOption();
  parser.addPositionalArgument("SEQ", "sequence folder, .oni file or 'device' to open");
  QCommandLineOption frame_option("frame", "frame to show first", "N", "0");
  QCommandLineOption screenshot_option("screenshot", "render, write the window image to OUT.png and exit",
                                       "OUT.png");
  QCommandLineOption results_option("results", "results.json of `hoi run` to show and evaluate (repeatable)", "R.json");
  QCommandLineOption labels_option("labels", "fingertip label file to open (default: SEQ/fingertip_labels.json)",
                                   "LABELS");
  QCommandLineOption labeling_option("label", "start in labelling mode");
  QCommandLineOption view_option("view", "with --screenshot: the view to capture (window, depth, colour, 3d)", "VIEW",
                                 "window");
  QCommandLineOption export_option("export-frames", "write frames --frame .. --last of --view as PNG files into DIR and exit",
                                   "DIR");
  QCommandLineOption last_option("last", "with --export-frames: the last frame (default: the last of the sequence)", "M");
  QCommandLineOption panels_option("panels", "panels to show, comma-separated: evaluation, tuning, plots, inspector",
                                   "LIST");
  QCommandLineOption focus_option("focus-hand", "zoom the colour view on the fingertips shown");
  QCommandLineOption profile_option("profile-scrub",
                                    "scrub K frames with every overlay on, print the median redraw time (ms) on the "
                                    "last line and exit",
                                    "K");
  QCommandLineOption pace_option("profile-pace",
                                 "with --profile-scrub: start a step every 1/FPS s, as playback does (0: each step "
                                 "right after the last, the default)",
                                 "FPS", "0");
  for (const QCommandLineOption* option : {&frame_option, &results_option, &labels_option, &labeling_option, &focus_option,
                                           &panels_option, &view_option, &export_option, &last_option, &profile_option,
                                           &pace_option, &screenshot_option})
    parser.addOption(*option);
  parser.process(app);

  const auto refuse = [&](const char* option, const char* must, const QCommandLineOption& value) {
    std::fprintf(stderr, "error: --%s: must be %s, got '%s'\n", option, must, parser.value(value).toLocal8Bit().constData());
    return std::nullopt;
  };
  WorkbenchArguments args;
  args.positional = parser.positionalArguments();
  args.results = parser.values(results_option);
  args.labels = parser.value(labels_option);
  args.panels = parser.value(panels_option);
  args.view = parser.value(view_option);
  args.screenshot = parser.value(screenshot_option);
  args.export_folder = parser.value(export_option);
  args.labelling = parser.isSet(labeling_option);
  args.focus_hand = parser.isSet(focus_option);
  bool ok = false;
  if (parser.isSet(profile_option)) {
    args.profile_frames = parser.value(profile_option).toInt(&ok);
    if (!ok || args.profile_frames < 1) return refuse("profile-scrub", "a positive number of frames", profile_option);
  }
  args.profile_pace_fps = parser.value(pace_option).toDouble(&ok);
  if (!ok || !(args.profile_pace_fps >= 0.0) || args.profile_pace_fps > 1000.0)
    return refuse("profile-pace", "a rate in frames a second from 0 to 1000", pace_option);
  args.frame = parser.value(frame_option).toInt(&ok);
  if (!ok || args.frame < 0) return refuse("frame", "a non-negative integer", frame_option);
  if (parser.isSet(last_option)) args.last = parser.value(last_option).toInt();
  return args;
}

// Opens what the arguments name; false when a batch run must stop (the reason is printed).
bool openArguments(const WorkbenchArguments& args, hoi::Session& session, hoi::MainWindow& window) {
  const bool batch = args.batch();
  if (args.positional.isEmpty()) {
    if (!batch) return true;
    std::fprintf(stderr, "error: --screenshot and --profile-scrub need a sequence to open\n");
    return false;
  }
  const bool opened = window.openSequence(args.positional.first());
  if (!opened && batch) return false;
  for (const QString& results : args.results)
    if (!window.loadResults(results) && batch) return false;
  if (!args.labels.isEmpty() && !window.openLabels(args.labels) && batch) return false;
  if (!opened) return true;
  if (args.frame > 0) {
    if (args.frame >= session.frameCount()) {
      std::fprintf(stderr, "error: --frame: %d is past the last frame %d\n", args.frame, session.frameCount() - 1);
      if (batch) return false;
    } else if (!session.setCurrentFrame(args.frame) && batch) {
      return false;
    }
  }
  if (args.labelling) window.setLabelingMode(true);
  for (const QString& panel : args.panels.split(',', Qt::SkipEmptyParts))
    if (!window.showPanel(panel.trimmed()) && batch) return false;
  if (args.focus_hand) window.focusColourViewOnHand();
  return true;
}

// --profile-scrub: scrubs, prints the timings, exits.
void profileAndExit(const WorkbenchArguments& args, QApplication& app, hoi::MainWindow& window) {
  hoi::ScrubProfile profile = window.profileScrub(args.profile_frames, args.profile_pace_fps);
  const auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
  };
  std::vector<double>& times = profile.total_ms;
  std::sort(times.begin(), times.end());
  std::printf("scrubbed %d frames of %s with every overlay%s: min %.2f ms, p90 %.2f ms, max %.2f ms\n",
              args.profile_frames, args.positional.first().toLocal8Bit().constData(),
              args.profile_pace_fps > 0 ? qPrintable(QString(", a step every %1 ms").arg(1000.0 / args.profile_pace_fps, 0, 'f', 1)) : "",
              times.front(), times[times.size() * 9 / 10], times.back());
  std::printf("median per step: frame and overlays %.2f ms, 3D render %.2f ms, 2D views and events %.2f ms\n",
              median(profile.frame_ms), median(profile.view3d_ms), median(profile.views2d_ms));
  if (const std::vector<double>& rss = profile.resident_mb; rss.size() >= 10) {
    // Flat memory: the resident set once the first tenth is scrubbed (caches warm) against the end.
    const double warm = rss[rss.size() / 10], last = rss.back();
    std::printf("resident MB: %.0f after the first tenth, %.0f at the end (%+.1f %%), at most %.0f\n", warm, last,
                100.0 * (last - warm) / warm, *std::max_element(rss.begin(), rss.end()));
  }
  std::printf("median redraw ms: %.2f\n", times[times.size() / 2]);
  std::fflush(stdout);
  app.exit(0);
}

}  // namespace

int main(int argc, char** argv) {
  // Without a display Qt aborts with a message about platform plugins. Say what is missing instead,
  // and still answer --help and --version (they need no window).
  if (!environmentSet("DISPLAY") && !environmentSet("WAYLAND_DISPLAY") && !environmentSet("QT_QPA_PLATFORM")) {
    if (asksOnlyForHelpOrVersion(argc, argv)) {
      qputenv("QT_QPA_PLATFORM", "offscreen");
    } else {
      std::fprintf(stderr,
                   "error: hoi-workbench needs a display, and neither DISPLAY nor WAYLAND_DISPLAY is set.\n"
                   "Run it in a desktop session, or under a virtual one: xvfb-run -a -s \"-screen 0 1280x1024x24\" "
                   "hoi-workbench ...\n"
                   "The command-line tool needs none: hoi run, hoi eval, hoi info.\n");
      return 2;
    }
  }
  // VTK 9.1 with Qt: the default surface format must be set before QApplication exists.
  QSurfaceFormat::setDefaultFormat(QVTKOpenGLNativeWidget::defaultFormat());
  QApplication app(argc, argv);
  QApplication::setApplicationName("hoi-workbench");
  QApplication::setApplicationVersion("0.1.0");
  const std::optional<WorkbenchArguments> parsed = parseArguments(app);
  if (!parsed) return 2;
  const WorkbenchArguments& args = *parsed;

  hoi::Session session;
  hoi::MainWindow window(&session, !args.batch());
  if (!args.batch()) window.restoreLayout();  // figures and profiles use the default layout
  window.show();
  if (!openArguments(args, session, window)) return 2;
  // A batch job runs once the window has laid out and painted.
  if (args.profile_frames > 0) {
    QTimer::singleShot(200, &app, [&] { profileAndExit(args, app, window); });
  } else if (!args.export_folder.isEmpty()) {
    QTimer::singleShot(200, &app, [&] {
      const int last = args.last.value_or(session.frameCount() - 1);
      const int written = window.exportFrameRange(args.view, args.frame, last, args.export_folder);
      std::printf("wrote %d frames to %s\n", written, args.export_folder.toLocal8Bit().constData());
      app.exit(written > 0 ? 0 : 2);
    });
  } else if (args.batch()) {
    QTimer::singleShot(200, &app, [&] { app.exit(window.saveViewImage(args.view, args.screenshot) ? 0 : 2); });
  }
  return app.exec();
}
