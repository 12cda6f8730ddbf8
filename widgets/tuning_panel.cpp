#include "widgets/tuning_panel.h"

#include <QCheckBox>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFormLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QProgressBar>
#include <QPushButton>
#include <QScrollArea>
#include <QSignalBlocker>
#include <QSpinBox>
#include <QVBoxLayout>
#include <cmath>

#include "widgets/session.h"

namespace hoi {

TuningPanel::TuningPanel(Session* session, QWidget* parent) : QWidget(parent), session_(session) {
  auto* layout = new QVBoxLayout(this);
  nonrigid_ = new QCheckBox(tr("Non-rigid object (a deformation graph on its rigid motion)"), this);
  nonrigid_->setObjectName("nonrigid_object");
  nonrigid_->setToolTip(tr("object.nonrigid: the tracker deforms the fused object with a deformation graph "
                           "(docs/tracker.md); off, the object is rigid. Apply to the sequence runs with it."));
  nonrigid_->setChecked(session_->parameters().get("object.nonrigid") != 0.0);
  connect(nonrigid_, &QCheckBox::toggled, this, [this](bool on) {
    try {
      session_->setParameter("object.nonrigid", on ? 1.0 : 0.0);
    } catch (const InputError& e) {
      emit errorOccurred(QString::fromStdString(e.what()));
    }
  });
  layout->addWidget(nonrigid_);
  layout->addWidget(buildEditors(), 1);
  status_ = new QLabel(this);
  status_->setWordWrap(true);
  layout->addWidget(status_);
  layout->addLayout(buildFileButtons());
  layout->addLayout(buildApplyRow());
  const auto update_status = [this] {
    status_->setText(session_->canResolve() ? tr("Each change re-solves the current frame; the previous result is the ghost.")
                                            : tr("Re-solving is off: %1.").arg(session_->resolveUnavailableReason()));
  };
  connect(session_, &Session::resultsChanged, this, update_status);
  connect(session_, &Session::parametersChanged, this, [this] { refreshValues(); });
  connect(session_, &Session::sequenceOpened, this, update_status);
  update_status();
}

QWidget* TuningPanel::buildEditors() {
  auto* scroll = new QScrollArea(this);
  scroll->setWidgetResizable(true);
  auto* content = new QWidget(scroll);
  auto* groups = new QVBoxLayout(content);
  std::map<std::string, QFormLayout*> forms;  // one group per stage
  for (const ParameterInfo& p : session_->parameters().parameters()) {
    const std::string stage = p.name.substr(0, p.name.find('.'));
    if (!forms.count(stage)) {
      auto* box = new QGroupBox(QString::fromStdString(stage), content);
      forms[stage] = new QFormLayout(box);
      groups->addWidget(box);
    }
    QAbstractSpinBox* editor = makeEditor(p, content);
    forms[stage]->addRow(QString::fromStdString(p.name.substr(p.name.find('.') + 1)), editor);
    editors_[p.name] = editor;
  }
  groups->addStretch(1);
  scroll->setWidget(content);
  return scroll;
}

QAbstractSpinBox* TuningPanel::makeEditor(const ParameterInfo& p, QWidget* parent) {
  const std::string name = p.name;
  const auto set = [this, name](double v) {
    try {
      session_->setParameter(name, v);
    } catch (const InputError& e) {
      emit errorOccurred(QString::fromStdString(e.what()));
    }
  };
  QAbstractSpinBox* editor = nullptr;
  if (p.is_integer || p.is_bool) {
    auto* box = new QSpinBox(parent);
    box->setRange(static_cast<int>(p.min_value), static_cast<int>(std::min(p.max_value, 2e9)));
    box->setValue(static_cast<int>(session_->parameters().get(name)));
    connect(box, qOverload<int>(&QSpinBox::valueChanged), this, set);
    editor = box;
  } else {
    auto* box = new QDoubleSpinBox(parent);
    box->setDecimals(6);
    box->setRange(p.min_value, p.max_value);
    box->setStepType(QAbstractSpinBox::AdaptiveDecimalStepType);
    box->setValue(session_->parameters().get(name));
    box->setKeyboardTracking(false);  // re-solve when the value is entered, not at every keystroke
    connect(box, qOverload<double>(&QDoubleSpinBox::valueChanged), this, set);
    editor = box;
  }
  editor->setObjectName(QString::fromStdString("param_" + name));
  editor->setToolTip(QString("%1\n%2 .. %3, default %4")
                         .arg(QString::fromStdString(p.description))
                         .arg(p.min_value)
                         .arg(p.max_value)
                         .arg(p.default_value));
  return editor;
}

QLayout* TuningPanel::buildFileButtons() {
  auto* buttons = new QHBoxLayout();
  auto* reset = new QPushButton(tr("Paper defaults"), this);
  auto* save = new QPushButton(tr("Save..."), this);
  auto* load = new QPushButton(tr("Load..."), this);
  buttons->addWidget(reset);
  buttons->addWidget(save);
  buttons->addWidget(load);
  connect(reset, &QPushButton::clicked, this, [this] {
    session_->resetParameters();
    refreshValues();
  });
  connect(save, &QPushButton::clicked, this, [this] {
    const QString path = QFileDialog::getSaveFileName(this, tr("Save parameters"), QString(), tr("Parameters (*.json)"));
    if (path.isEmpty()) return;
    try {
      session_->saveParameters(path);
    } catch (const InputError& e) {
      emit errorOccurred(QString::fromStdString(e.what()));
    }
  });
  connect(load, &QPushButton::clicked, this, [this] {
    const QString path = QFileDialog::getOpenFileName(this, tr("Load parameters"), QString(), tr("Parameters (*.json)"));
    if (path.isEmpty()) return;
    try {
      session_->loadParameters(path);
    } catch (const InputError& e) {
      emit errorOccurred(QString::fromStdString(e.what()));
    }
    refreshValues();
  });
  return buttons;
}

QLayout* TuningPanel::buildApplyRow() {
  auto* run = new QHBoxLayout();
  apply_button_ = new QPushButton(tr("Apply to the sequence"), this);
  apply_button_->setObjectName("apply_to_sequence");
  apply_button_->setToolTip(tr("Run the inspected mode over every frame with these parameters (in the background)"));
  cancel_button_ = new QPushButton(tr("Cancel"), this);
  cancel_button_->setEnabled(false);
  resume_button_ = new QPushButton(tr("Resume"), this);
  resume_button_->setObjectName("resume_apply");
  resume_button_->setToolTip(tr("Continue the cancelled run from where it stopped (same parameters, same results)"));
  resume_button_->setEnabled(false);
  progress_ = new QProgressBar(this);
  progress_->setRange(0, 1);
  progress_->setValue(0);
  run->addWidget(apply_button_);
  run->addWidget(progress_, 1);
  run->addWidget(cancel_button_);
  run->addWidget(resume_button_);
  auto running = [this] {
    apply_button_->setEnabled(false);
    resume_button_->setEnabled(false);
    cancel_button_->setEnabled(true);
  };
  connect(apply_button_, &QPushButton::clicked, this, [this, running] {
    if (!session_->startApplyToSequence()) {
      emit errorOccurred(tr("Apply to the sequence needs a generated sequence with ground truth and loaded results."));
      return;
    }
    running();
  });
  connect(resume_button_, &QPushButton::clicked, this, [this, running] {
    if (!session_->resumeApplyToSequence()) {
      emit errorOccurred(tr("The cancelled run cannot be resumed: its parameters or the inspected mode changed since. "
                            "Apply to the sequence starts it again."));
      return;
    }
    running();
  });
  connect(cancel_button_, &QPushButton::clicked, session_, &Session::cancelApplyToSequence);
  connect(session_, &Session::applyProgress, this, [this](int done, int total) {
    progress_->setRange(0, std::max(1, total));
    progress_->setValue(done);
  });
  connect(session_, &Session::applyFinished, this, [this](bool completed) {
    apply_button_->setEnabled(true);
    cancel_button_->setEnabled(false);
    resume_button_->setEnabled(session_->canResumeApply());
    progress_->setValue(completed ? progress_->maximum() : session_->pausedApplyFrames());
    status_->setText(completed ? tr("The sequence was re-run with these parameters.")
                     : session_->canResumeApply()
                         ? tr("Run cancelled after %1 frames: Resume continues it.").arg(session_->pausedApplyFrames())
                         : tr("Run cancelled."));
  });
  return run;
}

void TuningPanel::refreshValues() {
  {
    const QSignalBlocker block(nonrigid_);
    nonrigid_->setChecked(session_->parameters().get("object.nonrigid") != 0.0);
  }
  for (auto& [name, editor] : editors_) {
    const QSignalBlocker block(editor);
    const double value = session_->parameters().get(name);
    if (auto* d = qobject_cast<QDoubleSpinBox*>(editor)) d->setValue(value);
    if (auto* i = qobject_cast<QSpinBox*>(editor)) i->setValue(static_cast<int>(value));
  }
}

QAbstractSpinBox* TuningPanel::editor(const std::string& name) const {
  const auto it = editors_.find(name);
  return it == editors_.end() ? nullptr : it->second;
}

}  // namespace hoi
