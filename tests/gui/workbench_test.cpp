// Drives the workbench window as a user does: open, step with the keys, play, screenshot.
#include <QDir>
#include <QSet>
#include <QSignalSpy>
#include <QSurfaceFormat>
#include <QTemporaryDir>
#include <QVTKOpenGLNativeWidget.h>
#include <QtTest>
#include <limits>

#include <QComboBox>
#include <QTableWidget>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "eval/fingertip_labels.h"
#include "eval/metrics.h"
#include "pipeline/results_io.h"
#include "pipeline/sequence_run.h"
#include "widgets/plots_panel.h"
#include "widgets/point_cloud_view.h"
#include <QDockWidget>
#include <QSettings>
#include "base/json_io.h"
#include "io/sequence_folder.h"
#include "io/openni_source.h"
#include "widgets/timeline_widget.h"
#include "widgets/tuning_panel.h"
#include <QAction>
#include <QCheckBox>
#include <QDoubleSpinBox>
#include <QSpinBox>
#include "object/deformation_graph.h"
#include "synth/scenario_writer.h"
#include "widgets/evaluation_panel.h"
#include "widgets/frame_prefetcher.h"
#include "widgets/image_view.h"
#include "widgets/labeling_controller.h"
#include "widgets/finger_palette.h"
#include "widgets/session.h"
#include "workbench/main_window.h"

namespace hoi {

class WorkbenchTest : public QObject {
  Q_OBJECT

 private:
  QTemporaryDir dir_;
  QString demo_;

  // A fresh generated sequence (so that label autosaves of one test do not reach another).
  static QString freshSequence(QTemporaryDir& dir, const std::string& scenario, int frames) {
    SynthesisOptions options;
    options.scenario = scenario;
    options.frame_count = frames;
    const QString seq = dir.filePath(QString::fromStdString(scenario));
    if (synthesizeScenario(options, seq.toStdString()) != frames) return QString();
    return seq;
  }

  // A left press and release at a sub-pixel widget position, as a mouse delivers it.
  static void clickAt(QWidget* widget, const QPointF& at) {
    QMouseEvent press(QEvent::MouseButtonPress, at, widget->mapToGlobal(at.toPoint()), Qt::LeftButton,
                      Qt::LeftButton, Qt::NoModifier);
    QApplication::sendEvent(widget, &press);
    QMouseEvent release(QEvent::MouseButtonRelease, at, widget->mapToGlobal(at.toPoint()), Qt::LeftButton,
                        Qt::NoButton, Qt::NoModifier);
    QApplication::sendEvent(widget, &release);
  }
  static void dragWith(QWidget* widget, Qt::MouseButton button, const QPointF& from, const QPointF& to) {
    QMouseEvent press(QEvent::MouseButtonPress, from, widget->mapToGlobal(from.toPoint()), button, button, Qt::NoModifier);
    QApplication::sendEvent(widget, &press);
    const QPointF mid = (from + to) / 2;
    QMouseEvent move1(QEvent::MouseMove, mid, widget->mapToGlobal(mid.toPoint()), Qt::NoButton, button, Qt::NoModifier);
    QApplication::sendEvent(widget, &move1);
    QMouseEvent move2(QEvent::MouseMove, to, widget->mapToGlobal(to.toPoint()), Qt::NoButton, button, Qt::NoModifier);
    QApplication::sendEvent(widget, &move2);
    QMouseEvent release(QEvent::MouseButtonRelease, to, widget->mapToGlobal(to.toPoint()), button, Qt::NoButton,
                        Qt::NoModifier);
    QApplication::sendEvent(widget, &release);
  }

  // Number of distinct colours in a region: a blank or single-colour view has very few.
  static int distinctColours(const QImage& image, const QRect& region) {
    QSet<QRgb> colours;
    for (int y = region.top(); y <= region.bottom(); y += 2)
      for (int x = region.left(); x <= region.right(); x += 2) colours.insert(image.pixel(x, y));
    return colours.size();
  }

  // movebox with a full run written by the same code as `hoi run`, loaded into a window.
  struct PhysicsFixture {
    QTemporaryDir dir;
    QString seq, results;
  };
  static bool makePhysicsFixture(PhysicsFixture& f, int frames, PipelineOptions options = {}) {
    f.seq = freshSequence(f.dir, "movebox", frames);
    if (f.seq.isEmpty()) return false;
    PerturbedGtInputs inputs = loadPerturbedGtInputs(f.seq.toStdString());
    const auto run = runPerturbedGroundTruth(inputs, options, RefinementMode::kFull, 0);
    ParameterRegistry registry = makeParameterRegistry(options);
    f.results = f.dir.filePath("full.json");
    writeResults(f.results.toStdString(), "movebox", "full", "perturbed-gt", registry.toJson(), run);
    return true;
  }
  // One 200-frame movebox with a full run, shared by the physics tests (made on first use).
  std::unique_ptr<PhysicsFixture> physics_;
  PhysicsFixture& physics() {
    if (!physics_) {
      physics_ = std::make_unique<PhysicsFixture>();
      if (!makePhysicsFixture(*physics_, 200)) qFatal("cannot make the movebox fixture");
    }
    return *physics_;
  }
  // Opens the fixture with its results; returns the first frame with physics and two contacts.
  static int openPhysicsWindow(PhysicsFixture& f, Session& session, MainWindow& window) {
    window.resize(1400, 800);
    window.show();
    if (!QTest::qWaitForWindowExposed(&window) || !window.openSequence(f.seq) || !window.loadResults(f.results)) return -1;
    return firstActiveFrame(session);
  }
  static int firstActiveFrame(const Session& session) {
    for (const FrameResult& r : session.loadedResults(0).frames)
      if (r.physics_active && r.contactCount() >= 2) return r.index;
    return -1;
  }


 private slots:
  void initTestCase() {
    QVERIFY(dir_.isValid());
    demo_ = dir_.filePath("demo");
    SynthesisOptions options;
    options.frame_count = 6;
    QCOMPARE(synthesizeScenario(options, demo_.toStdString()), 6);
  }

  void labelsOfNearbyMarkersDoNotOverlap() {
    // Two fingertips side by side (their names would overlap) and one far away.
    const QRectF thumb(10, 10, 80, 12), index(40, 12, 80, 12), pinky(200, 10, 80, 12);
    const std::vector<QPointF> corners = ImageView::layoutLabels({thumb, index, pinky});
    QCOMPARE(corners.size(), size_t(3));
    QCOMPARE(corners[0], thumb.topLeft());
    QVERIFY(!QRectF(corners[1], index.size()).intersects(thumb));
    QCOMPARE(corners[1].x(), index.x());  // moved up or down only
    QVERIFY(std::abs(corners[1].y() - index.y()) <= 2.0 * index.height());
    QCOMPARE(corners[2], pinky.topLeft());
  }

  void opensAndStepsWithKeys() {
    Session session;
    MainWindow window(&session, false);
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    QVERIFY(window.openSequence(demo_));
    QCOMPARE(session.frameCount(), 6);
    QCOMPARE(session.currentFrameIndex(), 0);
    QTest::keyClick(&window, Qt::Key_Right);
    QCOMPARE(session.currentFrameIndex(), 1);
    QTest::keyClick(&window, Qt::Key_Right);
    QTest::keyClick(&window, Qt::Key_Left);
    QCOMPARE(session.currentFrameIndex(), 1);
    QTest::keyClick(&window, Qt::Key_Left);
    QTest::keyClick(&window, Qt::Key_Left);  // clamps at the first frame
    QCOMPARE(session.currentFrameIndex(), 0);
    // Keys pressed over the 3D view still drive the timeline.
    QWidget* view = window.findChild<QWidget*>("cloud_view");
    QVERIFY(view);
    QTest::keyClick(view, Qt::Key_Right);
    QCOMPARE(session.currentFrameIndex(), 1);
  }

