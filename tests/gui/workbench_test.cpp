// Drives the workbench window as a user does: open, step with the keys, play, screenshot.
#include <QSet>
#include <QSignalSpy>
#include <QSurfaceFormat>
#include <QTemporaryDir>
#include <QVTKOpenGLNativeWidget.h>
#include <QtTest>

#include "synth/scenario_writer.h"
#include "widgets/image_view.h"
#include "widgets/session.h"
#include "workbench/main_window.h"

namespace hoi {

class WorkbenchTest : public QObject {
  Q_OBJECT

 private:
  QTemporaryDir dir_;
  QString demo_;

  // Number of distinct colours in a region: a blank or single-colour view has very few.
  static int distinctColours(const QImage& image, const QRect& region) {
    QSet<QRgb> colours;
    for (int y = region.top(); y <= region.bottom(); y += 2)
      for (int x = region.left(); x <= region.right(); x += 2) colours.insert(image.pixel(x, y));
    return colours.size();
  }

 private slots:
  void initTestCase() {
    QVERIFY(dir_.isValid());
    demo_ = dir_.filePath("demo");
    SynthesisOptions options;
    options.frame_count = 6;
    QCOMPARE(synthesizeScenario(options, demo_.toStdString()), 6);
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
};

}  // namespace hoi

int main(int argc, char** argv) {
  QSurfaceFormat::setDefaultFormat(QVTKOpenGLNativeWidget::defaultFormat());
  QApplication app(argc, argv);
  hoi::WorkbenchTest test;
  return QTest::qExec(&test, argc, argv);
}

#include "workbench_test.moc"
