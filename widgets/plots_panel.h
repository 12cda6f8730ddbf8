#pragma once
// Plots over time of the inspected mode's results (QCustomPlot): normal force per tip, tip-surface
// distance per tip, contact count, the energy terms, and the pixel error against the labels (or the
// ground truth). A cursor line follows the current frame; a click seeks.
#include <QWidget>

class QComboBox;
class QCustomPlot;
class QCPItemStraightLine;

namespace hoi {

class Session;

class PlotsPanel : public QWidget {
  Q_OBJECT
 public:
  enum class Quantity { kNormalForce = 0, kDistance, kContactCount, kEnergies, kPixelError };
  explicit PlotsPanel(Session* session, QWidget* parent = nullptr);
  void setQuantity(Quantity quantity);
  void refresh();
  void setCursorFrame(int frame);
  int graphCount() const;
  // Frame at widget x (for click-to-seek), clamped to the sequence.
  int frameAt(int widget_x) const;

 signals:
  void frameRequested(int frame);

 private:
  Session* session_;
  QComboBox* quantity_ = nullptr;
  QCustomPlot* plot_ = nullptr;
  QCPItemStraightLine* cursor_ = nullptr;
};

}  // namespace hoi
