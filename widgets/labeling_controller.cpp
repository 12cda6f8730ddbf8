#include "widgets/labeling_controller.h"

#include <QKeyEvent>

#include "widgets/finger_palette.h"
#include "widgets/session.h"

namespace hoi {

LabelingController::LabelingController(Session* session, ImageView* color_view, QObject* parent)
    : QObject(parent), session_(session), view_(color_view) {
  connect(view_, &ImageView::pixelClicked, this, [this](const QPointF& pixel) {
    if (active_) placeAt(pixel);
  });
  connect(view_, &ImageView::markerMoved, this, [this](int id, const QPointF& pixel) {
    if (active_) moveTip(id, pixel);
  });
}

void LabelingController::setActive(bool active) {
  active_ = active && session_->canLabel();
  view_->setEditable(active_);
  emit selectedTipChanged(selected_tip_);
}

void LabelingController::selectTip(int tip) {
  selected_tip_ = ((tip % kFingerCount) + kFingerCount) % kFingerCount;
  emit selectedTipChanged(selected_tip_);
}

int LabelingController::frame() const { return session_->currentFrameIndex(); }

void LabelingController::placeAt(const QPointF& pixel) {
  const int tip = selected_tip_;
  if (session_->editLabels([&](LabelEditor& e) { e.place(frame(), tip, pixel.x(), pixel.y()); }))
    selectTip(tip + 1);
}

void LabelingController::moveTip(int tip, const QPointF& pixel) {
  selectTip(tip);
  session_->editLabels([&](LabelEditor& e) { e.place(frame(), tip, pixel.x(), pixel.y()); });
}

bool LabelingController::undo() {
  bool done = false;
  session_->editLabels([&](LabelEditor& e) { done = e.undo(); });
  return done;
}

bool LabelingController::redo() {
  bool done = false;
  session_->editLabels([&](LabelEditor& e) { done = e.redo(); });
  return done;
}

void LabelingController::copyPreviousFrame() {
  bool copied = false;
  session_->editLabels([&](LabelEditor& e) { copied = e.copyFrame(frame() - 1, frame()); });
  if (!copied) emit message(tr("frame %1 has no labels to copy").arg(frame() - 1));
}

void LabelingController::interpolateHere() {
  int written = 0;
  session_->editLabels([&](LabelEditor& e) { written = e.interpolateAround(frame()); });
  emit message(written > 0 ? tr("interpolated %1 fingertips").arg(written)
                           : tr("interpolation needs hand-placed keyframes before and after frame %1").arg(frame()));
}

void LabelingController::toggleOccluded() {
  session_->editLabels([&](LabelEditor& e) { e.toggleOccluded(frame(), selected_tip_); });
}

void LabelingController::removeSelected() {
  session_->editLabels([&](LabelEditor& e) { e.remove(frame(), selected_tip_); });
}

void LabelingController::goToNextUnlabelledFrame() {
  const int next = session_->labels().nextUnlabelledFrame(frame(), session_->frameCount());
  if (next < 0)
    emit message(tr("every frame has five labelled fingertips"));
  else
    emit frameRequested(next);
}

bool LabelingController::handleKey(const QKeyEvent& key) {
  if (!active_) return false;
  const double step = key.modifiers() & Qt::ShiftModifier ? 10.0 : 1.0;
  const auto nudge = [&](double dx, double dy) {
    session_->editLabels([&](LabelEditor& e) { e.nudge(frame(), selected_tip_, dx, dy); });
  };
  switch (key.key()) {
    case Qt::Key_Left: nudge(-step, 0); return true;
    case Qt::Key_Right: nudge(step, 0); return true;
    case Qt::Key_Up: nudge(0, -step); return true;
    case Qt::Key_Down: nudge(0, step); return true;
    case Qt::Key_1: case Qt::Key_2: case Qt::Key_3: case Qt::Key_4: case Qt::Key_5:
      selectTip(key.key() - Qt::Key_1);
      return true;
    case Qt::Key_Tab: selectTip(selected_tip_ + 1); return true;
    case Qt::Key_Backtab: selectTip(selected_tip_ - 1); return true;
    case Qt::Key_O: toggleOccluded(); return true;
    case Qt::Key_Delete: case Qt::Key_Backspace: removeSelected(); return true;
    case Qt::Key_C: copyPreviousFrame(); return true;
    case Qt::Key_I: interpolateHere(); return true;
    case Qt::Key_U: goToNextUnlabelledFrame(); return true;
    case Qt::Key_F: view_->zoomToMarkers(); return true;  // F: zoom on the labels (else all markers)
    case Qt::Key_D: case Qt::Key_PageDown: emit frameRequested(frame() + 1); return true;
    case Qt::Key_A: case Qt::Key_PageUp: emit frameRequested(frame() - 1); return true;
    default: return false;
  }
}

std::vector<ImageView::Marker> LabelingController::markers(int index) const {
  std::vector<ImageView::Marker> markers;
  const FrameLabels* tips = session_->labels().labels().frame(index);
  for (int t = 0; t < kFingerCount; ++t) {
    const bool selected = active_ && t == selected_tip_;
    if (!tips || !(*tips)[t].labelled()) continue;
    const FingertipLabel& l = (*tips)[t];
    ImageView::Marker m;
    m.pixel = QPointF(l.x, l.y);
    m.colour = fingerColour(t);
    m.label = QString::fromStdString(fingerNames()[t]);
    if (l.visibility == kLabelledOccluded) m.label += tr(" (occluded)");
    m.hollow = l.visibility == kLabelledOccluded;
    m.outline = l.placement == LabelPlacement::kInterpolated ? Qt::DashLine
                : l.placement == LabelPlacement::kCopied     ? Qt::DotLine
                                                             : Qt::SolidLine;
    m.id = active_ ? t : -1;
    m.selected = selected;
    m.radius = 5.0;
    markers.push_back(m);
  }
  return markers;
}

}  // namespace hoi