  void spacePlaysToTheEnd() {
    Session session;
    MainWindow window(&session, false);
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    QVERIFY(window.openSequence(demo_));
    QTest::keyClick(&window, Qt::Key_Space);
    QTRY_COMPARE_WITH_TIMEOUT(session.currentFrameIndex(), 5, 5000);
  }

  void screenshotShowsAllThreeViews() {
    Session session;
    MainWindow window(&session, false);
    window.resize(1280, 640);
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    QVERIFY(window.openSequence(demo_));
    QVERIFY(session.setCurrentFrame(3));
    QVERIFY(session.currentCloud().size() > 10000);
    const QString path = dir_.filePath("shot.png");
    QVERIFY(window.saveScreenshot(path));
    QImage shot(path);
    QVERIFY(!shot.isNull());
    // Depth (left third), colour (middle), 3D (right) each carry content.
    const int w = shot.width(), h = shot.height();
    for (int third = 0; third < 3; ++third) {
      const QRect region(third * w / 3 + 20, h / 4, w / 3 - 40, h / 2);
      QVERIFY2(distinctColours(shot, region) > 8, qPrintable(QString("view %1 looks blank").arg(third)));
    }
  }

  void groundTruthIsDrawnForAGeneratedSequence() {
    QTemporaryDir dir;
    SynthesisOptions options;
    options.scenario = "movebox";
    options.frame_count = 40;
    const QString seq = dir.filePath("movebox");
    QCOMPARE(synthesizeScenario(options, seq.toStdString()), 40);
    Session session;
    MainWindow window(&session, false);
    window.resize(1280, 640);
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    QVERIFY(window.openSequence(seq));
    QVERIFY(session.hasGroundTruth());
    QVERIFY(session.handModel().has_value());
    QVERIFY(!session.objectMesh().empty());
    QVERIFY(session.setCurrentFrame(25));
    auto* color = window.findChild<ImageView*>("color_view");
    QVERIFY(color);
    QCOMPARE(static_cast<int>(color->markers().size()), 5);
    // The markers sit where the ground truth projects the fingertips.
    QCOMPARE(color->markers()[0].pixel.x(), session.groundTruthFrame(25)->tips_px[0].x());
    QVERIFY(window.saveScreenshot(dir.filePath("gt.png")));
  }

  void badSequenceIsReportedAndPreviousStaysOpen() {
    Session session;
    MainWindow window(&session, false);
    QVERIFY(window.openSequence(demo_));
    QVERIFY(!window.openSequence(dir_.filePath("does-not-exist")));
    QVERIFY(window.lastError().contains("does-not-exist"));
    QCOMPARE(session.frameCount(), 6);
  }

  void corruptFrameIsReportedNotFatal() {
    QTemporaryDir dir;
    SynthesisOptions options;
    options.frame_count = 3;
    const QString seq = dir.filePath("seq");
    synthesizeScenario(options, seq.toStdString());
    QFile corrupt(seq + "/depth/000002.png");
    QVERIFY(corrupt.open(QIODevice::WriteOnly | QIODevice::Truncate));
    corrupt.write("not a png");
    corrupt.close();
    Session session;
    MainWindow window(&session, false);
    QVERIFY(window.openSequence(seq));
    QSignalSpy errors(&session, &Session::errorOccurred);
    QVERIFY(!session.setCurrentFrame(2));
    QCOMPARE(errors.count(), 1);
    QVERIFY(window.lastError().contains("000002.png"));
    QCOMPARE(session.currentFrameIndex(), 0);
  }

  void clicksLandOnTheClickedPixelAtEveryZoomAndPan() {
    QTemporaryDir dir;
    const QString seq = freshSequence(dir, "demo", 3);
    QVERIFY(!seq.isEmpty());
    Session session;
    MainWindow window(&session, false);
    window.resize(1280, 700);
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    QVERIFY(window.openSequence(seq));
    window.setLabelingMode(true);
    QVERIFY(window.labeling()->isActive());
    auto* view = window.findChild<ImageView*>("color_view");
    QVERIFY(view);
    QCOMPARE(view->image().width(), 640);

    // At zoom 1 the mapping is the fitted rectangle: checked independently of imageToWidget.
    const double fit = std::min(view->width() / 640.0, view->height() / 480.0);
    const QPointF corner((view->width() - 640 * fit) / 2, (view->height() - 480 * fit) / 2);
    const QPointF expected = corner + QPointF(100.5, 200.5) * fit;
    QVERIFY(std::abs(view->imageToWidget(QPointF(100, 200)).x() - expected.x()) < 1e-9);
    QVERIFY(std::abs(view->imageToWidget(QPointF(100, 200)).y() - expected.y()) < 1e-9);

    struct State {
      double wheel_steps;
      QPointF pan_drag;
    };
    const State states[] = {{0, {0, 0}}, {4, {0, 0}}, {6, {-40, 25}}, {9, {35, -60}}};
    int frame = 0;
    for (const State& state : states) {
      QVERIFY(session.setCurrentFrame(frame));
      view->resetView();
      const QPointF centre(view->width() / 2.0, view->height() / 2.0);
      for (int k = 0; k < state.wheel_steps; ++k) {
        QWheelEvent wheel(centre + QPointF(13, -7), view->mapToGlobal((centre + QPointF(13, -7)).toPoint()), QPoint(),
                          QPoint(0, 120), Qt::NoButton, Qt::NoModifier, Qt::NoScrollPhase, false);
        QApplication::sendEvent(view, &wheel);
      }
      if (state.pan_drag != QPointF()) dragWith(view, Qt::RightButton, centre, centre + state.pan_drag);
      // Targets: image pixels now visible near the view centre.
      const QPointF c = view->widgetToImage(centre);
      window.labeling()->selectTip(0);
      for (int t = 0; t < kFingerCount; ++t) {
        const QPointF target(std::round(c.x()) + 3 * t - 6, std::round(c.y()) + 2 * t - 4);
        clickAt(view, view->imageToWidget(target));
        const FrameLabels* labels = session.labels().labels().frame(frame);
        QVERIFY(labels);
        QVERIFY2(std::abs((*labels)[t].x - target.x()) <= 0.5 && std::abs((*labels)[t].y - target.y()) <= 0.5,
                 qPrintable(QString("zoom %1: tip %2 at %3,%4 for %5,%6").arg(view->zoom()).arg(t)
                                .arg((*labels)[t].x).arg((*labels)[t].y).arg(target.x()).arg(target.y())));
      }
      QCOMPARE(window.labeling()->selectedTip(), 0);  // advanced through the five and wrapped
      // What is drawn is where it was clicked: the pinky's colour (drawn last) under its click point.
      const QImage shot = view->grab().toImage();
      const FingertipLabel& pinky = (*session.labels().labels().frame(frame))[4];
      const QColor drawn = shot.pixelColor(view->imageToWidget(QPointF(pinky.x, pinky.y)).toPoint());
      QVERIFY2(std::abs(drawn.red() - fingerColour(4).red()) < 40 && std::abs(drawn.green() - fingerColour(4).green()) < 40 &&
                   std::abs(drawn.blue() - fingerColour(4).blue()) < 40,
               qPrintable(drawn.name()));
      frame = (frame + 1) % 3;
    }
  }

