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
  parser.addOption(frame_option);
  parser.addOption(results_option);
  parser.addOption(labels_option);
  parser.addOption(labeling_option);
  parser.addOption(focus_option);
  parser.addOption(panels_option);
  parser.addOption(view_option);
  parser.addOption(export_option);
  parser.addOption(last_option);
  parser.addOption(profile_option);
  parser.addOption(pace_option);
  parser.addOption(screenshot_option);
  parser.process(app);

  const bool batch = parser.isSet(screenshot_option) || parser.isSet(profile_option) || parser.isSet(export_option);
  int profile_frames = 0;
  if (parser.isSet(profile_option)) {
    bool ok = false;
    profile_frames = parser.value(profile_option).toInt(&ok);
    if (!ok || profile_frames < 1) {
      std::fprintf(stderr, "error: --profile-scrub: must be a positive number of frames, got '%s'\n",
                   parser.value(profile_option).toLocal8Bit().constData());
      return 2;
    }
  }
  bool pace_ok = false;
  const double profile_pace_fps = parser.value(pace_option).toDouble(&pace_ok);
  if (!pace_ok || !(profile_pace_fps >= 0.0) || profile_pace_fps > 1000.0) {
    std::fprintf(stderr, "error: --profile-pace: must be a rate in frames a second from 0 to 1000, got '%s'\n",
                 parser.value(pace_option).toLocal8Bit().constData());
    return 2;
  }
  bool frame_ok = false;
  const int frame = parser.value(frame_option).toInt(&frame_ok);
  if (!frame_ok || frame < 0) {
    std::fprintf(stderr, "error: --frame: must be a non-negative integer, got '%s'\n",
                 parser.value(frame_option).toLocal8Bit().constData());
    return 2;
  }

  hoi::Session session;
  hoi::MainWindow window(&session, !batch);
  if (!batch) window.restoreLayout();  // figures and profiles use the default layout
  window.show();
  const QStringList positional = parser.positionalArguments();
  if (!positional.isEmpty()) {
    const bool opened = window.openSequence(positional.first());
    if (!opened && batch) return 2;
    for (const QString& results : parser.values(results_option))
      if (!window.loadResults(results) && batch) return 2;
    if (parser.isSet(labels_option) && !window.openLabels(parser.value(labels_option)) && batch) return 2;
    if (opened && frame > 0) {
      if (frame >= session.frameCount()) {
        std::fprintf(stderr, "error: --frame: %d is past the last frame %d\n", frame,
                     session.frameCount() - 1);
        if (batch) return 2;
      } else if (!session.setCurrentFrame(frame) && batch) {
        return 2;
      }
    }
    if (opened && parser.isSet(labeling_option)) window.setLabelingMode(true);
    if (opened && parser.isSet(panels_option))
      for (const QString& panel : parser.value(panels_option).split(',', Qt::SkipEmptyParts))
        if (!window.showPanel(panel.trimmed()) && batch) return 2;
    if (opened && parser.isSet(focus_option)) window.focusColourViewOnHand();
  } else if (batch) {
    std::fprintf(stderr, "error: --screenshot and --profile-scrub need a sequence to open\n");
    return 2;
  }
  if (profile_frames > 0) {
    QTimer::singleShot(200, &app, [&] {
      hoi::ScrubProfile profile = window.profileScrub(profile_frames, profile_pace_fps);
      const auto median = [](std::vector<double> v) {
        std::sort(v.begin(), v.end());
        return v[v.size() / 2];
      };
      std::vector<double>& times = profile.total_ms;
      std::sort(times.begin(), times.end());
      std::printf("scrubbed %d frames of %s with every overlay%s: min %.2f ms, p90 %.2f ms, max %.2f ms\n",
                  profile_frames, positional.first().toLocal8Bit().constData(),
                  profile_pace_fps > 0 ? qPrintable(QString(", a step every %1 ms").arg(1000.0 / profile_pace_fps, 0, 'f', 1)) : "",
                  times.front(),
                  times[times.size() * 9 / 10], times.back());
      std::printf("median per step: frame and overlays %.2f ms, 3D render %.2f ms, 2D views and events %.2f ms\n",
                  median(profile.frame_ms), median(profile.view3d_ms), median(profile.views2d_ms));
      std::printf("median redraw ms: %.2f\n", times[times.size() / 2]);
      std::fflush(stdout);
      app.exit(0);
    });
  } else if (parser.isSet(export_option)) {
    QTimer::singleShot(200, &app, [&] {
      const int last = parser.isSet(last_option) ? parser.value(last_option).toInt() : session.frameCount() - 1;
      const int written = window.exportFrameRange(parser.value(view_option), frame, last, parser.value(export_option));
      std::printf("wrote %d frames to %s\n", written, parser.value(export_option).toLocal8Bit().constData());
      app.exit(written > 0 ? 0 : 2);
    });
  } else if (batch) {
    // Let the window lay out and paint once before grabbing it.
    QTimer::singleShot(200, &app, [&] {
      app.exit(window.saveViewImage(parser.value(view_option), parser.value(screenshot_option)) ? 0 : 2);
    });
  }
  return app.exec();
}
