#pragma once
// The evaluation panel: the paper's Table 1 (pixel error per mode), Table 2 (implausible ratio) and
// the PCK curve (Fig. 5) for the Session's results, against its labels or its ground truth, and where
// the pixel error lies (before the hold, held, after it; touching or free, seen or hidden), and, with a
// ground truth, the physical accuracy (object pose error, residuals, penetration, slide of loaded
// contacts). Updated whenever labels or results change; the numbers come from core/eval, as in
// `hoi eval`.
#include <QWidget>
#include <vector>

#include "eval/metrics.h"
#include "eval/physical_metrics.h"

class QComboBox;
class QLabel;
class QTableWidget;
class QTabWidget;

namespace hoi {

class Session;

class EvaluationPanel : public QWidget {
  Q_OBJECT
 public:
  explicit EvaluationPanel(Session* session, QWidget* parent = nullptr);

  void refresh();
  const std::vector<ModeMetrics>& metrics() const { return metrics_; }
  // One per loaded result, then the ground truth's own; empty without a ground truth.
  const std::vector<PhysicalMetrics>& physicalMetrics() const { return physical_metrics_; }
  QString referenceName() const { return reference_name_; }
  QString statusText() const;
  // Writes pck.{png,svg,csv} and per_frame_error.{png,svg,csv}; throws InputError.
  void exportPlots(const QString& folder) const;

 signals:
  void errorOccurred(const QString& message);

 private:
  void showBreakdown();  // the "where the error lies" table of metrics_
  // physical_metrics_ from the results and the ground truth (the labels do not enter), and its table.
  void refreshPhysical();
  void showPhysical();   // the "physical accuracy" table of physical_metrics_

  Session* session_;
  QComboBox* reference_ = nullptr;
  QTableWidget* table_ = nullptr;
  QLabel* chart_ = nullptr;            // PCK (Fig. 5)
  QLabel* per_frame_chart_ = nullptr;  // pixel error per frame
  QTableWidget* breakdown_ = nullptr;  // where the error lies: a row per bucket, a column per mode
  QTableWidget* physical_ = nullptr;   // physical accuracy: a row per mode and the ground truth
  QLabel* status_ = nullptr;
  std::vector<ModeMetrics> metrics_;
  std::vector<PhysicalMetrics> physical_metrics_;
  QString reference_name_;
};

}  // namespace hoi
