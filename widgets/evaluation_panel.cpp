#include "widgets/evaluation_panel.h"

#include <QComboBox>
#include <QFileDialog>
#include <QHeaderView>
#include <QLabel>
#include <QPushButton>
#include <QTabWidget>
#include <QTableWidget>
#include <QVBoxLayout>

#include "eval/metric_plots.h"
#include "widgets/image_conversion.h"
#include "widgets/session.h"

namespace hoi {
namespace {

// A read-only table with a row per quantity and a column per mode, sized to its contents.
QTableWidget* makeModeTable(const char* object_name, QWidget* parent) {
  auto* table = new QTableWidget(0, 0, parent);
  table->setObjectName(object_name);
  table->setEditTriggers(QAbstractItemView::NoEditTriggers);
  table->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  table->verticalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  return table;
}

}  // namespace

EvaluationPanel::EvaluationPanel(Session* session, QWidget* parent) : QWidget(parent), session_(session) {
  auto* layout = new QVBoxLayout(this);
  reference_ = new QComboBox(this);
  reference_->setObjectName("evaluation_reference");
  reference_->addItem(tr("against labels"));
  reference_->addItem(tr("against ground truth"));
  layout->addWidget(reference_);
  table_ = new QTableWidget(0, 5, this);
  table_->setObjectName("evaluation_table");
  table_->setHorizontalHeaderLabels({tr("mode"), tr("px error"), tr("tip mm"), tr("PCK AUC"), tr("implausible")});
  table_->verticalHeader()->setVisible(false);
  table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  // The figures share the width; the mode column takes only what its names need.
  table_->horizontalHeader()->setSectionResizeMode(QHeaderView::Stretch);
  table_->horizontalHeader()->setSectionResizeMode(0, QHeaderView::ResizeToContents);
  table_->horizontalHeader()->setMinimumSectionSize(40);
  table_->setMaximumHeight(140);
  layout->addWidget(table_);
  auto* charts = new QTabWidget(this);
  chart_ = new QLabel(charts);
  chart_->setObjectName("evaluation_chart");
  per_frame_chart_ = new QLabel(charts);
  per_frame_chart_->setObjectName("evaluation_per_frame_chart");
  for (QLabel* label : {chart_, per_frame_chart_}) {
    label->setMinimumSize(320, 200);
    label->setAlignment(Qt::AlignCenter);
  }
  breakdown_ = makeModeTable("evaluation_breakdown", charts);
  breakdown_->setToolTip(tr("Share of the mean pixel error (the bucket's own mean, px). The physics runs only "
                            "while the object is held."));
  physical_ = makeModeTable("evaluation_physical", charts);
  physical_->setToolTip(tr("Against the ground truth. Object: mean error of W. Residual: median force and torque the "
                           "contacts leave unexplained, over the physics frames. Penetration: the deepest hand sphere "
                           "inside the true object, mean over frames (max). Loaded slide: mm a frame a tip moves over "
                           "the object while the ground truth loads it."));
  charts->addTab(chart_, tr("PCK"));
  charts->addTab(per_frame_chart_, tr("error per frame"));
  charts->addTab(breakdown_, tr("where the error lies"));
  charts->addTab(physical_, tr("physical accuracy"));
  layout->addWidget(charts, 1);
  status_ = new QLabel(this);
  status_->setWordWrap(true);
  layout->addWidget(status_);
  auto* export_button = new QPushButton(tr("Export plots (PNG, SVG, CSV)..."), this);
  layout->addWidget(export_button);
  connect(export_button, &QPushButton::clicked, this, [this] {
    const QString folder = QFileDialog::getExistingDirectory(this, tr("Folder for the plots"));
    if (folder.isEmpty()) return;
    try {
      exportPlots(folder);
    } catch (const InputError& e) {
      emit errorOccurred(QString::fromStdString(e.what()));
    }
  });
  connect(reference_, qOverload<int>(&QComboBox::currentIndexChanged), this, [this] { refresh(); });
  connect(session_, &Session::labelsChanged, this, &EvaluationPanel::refresh);
  connect(session_, &Session::resultsChanged, this, &EvaluationPanel::refresh);
  connect(session_, &Session::sequenceOpened, this, &EvaluationPanel::refresh);
  // The physical accuracy depends on the results and the ground truth only, not on the labels.
  connect(session_, &Session::resultsChanged, this, &EvaluationPanel::refreshPhysical);
  connect(session_, &Session::sequenceOpened, this, &EvaluationPanel::refreshPhysical);
}

void EvaluationPanel::refresh() {
  metrics_.clear();
  table_->setRowCount(0);
  chart_->clear();
  per_frame_chart_->clear();
  breakdown_->clear();
  breakdown_->setRowCount(0);
  breakdown_->setColumnCount(0);
  const bool have_labels = !session_->labels().labels().frames.empty();
  const bool use_labels = reference_->currentIndex() == 0;
  if (session_->runs().empty()) {
    status_->setText(tr("Load results (File > Load results) to evaluate them."));
    return;
  }
  TipReference reference;
  QString note;
  const GroundTruth* truth = session_->groundTruth();
  if (use_labels && have_labels) {
    reference = referenceFromLabels(session_->labels().labels(), "labels", truth);
  } else if (!use_labels && truth) {
    reference = referenceFromGroundTruth(*truth);
  } else if (use_labels && truth) {
    reference = referenceFromGroundTruth(*truth);
    note = tr(" (no labelled frame yet: the ground truth stands in)");
  } else {
    status_->setText(use_labels ? tr("No labelled frame yet: label fingertips in the colour view (Labels > Labelling mode).")
                                : tr("This sequence has no ground truth."));
    return;
  }
  reference_name_ = QString::fromStdString(reference.name);
  QStringList problems;
  for (const LoadedRun& run : session_->runs()) {
    const ResultSummary& results = run.summary;
    try {
      metrics_.push_back(evaluateResults(results, reference, session_->options().eval.contact_eps_m));
    } catch (const InputError& e) {
      problems << QString::fromStdString(e.what());
    }
  }
  table_->setRowCount(static_cast<int>(metrics_.size()));
  for (size_t k = 0; k < metrics_.size(); ++k) {
    const ModeMetrics& m = metrics_[k];
    const auto cell = [&](int column, const QString& text) {
      table_->setItem(static_cast<int>(k), column, new QTableWidgetItem(text));
    };
    cell(0, QString::fromStdString(m.mode));
    cell(1, QString::number(m.mean_px_error, 'f', 2));
    cell(2, m.mean_tip_error_mm ? QString::number(*m.mean_tip_error_mm, 'f', 2) : tr("n/a"));
    cell(3, QString::number(m.pck_auc, 'f', 3));
    cell(4, m.implausible_ratio ? QString::number(100.0 * *m.implausible_ratio, 'f', 1) + "%" : tr("n/a"));
  }
  if (!metrics_.empty()) {
    const auto show = [](QLabel* label, const LineChart& chart) {
      label->setPixmap(QPixmap::fromImage(qimageFromBgr(renderChart(chart, 640, 400)))
                           .scaled(label->size(), Qt::KeepAspectRatio, Qt::SmoothTransformation));
    };
    show(chart_, pckChart(metrics_, reference.name));
    show(per_frame_chart_, perFrameErrorChart(metrics_, reference.name));
    showBreakdown();
  }
  const int frames = metrics_.empty() ? 0 : metrics_.front().frames;
  status_->setText(problems.isEmpty() ? tr("%1 frames evaluated against %2%3").arg(frames).arg(reference_name_).arg(note)
                                      : problems.join("\n"));
}

void EvaluationPanel::showBreakdown() {
  const std::vector<ErrorBucket> buckets = errorBuckets(metrics_);
  breakdown_->setRowCount(static_cast<int>(buckets.size()));
  breakdown_->setColumnCount(static_cast<int>(metrics_.size()));
  QStringList modes, rows;
  for (const ModeMetrics& m : metrics_) modes << QString::fromStdString(m.mode);
  for (const auto& [phase, tip] : buckets) rows << QString::fromStdString(holdPhaseName(phase) + "\n" + tipStateName(tip));
  breakdown_->setHorizontalHeaderLabels(modes);
  breakdown_->setVerticalHeaderLabels(rows);
  for (size_t row = 0; row < buckets.size(); ++row)
    for (size_t column = 0; column < metrics_.size(); ++column)
      if (const ErrorShare* share = findErrorShare(metrics_[column], buckets[row]))
        breakdown_->setItem(static_cast<int>(row), static_cast<int>(column),
                            new QTableWidgetItem(QString("%1 (%2)").arg(share->share_px, 0, 'f', 2).arg(share->mean_px, 0, 'f', 1)));
}

void EvaluationPanel::refreshPhysical() {
  physical_metrics_.clear();
  physical_->clear();
  physical_->setRowCount(0);
  physical_->setColumnCount(0);
  const GroundTruth* truth = session_->groundTruth();
  if (!truth) return;
  const auto& hand = session_->handModel();
  const HandModel* hand_model = hand ? &*hand : nullptr;
  for (const LoadedRun& run : session_->runs()) {
    const ResultSummary& results = run.summary;
    try {
      physical_metrics_.push_back(evaluatePhysicalAccuracy(results, *truth, session_->sequenceObject(), hand_model));
    } catch (const InputError&) {
      // Results of another sequence: refresh() reports it in the status line.
    }
  }
  if (physical_metrics_.empty()) return;
  physical_metrics_.push_back(groundTruthPhysicalAccuracy(*truth, session_->sequenceObject(), hand_model));
  showPhysical();
}

void EvaluationPanel::showPhysical() {
  // A row per metric and a column per mode, as in "where the error lies": narrow enough for the dock.
  const QStringList rows = {tr("object mm"), tr("object deg"), tr("residual N"), tr("residual N m"),
                            tr("penetration mm (max)"), tr("loaded slide mm")};
  physical_->setRowCount(static_cast<int>(rows.size()));
  physical_->setColumnCount(static_cast<int>(physical_metrics_.size()));
  physical_->setVerticalHeaderLabels(rows);
  QStringList modes;
  for (const PhysicalMetrics& p : physical_metrics_) modes << QString::fromStdString(p.mode);
  physical_->setHorizontalHeaderLabels(modes);
  const auto number = [this](const std::optional<double>& value, int decimals) {
    return value ? QString::number(*value, 'f', decimals) : tr("n/a");
  };
  for (size_t column = 0; column < physical_metrics_.size(); ++column) {
    const PhysicalMetrics& p = physical_metrics_[column];
    const QString penetration = p.mean_penetration_mm ? QString("%1 (%2)").arg(*p.mean_penetration_mm, 0, 'f', 2).arg(*p.max_penetration_mm, 0, 'f', 1)
                                                      : tr("n/a");
    const QStringList cells = {number(p.object_translation_error_mm, 2), number(p.object_rotation_error_deg, 2),
                               number(p.median_residual_force_n, 3), number(p.median_residual_torque_nm, 4), penetration,
                               number(p.mean_loaded_slide_mm, 2)};
    for (int row = 0; row < cells.size(); ++row)
      physical_->setItem(row, static_cast<int>(column), new QTableWidgetItem(cells[row]));
  }
}

QString EvaluationPanel::statusText() const { return status_->text(); }

void EvaluationPanel::exportPlots(const QString& folder) const {
  if (metrics_.empty()) throw InputError(folder.toStdString(), "nothing to plot", "load results and labels first");
  writeEvaluationPlots(metrics_, reference_name_.toStdString(), folder.toStdString());
}

}  // namespace hoi