  void dragNudgeUndoRedoAndAutosave() {
    QTemporaryDir dir;
    const QString seq = freshSequence(dir, "demo", 3);
    Session session;
    MainWindow window(&session, false);
    window.resize(1280, 700);
    window.show();
    window.activateWindow();
    QVERIFY(QTest::qWaitForWindowActive(&window));  // window shortcuts (Ctrl+Z) need the active window
    QVERIFY(window.openSequence(seq));
    const QString file = seq + "/fingertip_labels.json";
    QCOMPARE(session.labelsPath(), file);
    window.setLabelingMode(true);
    auto* view = window.findChild<ImageView*>("color_view");
    const auto saved = [&]() { return readLabels(file.toStdString()); };

    clickAt(view, view->imageToWidget(QPointF(320, 240)));  // thumb
    QCOMPARE(saved().frames.at(0)[0].x, session.labels().labels().frames.at(0)[0].x);
    // Drag the thumb 40 image pixels to the right.
    const QPointF from = view->imageToWidget(QPointF(320, 240));
    dragWith(view, Qt::LeftButton, from, view->imageToWidget(QPointF(360, 250)));
    QVERIFY(std::abs(saved().frames.at(0)[0].x - 360) <= 0.5);
    QVERIFY(std::abs(saved().frames.at(0)[0].y - 250) <= 0.5);
    QCOMPARE(window.labeling()->selectedTip(), 0);  // dragging selects what it moves
    const double x = saved().frames.at(0)[0].x;
    QTest::keyClick(&window, Qt::Key_Right);
    QCOMPARE(saved().frames.at(0)[0].x, x + 1);
    QTest::keyClick(&window, Qt::Key_Right, Qt::ShiftModifier);
    QCOMPARE(saved().frames.at(0)[0].x, x + 11);
    QTest::keyClick(&window, Qt::Key_O);
    QCOMPARE(saved().frames.at(0)[0].visibility, kLabelledOccluded);
    QTest::keyClick(&window, Qt::Key_Z, Qt::ControlModifier);  // undo the toggle
    QCOMPARE(saved().frames.at(0)[0].visibility, kLabelledVisible);
    QTest::keyClick(&window, Qt::Key_Z, Qt::ControlModifier);  // undo the big nudge
    QCOMPARE(saved().frames.at(0)[0].x, x + 1);
    QTest::keyClick(&window, Qt::Key_Z, Qt::ControlModifier | Qt::ShiftModifier);  // redo it
    QCOMPARE(saved().frames.at(0)[0].x, x + 11);
    QTest::keyClick(&window, Qt::Key_Delete);
    QCOMPARE(saved().frames.count(0), size_t(0));

    // Frame keys, copy and interpolation.
    QTest::keyClick(&window, Qt::Key_Z, Qt::ControlModifier);  // the thumb is back
    QTest::keyClick(&window, Qt::Key_D);
    QCOMPARE(session.currentFrameIndex(), 1);
    QTest::keyClick(&window, Qt::Key_C);
    QCOMPARE(saved().frames.at(1)[0].placement, LabelPlacement::kCopied);
    QTest::keyClick(&window, Qt::Key_U);  // frames 0 and 1 have one tip only: 2 is next
    QCOMPARE(session.currentFrameIndex(), 2);
    clickAt(view, view->imageToWidget(QPointF(400, 260)));
    QTest::keyClick(&window, Qt::Key_A);
    QCOMPARE(session.currentFrameIndex(), 1);
    QTest::keyClick(&window, Qt::Key_I);  // replaces the copy by the interpolation of frames 0 and 2
    QCOMPARE(saved().frames.at(1)[0].placement, LabelPlacement::kInterpolated);
    QVERIFY(std::abs(saved().frames.at(1)[0].x - (x + 11 + 400) / 2) < 0.5);

    // A click beside the image (zoomed out, so that it is inside the widget) places nothing.
    const auto before = session.labels().labels().frames;
    view->setZoom(2.0, QPointF(5, 5));
    clickAt(view, view->imageToWidget(QPointF(-3, -3)));
    QCOMPARE(session.labels().labels().frames, before);
    QVERIFY(window.lastError().isEmpty());

    // Reopening the sequence loads what was autosaved.
    Session again;
    MainWindow second(&again, false);
    QVERIFY(second.openSequence(seq));
    QCOMPARE(again.labels().labels().frames, saved().frames);
  }

  void labelsOfAnotherSequenceAreNotOverwritten() {
    QTemporaryDir dir;
    const QString seq = freshSequence(dir, "demo", 3);
    const QString file = seq + "/fingertip_labels.json";
    QFile bad(file);
    QVERIFY(bad.open(QIODevice::WriteOnly));
    bad.write(R"({"format": "hoi-labels/1", "sequence": "other", "image_size": [640, 480], "frames": []})");
    bad.close();
    const QByteArray before = [&] { QFile f(file); f.open(QIODevice::ReadOnly); return f.readAll(); }();
    Session session;
    MainWindow window(&session, false);
    window.show();
    QVERIFY(window.openSequence(seq));
    QVERIFY(window.lastError().contains("other"));
    window.setLabelingMode(true);
    auto* view = window.findChild<ImageView*>("color_view");
    clickAt(view, view->imageToWidget(QPointF(100, 100)));
    QCOMPARE(session.labels().labels().frames.size(), size_t(1));  // labelled in memory
    QFile after(file);
    QVERIFY(after.open(QIODevice::ReadOnly));
    QCOMPARE(after.readAll(), before);  // the other sequence's file is untouched
  }

  // A recording's ground truth may hold the tips only: no object model, no held flags, no contacts.
  // The panel keeps it as the reference (the hold then comes from the results) and reads what
  // `hoi eval` computes on the same files.
  void evaluationPanelAgreesWithTheCliOnATruthWithoutModels() {
    QTemporaryDir dir;
    const QString seq = freshSequence(dir, "movebox", 8);
    QVERIFY(!seq.isEmpty());
    const std::string gt_path = (seq + "/ground_truth.json").toStdString();
    nlohmann::json j = readJsonFile(gt_path);
    j["object"].erase("mesh");
    j["object"]["name"] = "cup";  // not one the project can build by name
    for (auto& frame : j["frames"]) {
      frame.erase("held");
      frame.erase("contacts");
    }
    writeJsonFileAtomically(gt_path, j);
    const GroundTruth truth = readGroundTruth(gt_path);
    std::vector<FrameResult> frames;
    for (const auto& f : truth.frames) {
      FrameResult r;
      r.index = f.index;
      r.tips_m = f.tips_m;
      for (int t = 0; t < kFingerCount; ++t) {
        r.tips_px[t] = f.tips_px[t] + Eigen::Vector2d(2.0, 0.0);
        r.tips[t].final_distance_m = t == 0 && f.index % 2 ? 0.001 : 0.03;  // fewer than two contacts
      }
      r.object_carried = f.index >= 4;
      frames.push_back(r);
    }
    const QString path = dir.filePath("full.json");
    writeResults(path.toStdString(), "movebox", "full", "test", nlohmann::json::object(), frames);
    const ModeMetrics cli = evaluateResults(readResults(path.toStdString()), referenceFromGroundTruth(truth), 0.004);
    QVERIFY(cli.implausible_ratio.has_value());
    QCOMPARE(*cli.implausible_ratio, 1.0);  // the carried frames 4..7, each with at most one contact

    Session session;
    MainWindow window(&session, false);
    window.resize(1400, 700);
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    QVERIFY(window.openSequence(seq));
    QVERIFY(session.groundTruth());
    QVERIFY(session.groundTruthWarning().contains("not its models"));
    QVERIFY(window.loadResults(path));
    window.findChild<QComboBox*>("evaluation_reference")->setCurrentIndex(1);  // ground truth
    const auto& panel = window.evaluationPanel()->metrics();
    QCOMPARE(static_cast<int>(panel.size()), 1);
    QVERIFY(panel[0].implausible_ratio.has_value());
    QCOMPARE(*panel[0].implausible_ratio, *cli.implausible_ratio);
    QCOMPARE(panel[0].held_frames, cli.held_frames);
    QCOMPARE(panel[0].mean_px_error, cli.mean_px_error);
  }

