#include "workbench/label_menu_controller.h"

#include <QAction>
#include <QActionGroup>
#include <QMainWindow>
#include <QMenuBar>
#include <QSplitter>
#include <QToolBar>

#include "hand/hand_model.h"
#include "widgets/image_view.h"
#include "widgets/labeling_controller.h"
#include "widgets/session.h"
#include "workbench/error_reporter.h"
#include "workbench/file_controller.h"

namespace hoi {

LabelMenuController::LabelMenuController(Session* session, LabelingController* labeling, FileController* files,
                                         ErrorReporter* errors, Views views)
    : QObject(views.window), session_(session), labeling_(labeling), files_(files), errors_(errors), views_(views) {
  buildMenu();
  buildToolbar();
  connect(labeling_, &LabelingController::selectedTipChanged, this, [this](int tip) {
    for (int t = 0; t < static_cast<int>(tip_actions_.size()); ++t) tip_actions_[t]->setChecked(t == tip);
    emit markersChanged();
  });
}

void LabelMenuController::buildMenu() {
  QMenu* labels = views_.window->menuBar()->addMenu(tr("&Labels"));
  mode_action_ = labels->addAction(tr("&Labelling mode"), this, [this](bool on) { setLabelingMode(on); });
  mode_action_->setCheckable(true);
  mode_action_->setShortcut(QKeySequence(Qt::CTRL + Qt::Key_L));
  labels->addAction(tr("&Undo"), this, [this] { labeling_->undo(); }, QKeySequence::Undo);
  labels->addAction(tr("&Redo"), this, [this] { labeling_->redo(); }, QKeySequence(Qt::CTRL + Qt::SHIFT + Qt::Key_Z));
  labels->addSeparator();
  // Single keys work in labelling mode (the text after a tab is only shown as the hint).
  labels->addAction(tr("Copy previous frame\tC"), this, [this] { labeling_->copyPreviousFrame(); });
  labels->addAction(tr("Interpolate between keyframes\tI"), this, [this] { labeling_->interpolateHere(); });
  labels->addAction(tr("Toggle occluded\tO"), this, [this] { labeling_->toggleOccluded(); });
  labels->addAction(tr("Delete fingertip\tDel"), this, [this] { labeling_->removeSelected(); });
  labels->addAction(tr("Next unlabelled frame\tU"), this, [this] { labeling_->goToNextUnlabelledFrame(); });
  labels->addAction(tr("Zoom on the hand\tF"), this, [this] { emit zoomOnHandRequested(); });
  labels->addSeparator();
  files_->fillLabelFileActions(labels);
}

void LabelMenuController::buildToolbar() {
  toolbar_ = views_.window->addToolBar(tr("Fingertip"));
  toolbar_->setObjectName("fingertip_toolbar");
  auto* group = new QActionGroup(this);
  for (int t = 0; t < kFingerCount; ++t) {
    QAction* action = toolbar_->addAction(QString("%1 %2").arg(t + 1).arg(QString::fromStdString(fingerNames()[t])));
    action->setCheckable(true);
    action->setChecked(t == 0);
    group->addAction(action);
    connect(action, &QAction::triggered, this, [this, t] { labeling_->selectTip(t); });
    tip_actions_.push_back(action);
  }
  toolbar_->setEnabled(false);
}

void LabelMenuController::setLabelingMode(bool on) {
  if (on && !session_->canLabel()) {
    errors_->report(tr("Labelling"), tr("Labels are placed on colour images: open a sequence with a colour stream first."));
    on = false;
  }
  labeling_->setActive(on);
  mode_action_->setChecked(on);
  views_.depth->setVisible(!on);  // the colour image gets the room while labelling
  views_.splitter->setSizes(on ? QList<int>{0, 760, 520} : QList<int>{400, 400, 480});
  toolbar_->setEnabled(on);
  if (on) {
    views_.colour->setFocus();
    emit message(tr("Labelling: click places %1; drag moves, arrows nudge, 1-5 select, O occluded, "
                    "Del delete, C copy, I interpolate, A/D frames, U next unlabelled, F zoom on the hand, "
                    "wheel zoom, right-drag pan")
                     .arg(QString::fromStdString(fingerNames()[labeling_->selectedTip()])),
                 0);
  }
  emit markersChanged();
}

}  // namespace hoi
