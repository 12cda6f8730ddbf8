#pragma once
// The labelling mode of the colour view (annotations/README.md): turns clicks, drags and keys into
// edits of the Session's labels. Click places the selected fingertip and selects the next one; drag
// moves a point; arrows nudge it (Shift: 10 px); 1-5 or Tab select; O toggles occluded; Delete
// removes; C copies the previous frame; I interpolates between keyframes; A/D or PageUp/PageDown go
// to the previous/next frame; U to the next frame with fewer than five labels; F zooms on the hand. Undo and redo are the
// window's Ctrl+Z / Ctrl+Shift+Z, through the same stack.
#include <QObject>
#include <vector>

#include "widgets/image_view.h"

class QKeyEvent;

namespace hoi {

class Session;

class LabelingController : public QObject {
  Q_OBJECT
 public:
  LabelingController(Session* session, ImageView* color_view, QObject* parent = nullptr);

  void setActive(bool active);
  bool isActive() const { return active_; }
  int selectedTip() const { return selected_tip_; }
  void selectTip(int tip);
  // Handles a key press of labelling mode; false when the key is not one of its keys.
  bool handleKey(const QKeyEvent& key);

  // Markers of the labels of frame `index`: finger colour, name beside the point, hollow when
  // occluded, dashed when interpolated, dotted when copied, a ring around the selected tip.
  std::vector<ImageView::Marker> markers(int index) const;

  bool undo();
  bool redo();
  void copyPreviousFrame();
  void interpolateHere();
  void toggleOccluded();
  void removeSelected();
  void goToNextUnlabelledFrame();

 signals:
  void selectedTipChanged(int tip);
  void frameRequested(int index);
  void message(const QString& text);

 private:
  void placeAt(const QPointF& pixel);
  void moveTip(int tip, const QPointF& pixel);
  int frame() const;

  Session* session_;
  ImageView* view_;
  bool active_ = false;
  int selected_tip_ = 0;
};

}  // namespace hoi