  void evaluationPanelShowsTheTablesOfTheLoadedResults() {
    QTemporaryDir dir;
    const QString seq = freshSequence(dir, "movebox", 8);
    QVERIFY(!seq.isEmpty());
    const GroundTruth truth = readGroundTruth((seq + "/ground_truth.json").toStdString());
    // Two fake runs: tips 3 px and 9 px right of the ground truth.
    QStringList files;
    for (const auto& [mode, shift] : {std::pair<std::string, double>{"bl", 9.0}, {"full", 3.0}}) {
      std::vector<FrameResult> frames;
      for (const auto& f : truth.frames) {
        FrameResult r;
        r.index = f.index;
        for (int t = 0; t < kFingerCount; ++t) {
          r.tips_m[t] = f.tips_m[t];
          r.tips_px[t] = f.tips_px[t] + Eigen::Vector2d(shift, 0);
        }
        r.theta = f.theta;
        if (mode == "full") r.object_pose = Eigen::Isometry3d(f.object_pose);  // bl's W stays at the camera
        frames.push_back(r);
      }
      const QString path = dir.filePath(QString::fromStdString(mode) + ".json");
      writeResults(path.toStdString(), "movebox", mode, "test", nlohmann::json::object(), frames);
      files << path;
    }
    Session session;
    MainWindow window(&session, false);
    window.resize(1400, 700);
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    QVERIFY(window.openSequence(seq));
    for (const QString& f : files) QVERIFY(window.loadResults(f));
    auto* table = window.findChild<QTableWidget*>("evaluation_table");
    QVERIFY(table);
    auto* reference = window.findChild<QComboBox*>("evaluation_reference");
    reference->setCurrentIndex(1);  // ground truth
    QCOMPARE(table->rowCount(), 2);
    QCOMPARE(table->item(0, 0)->text(), QString("bl"));
    QCOMPARE(table->item(0, 1)->text(), QString("9.00"));
    QCOMPARE(table->item(1, 1)->text(), QString("3.00"));
    // Where the error lies: one row per bucket of the ground truth, a column per mode; every tip of
    // full is 3 px off, so each bucket's own mean reads 3.0.
    auto* breakdown = window.findChild<QTableWidget*>("evaluation_breakdown");
    QVERIFY(breakdown);
    QCOMPARE(breakdown->columnCount(), 2);
    QVERIFY(breakdown->rowCount() >= 1);
    double share_sum = 0.0;
    for (int row = 0; row < breakdown->rowCount(); ++row) {
      QVERIFY(breakdown->item(row, 1));
      QVERIFY(breakdown->item(row, 1)->text().endsWith("(3.0)"));
      share_sum += breakdown->item(row, 1)->text().section(' ', 0, 0).toDouble();
    }
    QVERIFY(std::abs(share_sum - 3.0) < 0.01 * breakdown->rowCount());
    // Physical accuracy: a row per metric, a column per mode and one for the ground truth. full's W
    // is the truth's; the hands are the truth's, so they sink into the object as deep as its own.
    auto* physical = window.findChild<QTableWidget*>("evaluation_physical");
    QVERIFY(physical);
    QCOMPARE(physical->columnCount(), 3);
    QCOMPARE(physical->horizontalHeaderItem(2)->text(), QString("ground truth"));
    QCOMPARE(physical->verticalHeaderItem(0)->text(), QString("object mm"));
    QCOMPARE(physical->item(0, 1)->text(), QString("0.00"));
    QVERIFY(physical->item(0, 0)->text().toDouble() > 100.0);  // the object is ~0.4 m from the camera
    QCOMPARE(physical->item(4, 1)->text(), physical->item(4, 2)->text());
    QVERIFY(physical->item(4, 2)->text() != QString("n/a"));
    QCOMPARE(physical->item(2, 0)->text(), QString("n/a"));  // no physics frame
    // Against labels: one label 4 px above full's thumb on frame 2.
    reference->setCurrentIndex(0);
    QCOMPARE(table->rowCount(), 2);  // nothing labelled yet: the ground truth stands in
    QCOMPARE(window.evaluationPanel()->referenceName(), QString("ground truth"));
    QVERIFY(window.evaluationPanel()->statusText().contains("the ground truth stands in"));
    QVERIFY(session.setCurrentFrame(2));
    window.setLabelingMode(true);
    auto* view = window.findChild<ImageView*>("color_view");
    const Eigen::Vector2d full_thumb = truth.frames[2].tips_px[0] + Eigen::Vector2d(3, -4);
    clickAt(view, view->imageToWidget(QPointF(full_thumb.x(), full_thumb.y())));
    QCOMPARE(table->rowCount(), 2);
    QCOMPARE(table->item(1, 1)->text(), QString("4.00"));
    QCOMPARE(window.evaluationPanel()->metrics()[0].tips, 1);
    QVERIFY(!window.evaluationPanel()->statusText().contains("stands in"));
    // Results markers are drawn in the colour view: 5 per mode, plus ground truth and the label.
    QCOMPARE(static_cast<int>(view->markers().size()), 5 * 2 + 5 + 1);
    QVERIFY(window.saveScreenshot(dir.filePath("evaluation.png")));
    QVERIFY(!window.loadResults(dir.filePath("missing.json")));
    QVERIFY(window.lastError().contains("missing.json"));
  }

  // Contact labels of neighbouring fingers get rows of their own; a label alone, or one beside the
  // others, stays at its anchor.
  void contactLabelsAreStackedInRows() {
    const std::vector<QPointF> anchors = {{100, 50}, {120, 52}, {140, 49}, {400, 50}, {130, 300}};
    const std::vector<double> widths = {200, 200, 200, 100, 200};
    const std::vector<double> offsets = stackedLabelOffsets(anchors, widths, 18.0);
    QCOMPARE(static_cast<int>(offsets.size()), 5);
    QCOMPARE(offsets[2], 0.0);   // the lowest of the three overlapping ones
    QCOMPARE(offsets[3], 0.0);   // far to the right: covers nothing
    QCOMPARE(offsets[4], 0.0);   // far above
    for (size_t a = 0; a < 3; ++a) {
      QVERIFY(offsets[a] >= 0.0);
      for (size_t b = a + 1; b < 3; ++b)
        QVERIFY(std::abs((anchors[a].y() + offsets[a]) - (anchors[b].y() + offsets[b])) >= 18.0 - 1e-9);
    }
    // Anchors behind the camera project to huge, infinite or NaN pixels: they keep their place and
    // the layout ends (at 1e20, y + 18 == y, and an unguarded search never did).
    const double inf = std::numeric_limits<double>::infinity(), nan = std::numeric_limits<double>::quiet_NaN();
    const std::vector<QPointF> far = {{0, 1e20}, {10, 1e20}, {0, inf}, {nan, 5}, {0, 0}, {5, 1}};
    const std::vector<double> far_offsets = stackedLabelOffsets(far, std::vector<double>(far.size(), 200.0), 18.0);
    for (int k = 0; k < 4; ++k) QCOMPARE(far_offsets[k], 0.0);
    QCOMPARE(far_offsets[4], 0.0);
    QCOMPARE(far_offsets[5], 17.0);  // above the label at y 0
    // A label at the view's left or right edge moves inwards until it fits; one inside stays.
    QCOMPARE(labelCentreInView(20.0, 300.0, 640.0), 154.0);
    QCOMPARE(labelCentreInView(630.0, 300.0, 640.0), 486.0);
    QCOMPARE(labelCentreInView(320.0, 300.0, 640.0), 320.0);
    QCOMPARE(labelCentreInView(20.0, 700.0, 640.0), 320.0);
  }

