#pragma once
// Files in and out of the workbench: the File menu (a sequence folder, an .oni recording, the live
// device, results of `hoi run` in and out) and the label files of the Labels menu (open, save as,
// export as COCO). Failures are reported (ErrorReporter) and change nothing.
#include <QObject>
#include <QString>

class QMenu;
class QWidget;

namespace hoi {

class ErrorReporter;
class Session;

class FileController : public QObject {
  Q_OBJECT
 public:
  FileController(Session* session, ErrorReporter* errors, QWidget* dialog_parent);
  void fillFileMenu(QMenu* file);
  void fillLabelFileActions(QMenu* labels);
  // Each returns false (and reports why) on failure.
  bool openSequence(const QString& spec);
  bool loadResults(const QString& path);
  bool openLabels(const QString& path);

 signals:
  void resultsLoaded();

 private:
  Session* session_;
  ErrorReporter* errors_;
  QWidget* dialog_parent_;
};

}  // namespace hoi
