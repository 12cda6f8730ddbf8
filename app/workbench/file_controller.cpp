#include "workbench/file_controller.h"

#include <QApplication>
#include <QFileDialog>
#include <QMenu>

#include "base/json_io.h"
#include "eval/coco_keypoints.h"
#include "widgets/session.h"
#include "workbench/error_reporter.h"

namespace hoi {

FileController::FileController(Session* session, ErrorReporter* errors, QWidget* dialog_parent)
    : QObject(dialog_parent), session_(session), errors_(errors), dialog_parent_(dialog_parent) {}

void FileController::fillFileMenu(QMenu* file) {
  file->addAction(tr("&Open sequence folder..."), this, [this] {
    const QString dir = QFileDialog::getExistingDirectory(dialog_parent_, tr("Open sequence folder"));
    if (!dir.isEmpty()) openSequence(dir);
  }, QKeySequence::Open);
  file->addAction(tr("Open .&oni recording..."), this, [this] {
    const QString path = QFileDialog::getOpenFileName(dialog_parent_, tr("Open OpenNI2 recording"), QString(),
                                                      tr("OpenNI2 recordings (*.oni)"));
    if (!path.isEmpty()) openSequence(path);
  });
  file->addAction(tr("Open live &device"), this, [this] { openSequence("device"); });
  file->addAction(tr("Load &results..."), this, [this] {
    const QStringList paths = QFileDialog::getOpenFileNames(dialog_parent_, tr("Load results of hoi run"), QString(),
                                                            tr("Results (*.json)"));
    for (const QString& path : paths) loadResults(path);
  });
  file->addAction(tr("&Save results of the inspected mode..."), this, [this] {
    const int mode = session_->inspectedMode();
    if (mode < 0) {
      errors_->report(tr("Save results"), tr("No results are loaded."));
      return;
    }
    const QString path = QFileDialog::getSaveFileName(dialog_parent_, tr("Save results"), QString(), tr("Results (*.json)"));
    if (path.isEmpty()) return;
    errors_->attempt(tr("Cannot save results"), [&] { session_->saveResults(static_cast<size_t>(mode), path.toStdString()); });
  });
  file->addSeparator();
  file->addAction(tr("&Quit"), qApp, &QApplication::quit, QKeySequence::Quit);
}

void FileController::fillLabelFileActions(QMenu* labels) {
  labels->addAction(tr("&Open labels..."), this, [this] {
    const QString path =
        QFileDialog::getOpenFileName(dialog_parent_, tr("Open fingertip labels"), QString(), tr("Labels (*.json)"));
    if (!path.isEmpty()) openLabels(path);
  });
  labels->addAction(tr("Save labels &as..."), this, [this] {
    const QString path = QFileDialog::getSaveFileName(dialog_parent_, tr("Save fingertip labels"), session_->labelsPath(),
                                                      tr("Labels (*.json)"));
    if (path.isEmpty()) return;
    errors_->attempt(tr("Cannot save labels"), [&] { session_->saveLabelsAs(path); });
  });
  labels->addAction(tr("Export as &COCO keypoints..."), this, [this] {
    const QString path =
        QFileDialog::getSaveFileName(dialog_parent_, tr("Export COCO keypoints"), QString(), tr("COCO (*.json)"));
    if (path.isEmpty()) return;
    errors_->attempt(tr("Cannot export labels"), [&] {
      writeJsonFileAtomically(path.toStdString(), labelsToCoco(session_->labels().labels(), session_->info().color_extension));
    });
  });
}

bool FileController::openSequence(const QString& spec) {
  return errors_->attempt(tr("Cannot open sequence"), [&] { session_->openSequence(spec); });
}

bool FileController::loadResults(const QString& path) {
  if (!errors_->attempt(tr("Cannot load results"), [&] { session_->loadResults(path); })) return false;
  emit resultsLoaded();
  return true;
}

bool FileController::openLabels(const QString& path) {
  return errors_->attempt(tr("Cannot open labels"), [&] { session_->openLabels(path); });
}

}  // namespace hoi