  // The table's support contacts are drawn like a tip's (cones, forces) and the inspector says what
  // they carry.
  void supportContactsAreDrawnAndInspected() {
    PhysicsFixture f;
    PipelineOptions options;
    options.dynamics.support_contacts = true;
    options.dynamics.activation_motion_m = 0.0;  // the physics in every frame: the box rests at first
    QVERIFY(makePhysicsFixture(f, 20, options));
    Session session;
    MainWindow window(&session, false);
    window.resize(1400, 800);
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    QVERIFY(window.openSequence(f.seq) && window.loadResults(f.results));
    QVERIFY(session.setCurrentFrame(2));  // resting (the 20-frame box is lifted from frame 6)
    PointCloudView* view = window.cloudView();
    QVERIFY(!view->physicsOverlay().supports.empty());
    QVERIFY2(window.inspectorText().contains("the table"), qPrintable(window.inspectorText()));
    const int with_supports = view->physicsLineCount();
    window.findChild<QAction*>("layer_cones")->setChecked(false);
    window.findChild<QAction*>("layer_forces")->setChecked(false);
    QVERIFY(view->physicsLineCount() < with_supports);
    window.findChild<QAction*>("layer_cones")->setChecked(true);
    window.findChild<QAction*>("layer_forces")->setChecked(true);
  }

  // object.nonrigid: a run's frames carry their deformation graph and the run names the canonical
  // surface; the 3D view draws the surface through each frame's graph, coloured by displacement,
  // with the graph's nodes and edges, and the tuning panel switches the tracker rigid / non-rigid.
  void deformedObjectsAreDrawnThroughTheirGraph() {
    PhysicsFixture f;
    QVERIFY(makePhysicsFixture(f, 8));
    Session session;
    MainWindow window(&session, false);
    window.resize(1200, 700);
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    QVERIFY(window.openSequence(f.seq));
    const TriangleMesh canonical = subdivideToEdgeLength(session.objectMesh(), 0.004);
    QVERIFY(!canonical.empty());
    DeformationGraph graph(canonical.vertices, NonRigidOptions{});
    QVERIFY(graph.nodeCount() > 10);
    // Half the object 6 mm towards the camera (and the rest where it was).
    for (DeformationNode& g : graph.mutableNodes())
      if (g.position.x() > 0.0) g.translation = Eigen::Vector3d(0.0, 0.0, -0.006);
    const auto snapshot = std::make_shared<const DeformationSnapshot>(graph.snapshot());
    LoadedResults run = readLoadedResults(f.results.toStdString());
    for (FrameResult& r : run.frames)
      if (r.index >= 3) r.object_deformation = snapshot;
    saveTriangleMeshPly(canonical, f.dir.filePath("deformed.object.canonical.ply").toStdString());
    const QString results = f.dir.filePath("deformed.json");
    writeResults(results.toStdString(), "movebox", "full", "tracker", nlohmann::json::object(), run.frames, {}, {},
                 nullptr, "deformed.object.canonical.ply");
    QVERIFY(window.loadResults(results));
    PointCloudView* view = window.cloudView();
    QVERIFY(session.setCurrentFrame(1));  // not deformed yet
    QCOMPARE(view->deformationNodeCount(), 0);
    QCOMPARE(view->shownDeformationMm(), 0.0);
    QVERIFY(session.setCurrentFrame(4));
    QCOMPARE(view->deformationNodeCount(), graph.nodeCount());
    QVERIFY(view->deformationEdgeCount() >= graph.nodeCount());
    QVERIFY2(view->shownDeformationMm() > 5.9 && view->shownDeformationMm() < 6.1,
             qPrintable(QString::number(view->shownDeformationMm())));
    view->showFullDetail();
    view->renderToImage().save(f.dir.filePath("deformed.png"));
    QAction* graph_layer = window.findChild<QAction*>("layer_deformation_graph");
    QVERIFY(graph_layer && graph_layer->isChecked());
    graph_layer->setChecked(false);
    QVERIFY(!view->deformationLayers().graph);
    QVERIFY(view->shownDeformationMm() > 3.0);  // the surface stays deformed
    window.findChild<QAction*>("layer_deformation_colours")->setChecked(false);
    QVERIFY(!view->deformationLayers().colours);
    graph_layer->setChecked(true);
    window.findChild<QAction*>("layer_deformation_colours")->setChecked(true);
    // Saved from the workbench, the run keeps its deformation and canonical surface.
    const std::filesystem::path saved = f.dir.filePath("saved.json").toStdString();
    session.saveResults(0, saved);
    const LoadedResults back = readLoadedResults(saved);
    QVERIFY(!back.object_canonical_model_path.empty());
    QVERIFY(std::filesystem::exists(back.object_canonical_model_path));
    QVERIFY(back.frames[4].object_deformation && back.frames[4].object_deformation->nodes.size() == snapshot->nodes.size());
    // The rigid / non-rigid switch is the registry's object.nonrigid.
    QCheckBox* nonrigid = window.tuningPanel()->nonRigidSwitch();
    QVERIFY(nonrigid && !nonrigid->isChecked());
    nonrigid->setChecked(true);
    QCOMPARE(session.parameters().get("object.nonrigid"), 1.0);
    QCOMPARE(qobject_cast<QSpinBox*>(window.tuningPanel()->editor("object.nonrigid"))->value(), 1);
    session.setParameter("object.nonrigid", 0.0);
    QVERIFY(!nonrigid->isChecked());
  }

  void physicsLayersMarkersAndInspector() {
    PhysicsFixture& f = physics();
    Session session;
    MainWindow window(&session, false);
    const int frame = openPhysicsWindow(f, session, window);
    QVERIFY(frame > 0);
    QVERIFY(session.setCurrentFrame(frame));
    PointCloudView* view = window.cloudView();
    const int all_lines = view->physicsLineCount();
    QVERIFY(all_lines > 10);
    // Layer toggles: cones off removes their eight lines per candidate.
    QAction* cones = window.findChild<QAction*>("layer_cones");
    QVERIFY(cones);
    cones->setChecked(false);
    QVERIFY(view->physicsLineCount() < all_lines);
    cones->setChecked(true);
    QCOMPARE(view->physicsLineCount(), all_lines);
    window.findChild<QAction*>("layer_finger_0")->setChecked(false);
    QVERIFY(view->physicsLineCount() < all_lines);
    window.findChild<QAction*>("layer_finger_0")->setChecked(true);
    // The inspector lists the five tips of the frame.
    QVERIFY(window.inspectorText().contains("thumb"));
    QVERIFY(window.inspectorText().contains("pinky"));
    // ... and why each is in contact: Eq. 5 with every tip left out in turn.
    QVERIFY2(window.inspectorText().contains("Why each contact"), qPrintable(window.inspectorText()));
    QVERIFY(window.inspectorText().contains("needed"));
    // A click on a drawn contact (in the view's native window) picks its finger for the inspector.
    QTest::qWait(300);  // still: the full detail
    view->renderNow();
    const ContactOverlay* picked = nullptr;
    for (const ContactOverlay& c : view->physicsOverlay().contacts)
      if (c.candidate && (!picked || c.finger > picked->finger)) picked = &c;
    QVERIFY(picked);
    const QPoint click = view->projectToWidget(picked->surface_point).toPoint();
    QVERIFY(view->rect().contains(click));
    QSignalSpy picks(view, &PointCloudView::contactPicked);
    QTest::mouseClick(view->viewWindow(), Qt::LeftButton, Qt::NoModifier, click);
    QCOMPARE(picks.count(), 1);
    QCOMPARE(picks.front().front().toInt(), view->pickContact(click));
    QVERIFY(window.inspectorText().contains("picked in 3D"));
    // Timeline markers, and M jumps to the next one.
    auto* timeline = window.findChild<TimelineWidget*>();
    QVERIFY(timeline);
    QVERIFY(!timeline->markers().empty());
    QVERIFY(session.setCurrentFrame(0));
    QTest::keyClick(&window, Qt::Key_M);
    QCOMPARE(session.currentFrameIndex(), timeline->markers().front().frame);
    QTest::keyClick(&window, Qt::Key_End);
    QCOMPARE(session.currentFrameIndex(), 199);
    QTest::keyClick(&window, Qt::Key_Left, Qt::ShiftModifier);
    QCOMPARE(session.currentFrameIndex(), 189);
    QTest::keyClick(&window, Qt::Key_Home);
    QCOMPARE(session.currentFrameIndex(), 0);
    // Plots over time: five tips of normal force, one contact count; a click seeks.
    PlotsPanel* plots = window.plotsPanel();
    QCOMPARE(plots->graphCount(), 5);
    plots->setQuantity(PlotsPanel::Quantity::kContactCount);
    QCOMPARE(plots->graphCount(), 1);
    plots->setQuantity(PlotsPanel::Quantity::kPixelError);
    QCOMPARE(plots->graphCount(), 1);  // one mode loaded, against the ground truth
    window.findChild<QDockWidget*>("plots_dock")->show();
    QApplication::processEvents();
    QWidget* plot = plots->findChild<QWidget*>("plot");
    QVERIFY(plot);
    const QPoint at(plot->width() / 2, plot->height() / 2);
    const int expected = plots->frameAt(at.x());
    QVERIFY(expected > 0);
    QTest::mouseClick(plot, Qt::LeftButton, Qt::NoModifier, at);
    QCOMPARE(session.currentFrameIndex(), expected);
    QVERIFY(window.saveScreenshot(f.dir.filePath("physics.png")));
  }

