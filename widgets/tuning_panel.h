#pragma once
// The tuning panel, generated from the parameter registry (one editor per parameter, grouped by
// stage, the range and the paper's value in the tooltip). Editing a value sets it in the Session,
// which re-solves the current frame at once. Reset to the paper's defaults, save and load parameter
// sets as JSON, and apply to the whole sequence in the background with progress and cancel.
#include <QWidget>
#include <map>
#include <string>

class QAbstractSpinBox;
class QCheckBox;
class QLabel;
class QLayout;
class QProgressBar;
class QPushButton;

namespace hoi {

class Session;
struct ParameterInfo;

class TuningPanel : public QWidget {
  Q_OBJECT
 public:
  explicit TuningPanel(Session* session, QWidget* parent = nullptr);
  // Shows the registry's current values (after a reset or a load).
  void refreshValues();
  // The editor of one parameter ("optimizer.friction_mu"), null for an unknown name.
  QAbstractSpinBox* editor(const std::string& name) const;
  // The rigid / non-rigid switch of the object's tracking (object.nonrigid, the same registry entry
  // as its editor): Apply to the sequence and live tracking run with it.
  QCheckBox* nonRigidSwitch() const { return nonrigid_; }

 signals:
  void errorOccurred(const QString& message);

 private:
  QWidget* buildEditors();  // one group of spin boxes per stage, in a scroll area
  QAbstractSpinBox* makeEditor(const ParameterInfo& parameter, QWidget* parent);
  QLayout* buildFileButtons();  // paper defaults, save, load
  QLayout* buildApplyRow();     // Apply to the sequence, its progress, cancel
  Session* session_;
  std::map<std::string, QAbstractSpinBox*> editors_;
  QCheckBox* nonrigid_ = nullptr;
  QLabel* status_ = nullptr;
  QProgressBar* progress_ = nullptr;
  QPushButton* apply_button_ = nullptr;
  QPushButton* cancel_button_ = nullptr;
  QPushButton* resume_button_ = nullptr;
};

}  // namespace hoi
