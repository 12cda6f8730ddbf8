#pragma once
// How the workbench tells the user that something failed: a dialog (interactive) or stderr (batch
// screenshots), and the last message kept for the tests. attempt() runs an action and reports what it
// throws, so that no action repeats the try/catch.
#include <QObject>
#include <QString>
#include <exception>

class QWidget;

namespace hoi {

class ErrorReporter {
 public:
  ErrorReporter(QWidget* dialog_parent, bool interactive) : parent_(dialog_parent), interactive_(interactive) {}
  void report(const QString& title, const QString& message);
  // Runs `action`; an exception it throws (InputError names the file or field) is reported under
  // `title`. Returns whether the action completed.
  template <class Action>
  bool attempt(const QString& title, Action&& action) {
    try {
      action();
      return true;
    } catch (const std::exception& e) {
      report(title, QString::fromStdString(e.what()));
    }
    return false;
  }
  QString lastError() const { return last_error_; }
  bool interactive() const { return interactive_; }

 private:
  QWidget* parent_;
  bool interactive_;
  QString last_error_;
};

}  // namespace hoi