  void changingMuResolvesTheFrameAndChangesTheCone() {
    PhysicsFixture& f = physics();
    Session session;
    MainWindow window(&session, false);
    const int frame = openPhysicsWindow(f, session, window);
    QVERIFY(session.setCurrentFrame(frame));
    QCOMPARE(window.cloudView()->physicsOverlay().friction_mu, 0.7);
    auto* mu = qobject_cast<QDoubleSpinBox*>(window.tuningPanel()->editor("optimizer.friction_mu"));
    QVERIFY(mu);
    QSignalSpy resolved(&session, &Session::tunedResultChanged);
    mu->setValue(0.3);
    QCOMPARE(resolved.count(), 1);
    QVERIFY(session.tunedFrame());
    QVERIFY(session.tunedGhost());  // the run's frame, shown as the ghost
    QCOMPARE(window.cloudView()->physicsOverlay().friction_mu, 0.3);  // the cones narrowed
    double change = 0;
    for (int t = 0; t < kFingerCount; ++t)
      change += (session.tunedFrame()->tips[t].optimized.force - session.tunedGhost()->tips[t].optimized.force).norm();
    QVERIFY2(change > 1e-4, "mu 0.3 left every force as it was");
    QVERIFY(!window.cloudView()->physicsOverlay().ghost_forces.empty());
    QVERIFY(window.inspectorText().contains("re-solved"));
    // A bad value is refused with a message, nothing changes.
    QVERIFY_EXCEPTION_THROWN(session.setParameter("slide.alpha", -1.0), InputError);
    QCOMPARE(session.options().slide.alpha, 0.3);
    // Saved and loaded parameter sets; reset to the paper's values.
    const QString saved = f.dir.filePath("params.json");
    session.saveParameters(saved);
    session.resetParameters();
    QCOMPARE(session.options().optimizer.friction_mu, 0.7);
    session.loadParameters(saved);
    QCOMPARE(session.options().optimizer.friction_mu, 0.3);
    window.tuningPanel()->refreshValues();
    QCOMPARE(mu->value(), 0.3);
  }

  void applyToTheSequenceRunsInTheBackground() {
    PhysicsFixture& f = physics();
    Session session;
    MainWindow window(&session, false);
    window.show();
    QVERIFY(window.openSequence(f.seq));
    QVERIFY(window.loadResults(f.results));
    session.setParameter("optimizer.friction_mu", 0.4);
    QSignalSpy progress(&session, &Session::applyProgress);
    QSignalSpy finished(&session, &Session::applyFinished);
    QVERIFY(session.startApplyToSequence());
    QVERIFY(!session.startApplyToSequence());  // one run at a time
    QVERIFY(session.isApplying());
    QVERIFY(finished.wait(120000));
    QCOMPARE(finished.front().front().toBool(), true);
    QVERIFY(progress.count() >= 1);
    QCOMPARE(session.loadedResults(0).friction_mu, 0.4);
    QCOMPARE(static_cast<int>(session.loadedResults(0).frames.size()), 200);
    auto withoutTimings = [](const std::vector<FrameResult>& frames) {
      nlohmann::json json = nlohmann::json::array();
      for (const FrameResult& frame : frames) {
        nlohmann::json json_frame = frameResultToJson(frame);
        json_frame.erase("timings_ms");
        json.push_back(json_frame);
      }
      return json;
    };
    const nlohmann::json whole = withoutTimings(session.loadedResults(0).frames);
    // Cancel: stops early and keeps the previous results; Resume continues the cancelled run and
    // gives the uninterrupted run's frames.
    QVERIFY(!session.canResumeApply());
    QVERIFY(session.startApplyToSequence());
    session.cancelApplyToSequence();
    QVERIFY(finished.wait(120000));
    QCOMPARE(finished.back().front().toBool(), false);
    QCOMPARE(static_cast<int>(session.loadedResults(0).frames.size()), 200);
    QVERIFY(session.canResumeApply());
    QVERIFY(session.pausedApplyFrames() < 200);
    session.setParameter("optimizer.friction_mu", 0.5);  // other parameters: no resume
    QVERIFY(!session.canResumeApply());
    QVERIFY(!session.resumeApplyToSequence());
    session.setParameter("optimizer.friction_mu", 0.4);
    QVERIFY(session.resumeApplyToSequence());
    QVERIFY(finished.wait(120000));
    QCOMPARE(finished.back().front().toBool(), true);
    QVERIFY(!session.canResumeApply());
    QVERIFY(withoutTimings(session.loadedResults(0).frames) == whole);
  }

  // Results of the depth tracker carry their fused object model: re-solving a frame uses it (same
  // parameters, same frame), and "apply to the sequence" runs the tracker again.
  void trackerResultsUseTheirFusedModel() {
    PhysicsFixture& f = physics();
    TrackerInputs inputs = loadTrackerInputs(f.seq.toStdString());
    PipelineOptions options;
    TrackerObjectModel tracked;
    const auto run = runTracker(inputs, options, RefinementMode::kFull, 0, {}, &tracked);
    const std::shared_ptr<const ObjectShape>& fused = tracked.fused;
    QVERIFY(fused && !fused->mesh().empty());
    saveTriangleMeshPly(fused->mesh(), f.dir.filePath("tracked.object.ply").toStdString());
    ParameterRegistry registry = makeParameterRegistry(options);
    const QString results = f.dir.filePath("tracked.json");
    writeResults(results.toStdString(), "movebox", "full", "tracker", registry.toJson(), run, "tracked.object.ply",
                 fused->distanceQuery());
    QCOMPARE(fused->distanceQuery().kind, DistanceQuery::kGrid);  // complete: queried through its grid
    Session session;
    MainWindow window(&session, false);
    window.show();
    QVERIFY(window.openSequence(f.seq));
    const ObjectShape* sequence_model = session.physicsObject();
    QVERIFY(window.loadResults(results));
    QVERIFY(session.physicsObject() && session.physicsObject() != sequence_model);
    QCOMPARE(QString::fromStdString(session.physicsObject()->name()), QString("tracked.object.ply"));
    const int frame = firstActiveFrame(session);
    QVERIFY2(frame >= 0, "the tracked run never held the box with two contacts");
    QVERIFY(session.setCurrentFrame(frame));
    session.resolveCurrentFrame();
    QVERIFY(session.tunedFrame());
    const FrameResult* original = session.fullResultFrame(0, frame);
    // The same forces and slide decisions, the same tips to well under a millimetre: the model is
    // the fused surface saved as a PLY (single-precision vertices), and the tip IK's weak pull
    // towards theta_kin leaves joints free along directions that barely move a tip, so theta itself
    // may differ by a hundredth of a radian.
    for (int t = 0; t < kFingerCount; ++t) {
      QVERIFY(std::abs(session.tunedFrame()->tips[t].optimized.normal_force_n - original->tips[t].optimized.normal_force_n) < 1e-4);
      QCOMPARE(session.tunedFrame()->tips[t].slide.branch, original->tips[t].slide.branch);
      QVERIFY((session.tunedFrame()->tips[t].final_tip - original->tips[t].final_tip).norm() < 5e-4);
    }
    QSignalSpy finished(&session, &Session::applyFinished);
    QVERIFY(session.startApplyToSequence());
    QVERIFY(finished.wait(180000));
    QCOMPARE(finished.front().front().toBool(), true);
    QCOMPARE(QString::fromStdString(session.loadedResults(0).kinematics), QString("tracker"));
    QVERIFY(session.physicsObject() != sequence_model);
  }

