#include "widgets/plots_panel.h"

#include <qcustomplot.h>

#include <QComboBox>
#include <QVBoxLayout>
#include <map>

#include "eval/metrics.h"
#include "widgets/finger_palette.h"
#include "widgets/session.h"

namespace hoi {

PlotsPanel::PlotsPanel(Session* session, QWidget* parent) : QWidget(parent), session_(session) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(2, 2, 2, 2);
  quantity_ = new QComboBox(this);
  quantity_->setObjectName("plot_quantity");
  quantity_->addItems({tr("normal force per tip (N)"), tr("tip-surface distance after IK (mm)"), tr("contact count"),
                       tr("energy terms (Eqs. 6-11)"), tr("pixel error (labels, else ground truth)")});
  layout->addWidget(quantity_);
  plot_ = new QCustomPlot(this);
  plot_->setObjectName("plot");
  plot_->setMinimumHeight(150);
  plot_->legend->setVisible(true);
  plot_->legend->setFont(QFont(font().family(), 7));
  plot_->xAxis->setLabel(tr("frame"));
  // The cursor on a layer of its own with its own paint buffer: moving it to the next frame redraws
  // that layer, not the graphs.
  plot_->addLayer("cursor", plot_->layer("main"), QCustomPlot::limAbove);
  plot_->layer("cursor")->setMode(QCPLayer::lmBuffered);
  cursor_ = new QCPItemStraightLine(plot_);
  cursor_->setLayer("cursor");
  cursor_->setPen(QPen(QColor(200, 40, 40), 1.5));
  layout->addWidget(plot_, 1);
  connect(quantity_, qOverload<int>(&QComboBox::currentIndexChanged), this, [this] { refresh(); });
  connect(plot_, &QCustomPlot::mousePress, this, [this](QMouseEvent* event) { emit frameRequested(frameAt(event->pos().x())); });
  connect(session_, &Session::resultsChanged, this, &PlotsPanel::refresh);
  connect(session_, &Session::labelsChanged, this, [this] {
    if (quantity_->currentIndex() == static_cast<int>(Quantity::kPixelError)) refresh();
  });
  connect(session_, &Session::currentFrameChanged, this, &PlotsPanel::setCursorFrame);
}

void PlotsPanel::setQuantity(Quantity quantity) { quantity_->setCurrentIndex(static_cast<int>(quantity)); }

int PlotsPanel::graphCount() const { return plot_->graphCount(); }

int PlotsPanel::frameAt(int widget_x) const {
  const int frame = static_cast<int>(std::lround(plot_->xAxis->pixelToCoord(widget_x)));
  return std::clamp(frame, 0, std::max(0, session_->frameCount() - 1));
}

void PlotsPanel::setCursorFrame(int frame) {
  cursor_->point1->setCoords(frame, 0);
  cursor_->point2->setCoords(frame, 1);
  cursor_->layer()->replot();
}

void PlotsPanel::refresh() {
  plot_->clearGraphs();
  const int mode = session_->inspectedMode();
  const auto quantity = static_cast<Quantity>(quantity_->currentIndex());
  const auto add = [this](const QString& name, const QColor& colour) {
    QCPGraph* g = plot_->addGraph();
    g->setName(name);
    g->setPen(QPen(colour, 1.2));
    return g;
  };
  if (mode >= 0) {
    const auto& frames = session_->loadedResults(static_cast<size_t>(mode)).frames;
    if (quantity == Quantity::kNormalForce || quantity == Quantity::kDistance) {
      for (int t = 0; t < kFingerCount; ++t) {
        QCPGraph* g = add(QString::fromStdString(fingerNames()[t]), fingerColour(t));
        for (const FrameResult& r : frames)
          g->addData(r.index, quantity == Quantity::kNormalForce ? r.tips[t].optimized.normal_force_n
                                                                 : 1000.0 * r.tips[t].final_distance_m);
      }
      plot_->yAxis->setLabel(quantity == Quantity::kNormalForce ? tr("F_N (N)") : tr("distance (mm)"));
    } else if (quantity == Quantity::kContactCount) {
      QCPGraph* g = add(tr("tips in contact"), QColor(40, 120, 200));
      g->setLineStyle(QCPGraph::lsStepLeft);
      for (const FrameResult& r : frames) g->addData(r.index, r.contactCount());
      plot_->yAxis->setLabel(tr("contacts"));
    } else if (quantity == Quantity::kEnergies) {
      const char* names[5] = {"E_f", "E_m", "E_reg", "E_tac", "E_smo"};
      const QColor colours[5] = {QColor(31, 119, 180), QColor(255, 127, 14), QColor(44, 160, 44), QColor(214, 39, 40),
                                 QColor(148, 103, 189)};
      for (int k = 0; k < 5; ++k) {
        QCPGraph* g = add(names[k], colours[k]);
        for (const FrameResult& r : frames) {
          const ContactEnergies& e = r.energies;
          const double v[5] = {e.force, e.torque, e.regularization, e.tactile, e.smooth};
          g->addData(r.index, v[k]);
        }
      }
      plot_->yAxis->setLabel(tr("weighted energy"));
    } else {
      // Against the labels when some exist, else the ground truth: the numbers of the evaluation panel.
      TipReference reference;
      if (!session_->labels().labels().frames.empty())
        reference = referenceFromLabels(session_->labels().labels(), "labels", session_->groundTruth());
      else if (session_->groundTruth())
        reference = referenceFromGroundTruth(*session_->groundTruth());
      for (size_t k = 0; k < session_->runs().size() && !reference.frames.empty(); ++k) {
        try {
          const ModeMetrics m = evaluateResults(session_->runs()[k].summary, reference, session_->options().eval.contact_eps_m);
          QCPGraph* g = add(QString::fromStdString(m.mode), QColor(60 + 80 * int(k % 3), 100, 220 - 60 * int(k % 3)));
          for (size_t i = 0; i < m.frame_indices.size(); ++i) g->addData(m.frame_indices[i], m.per_frame_px_error[i]);
        } catch (const InputError&) {
        }
      }
      plot_->yAxis->setLabel(tr("mean tip error (px)"));
    }
  }
  plot_->rescaleAxes();
  if (session_->frameCount() > 0) plot_->xAxis->setRange(0, session_->frameCount() - 1);
  setCursorFrame(session_->currentFrameIndex());
  plot_->replot();
}

}  // namespace hoi
