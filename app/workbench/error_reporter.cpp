#include "workbench/error_reporter.h"

#include <QMessageBox>
#include <cstdio>

namespace hoi {

void ErrorReporter::report(const QString& title, const QString& message) {
  last_error_ = message;
  std::fprintf(stderr, "error: %s\n", message.toLocal8Bit().constData());
  if (interactive_) QMessageBox::warning(parent_, title, message);
}

}  // namespace hoi
