#pragma once
// Labelling from the menus: the Labels menu (labelling mode, undo and redo, the LabelingController's
// edits, the label files of FileController) and the fingertip toolbar. Labelling mode gives the
// colour view the room and enables the toolbar; it needs a sequence with colour images.
#include <QObject>
#include <QString>
#include <vector>

class QAction;
class QMainWindow;
class QSplitter;
class QToolBar;

namespace hoi {

class ErrorReporter;
class FileController;
class ImageView;
class LabelingController;
class Session;

class LabelMenuController : public QObject {
  Q_OBJECT
 public:
  struct Views {
    QMainWindow* window;  // gets the menu and the toolbar
    ImageView* depth;     // hidden while labelling
    ImageView* colour;
    QSplitter* splitter;  // holds depth, colour and 3D
  };
  LabelMenuController(Session* session, LabelingController* labeling, FileController* files, ErrorReporter* errors,
                      Views views);
  // Turns labelling mode on (refused, with a message, without colour images) or off.
  void setLabelingMode(bool on);

 signals:
  void message(const QString& text, int ms);
  void zoomOnHandRequested();  // Labels > Zoom on the hand
  void markersChanged();       // the 2D markers are to be drawn again

 private:
  void buildMenu();
  void buildToolbar();

  Session* session_;
  LabelingController* labeling_;
  FileController* files_;
  ErrorReporter* errors_;
  Views views_;
  QAction* mode_action_ = nullptr;
  QToolBar* toolbar_ = nullptr;
  std::vector<QAction*> tip_actions_;
};

}  // namespace hoi