  // Capture with Stage I and the physics on the stream: every streamed frame becomes a result of
  // mode full (so the views, plots and inspector show it), tracked from the ground truth's first
  // frame; the placement by the user is checked for clicks without depth.
  void liveCaptureTracksTheStream() {
    PhysicsFixture& f = physics();
    Session session;
    MainWindow window(&session, false);
    window.show();
    QVERIFY(window.openSequence(f.seq));
    QVERIFY(session.hasTrackerStart());  // from the ground truth's first frame
    QVERIFY_EXCEPTION_THROWN(session.placeTrackerStart(Eigen::Vector2d(-50, -50), Eigen::Vector2d(-60, -60)), InputError);
    window.setTrackStream(true);
    window.startCapture();
    QTRY_VERIFY_WITH_TIMEOUT(session.streamedFrames() >= 40, 60000);
    window.stopCapture();
    QVERIFY(!session.isLiveTracking());
    QCOMPARE(session.runs().size(), size_t(1));
    const LoadedResults& live = session.loadedResults(0);
    QCOMPARE(QString::fromStdString(live.kinematics), QString("tracker (live)"));
    QVERIFY(live.frames.size() >= 40);
    QVERIFY(session.physicsObject() != nullptr);
    // The stream gives what `hoi run` gives on the same frames.
    TrackerInputs inputs = loadTrackerInputs(f.seq.toStdString());
    const auto batch = runTracker(inputs, PipelineOptions(), RefinementMode::kFull, 40);
    QCOMPARE(batch.size(), size_t(40));
    for (int i = 0; i < 40; ++i) {
      QCOMPARE(live.frames[i].index, batch[i].index);
      QVERIFY2((live.frames[i].theta - batch[i].theta).norm() < 1e-9, qPrintable(QString("frame %1").arg(i)));
    }
    QVERIFY(window.inspectorText().contains("full"));
    // A placement on the current frame: the hand's and the object's pixels have depth.
    const GroundTruthFrame* gt = session.groundTruthFrame(0);
    const Eigen::Vector2d hand_px = session.info().cameras.depth.project(gt->tips_m[2]);
    const Eigen::Vector2d object_px = session.info().cameras.depth.project(Eigen::Isometry3d(gt->object_pose).translation());
    session.placeTrackerStart(hand_px, object_px);
    QVERIFY(session.hasTrackerStart());
  }

  // A known object model for the live tracker: the model is complete from the first streamed frame
  // and the physics uses it; a missing file is refused with its name and the previous choice stays.
  void liveTrackingWithAKnownObjectModel() {
    PhysicsFixture& f = physics();
    Session session;
    MainWindow window(&session, false);
    window.show();
    QVERIFY(window.openSequence(f.seq));
    const std::string mesh = QDir(f.seq).filePath("object.ply").toStdString();
    session.setKnownObjectModel(mesh);
    QCOMPARE(QString::fromStdString(session.knownObjectModelPath()), QString::fromStdString(mesh));
    try {
      session.setKnownObjectModel(QDir(f.seq).filePath("missing.ply").toStdString());
      QFAIL("a missing model was accepted");
    } catch (const InputError& e) {
      QVERIFY2(QString(e.what()).contains("missing.ply"), e.what());
    }
    QCOMPARE(QString::fromStdString(session.knownObjectModelPath()), QString::fromStdString(mesh));
    window.setTrackStream(true);
    window.startCapture();
    QTRY_VERIFY_WITH_TIMEOUT(session.streamedFrames() >= 3, 60000);
    QVERIFY(session.isLiveTracking());
    QVERIFY(session.lastLiveEstimate() != nullptr);
    QVERIFY(session.lastLiveEstimate()->object_complete);  // no fusion to wait for
    window.stopCapture();
    QVERIFY(session.physicsObject() != nullptr);
    QCOMPARE(session.physicsObject()->mesh().vertices.size(),
             loadKnownObjectModel(mesh, 0.3 / 128)->mesh().vertices.size());
    // Saved, the capture's results carry the model beside them, and loaded again the re-solve
    // queries it as the capture did (exactly: the box's mesh is closed).
    QTemporaryDir out;
    const std::filesystem::path saved = QDir(out.path()).filePath("live.json").toStdString();
    session.saveResults(0, saved);
    QVERIFY(std::filesystem::exists(saved.parent_path() / "live.object.ply"));
    const LoadedResults reread = readLoadedResults(saved);
    QVERIFY(reread.object_model_distance.kind == DistanceQuery::kExact);
    QCOMPARE(reread.frames.size(), session.loadedResults(0).frames.size());
    QVERIFY(loadRunObjectModel(reread)->distanceIsExact());
    session.setKnownObjectModel("");
    QVERIFY(session.knownObjectModelPath().empty());
  }

  // The capture path on a folder source (no device here): stream every frame, record them, and the
  // recording is a valid sequence; a frame that fails mid-stream ends the capture with a message
  // and keeps what was recorded.
  void captureRecordsTheStreamAndKeepsItOnFailure() {
    QTemporaryDir dir;
    const QString seq = freshSequence(dir, "demo", 6);
    Session session;
    MainWindow window(&session, false);
    window.show();
    QVERIFY(window.openSequence(seq));
    const QString recorded = dir.filePath("recorded");
    window.startCapture(recorded);
    QVERIFY(window.isCapturing());
    QTRY_VERIFY_WITH_TIMEOUT(!window.isCapturing(), 10000);  // the stream ends after 6 frames
    QCOMPARE(session.streamedFrames(), 6);
    QVERIFY(session.streamFps() > 0);
    SequenceFolderSource again(recorded.toStdString());
    QCOMPARE(again.info().frame_count, 6);
    QCOMPARE(again.read(5).depth.at<uint16_t>(120, 160), SequenceFolderSource(seq.toStdString()).read(5).depth.at<uint16_t>(120, 160));

    QFile corrupt(seq + "/depth/000004.png");
    QVERIFY(corrupt.open(QIODevice::WriteOnly | QIODevice::Truncate));
    corrupt.write("unplugged");
    corrupt.close();
    QVERIFY(window.openSequence(seq));
    const QString partial = dir.filePath("partial");
    window.startCapture(partial);
    QTRY_VERIFY_WITH_TIMEOUT(!window.isCapturing(), 10000);
    QVERIFY(window.lastError().contains("000004.png"));
    QVERIFY(window.lastError().contains("4 frames were kept"));
    QCOMPARE(SequenceFolderSource(partial.toStdString()).info().frame_count, 4);
    // Recording into a folder that holds a sequence is refused.
    window.startCapture(recorded);
    QVERIFY(!window.isCapturing());
    QVERIFY(window.lastError().contains("recorded"));
  }

  // A live OpenNI2 device without hardware: the project's virtual device serves a folder. The
  // workbench captures and records from it; its unplug after 8 frames ends the capture with a
  // message, and the frames recorded so far are a readable sequence of the device's bytes.
  void captureFromTheVirtualOpenNIDeviceSurvivesItsUnplug() {
    QTemporaryDir dir;
    const QString seq = freshSequence(dir, "demo", 30);
    Session session;
    MainWindow window(&session, false);
    window.show();
    const std::string uri = virtualDeviceUri(seq.toStdString(), 1.0, 8);
    QVERIFY(window.openSequence(QString::fromStdString("device:" + uri)));
    const QString recorded = dir.filePath("from_device");
    window.startCapture(recorded);
    QVERIFY(window.isCapturing());
    QTRY_VERIFY_WITH_TIMEOUT(!window.isCapturing(), 15000);
    QVERIFY2(window.lastError().contains("unplugged"), qPrintable(window.lastError()));
    SequenceFolderSource kept(recorded.toStdString());
    QVERIFY(kept.info().frame_count >= 1);
    QVERIFY(kept.info().frame_count <= 8);
    QCOMPARE(kept.info().cameras.depth.cx, SequenceFolderSource(seq.toStdString()).info().cameras.depth.cx);
    // Each recorded frame is one of the eight the device served, byte for byte.
    SequenceFolderSource served(seq.toStdString());
    for (int k = 0; k < kept.info().frame_count; ++k) {
      const cv::Mat depth = kept.read(k).depth;
      bool found = false;
      for (int i = 0; i < 8 && !found; ++i) found = cv::norm(depth, served.read(i).depth, cv::NORM_INF) == 0.0;
      QVERIFY2(found, qPrintable(QString("recorded frame %1 is none of the device's").arg(k)));
    }
  }

  // The prefetch worker hands out what reading the frame here gives (the same depth, cloud and
  // images), keeps frames it prepared, and a frame it cannot read comes back once with the error
  // naming the file, which the session reports while the previous frame stays current.
  void prefetchedFramesEqualFramesReadHere() {
    QTemporaryDir dir;
    const QString seq = freshSequence(dir, "demo", 6);
    FramePrefetcher prefetcher(std::make_unique<SequenceFolderSource>(seq.toStdString()), DepthPreprocessOptions{}, 4);
    prefetcher.prefetch(1, 1, 3);
    QTRY_COMPARE_WITH_TIMEOUT(prefetcher.cachedCount(), size_t(3), 10000);
    const auto prepared = prefetcher.take(2);
    QVERIFY(prepared);
    QVERIFY(prepared->error.empty());
    QCOMPARE(prepared->index, 2);
    SequenceFolderSource here(seq.toStdString());
    DepthPreprocessor preprocessor;
    const PreparedFrame direct = prepareFrame(here, 2, preprocessor);
    QCOMPARE(cv::norm(prepared->frame.depth, direct.frame.depth, cv::NORM_INF), 0.0);
    QCOMPARE(prepared->cloud.size(), direct.cloud.size());
    QVERIFY(prepared->cloud.points[direct.cloud.size() / 2] == direct.cloud.points[direct.cloud.size() / 2]);
    QVERIFY(prepared->depth_image == direct.depth_image);
    QVERIFY(prepared->color_image == direct.color_image);
    QCOMPARE(prepared->color_image.format(), QImage::Format_RGB32);
    QVERIFY(!prefetcher.take(5));  // never asked for
    // The cache keeps the most recently used `capacity` frames.
    prefetcher.prefetch(3, 1, 3);
    QTRY_VERIFY_WITH_TIMEOUT(prefetcher.take(5) != nullptr, 10000);
    QVERIFY(prefetcher.cachedCount() <= 4);

    QFile corrupt(seq + "/color/000004.png");
    QVERIFY(corrupt.open(QIODevice::WriteOnly | QIODevice::Truncate));
    corrupt.write("not a png");
    corrupt.close();
    Session session;
    session.openSequence(seq);
    QVERIFY(session.prefetcher());
    QVERIFY(session.setCurrentFrame(3));  // asks for 4, 5, ... in the background
    QTRY_VERIFY_WITH_TIMEOUT(session.prefetcher()->cachedCount() >= 2, 10000);
    QSignalSpy errors(&session, &Session::errorOccurred);
    QVERIFY(!session.setCurrentFrame(4));
    QCOMPARE(errors.count(), 1);
    QVERIFY2(errors.front().front().toString().contains("000004.png"), qPrintable(errors.front().front().toString()));
    QCOMPARE(session.currentFrameIndex(), 3);
    QVERIFY(session.setCurrentFrame(5));
    QVERIFY(!session.setCurrentFrame(4));  // not kept: read again, failing again
    QCOMPARE(errors.count(), 2);
  }

  // While frames follow each other the 3D view draws a thinned cloud without anti-aliasing and the
  // full detail once they stop; screenshots always get the full detail.
  void scrubbingDrawsLessUntilTheFramesStop() {
    QTemporaryDir dir;
    const QString seq = freshSequence(dir, "demo", 6);
    Session session;
    MainWindow window(&session, false);
    window.resize(1280, 640);
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    QVERIFY(window.openSequence(seq));
    PointCloudView* view = window.cloudView();
    QTest::qWait(400);
    QVERIFY(!view->showsReducedDetail());
    const int still = view->displayedPointCount();
    QVERIFY(session.setCurrentFrame(1));
    QVERIFY(session.setCurrentFrame(2));
    QVERIFY(view->showsReducedDetail());
    const int scrubbing = view->displayedPointCount();
    QVERIFY2(scrubbing <= 10000 && scrubbing * 3 < still, qPrintable(QString("%1 vs %2").arg(scrubbing).arg(still)));
    QTRY_VERIFY_WITH_TIMEOUT(!view->showsReducedDetail(), 2000);
    QVERIFY(view->displayedPointCount() > 3 * scrubbing);
    QVERIFY(session.setCurrentFrame(3));  // the first step after a pause is drawn in full
    QVERIFY(!view->showsReducedDetail());
    QVERIFY(session.setCurrentFrame(4));
    QVERIFY(view->showsReducedDetail());
    const QImage shot = view->renderToImage();
    QVERIFY(!view->showsReducedDetail());
    QVERIFY(view->displayedPointCount() > 3 * scrubbing);
    QVERIFY(shot.width() > 100);
  }

  void layoutAndCameraPersistAndViewsCanBeSaved() {
    QTemporaryDir dir;
    qputenv("XDG_CONFIG_HOME", dir.path().toLocal8Bit());
    QSettings::setPath(QSettings::NativeFormat, QSettings::UserScope, dir.path());
    const QString seq = freshSequence(dir, "demo", 3);
    std::vector<double> camera;
    {
      Session session;
      MainWindow window(&session, false);
      window.resize(1200, 700);
      window.show();
      QVERIFY(QTest::qWaitForWindowExposed(&window));
      QVERIFY(window.openSequence(seq));
      window.cloudView()->focusOn(Eigen::Vector3d(0.01, 0.02, 0.5), 0.3, 40.0);
      camera = window.cloudView()->cameraState();
      window.saveLayout();
      for (const char* view : {"depth", "colour", "3d", "window"}) {
        const QString path = dir.filePath(QString(view) + ".png");
        QVERIFY(window.saveViewImage(view, path));
        QVERIFY2(QImage(path).width() > 100, view);
      }
      QVERIFY(!window.saveViewImage("sideways", dir.filePath("x.png")));
      QCOMPARE(window.exportFrameRange("colour", 0, 2, dir.filePath("frames")), 3);
      QVERIFY(QFile::exists(dir.filePath("frames/frame_000002.png")));
    }
    Session session;
    MainWindow window(&session, false);
    window.restoreLayout();
    window.show();
    QVERIFY(window.openSequence(seq));
    const std::vector<double> restored = window.cloudView()->cameraState();
    for (int k = 0; k < 6; ++k) QVERIFY(std::abs(restored[k] - camera[k]) < 1e-9);
  }
};

}  // namespace hoi

int main(int argc, char** argv) {
  QSurfaceFormat::setDefaultFormat(QVTKOpenGLNativeWidget::defaultFormat());
  QApplication app(argc, argv);
  hoi::WorkbenchTest test;
  return QTest::qExec(&test, argc, argv);
}

#include "workbench_test.moc"
