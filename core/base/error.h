#pragma once
// Errors that reach a user: each names the file or field at fault and says what to do.
#include <stdexcept>
#include <string>

namespace hoi {

// An input problem the user can fix (bad file, bad parameter, missing device).
// The CLI maps it to exit code 2, the workbench to a dialog.
class InputError : public std::runtime_error {
 public:
  // where: the file path or field name at fault; problem: what is wrong; remedy: what to do.
  InputError(std::string where, std::string problem, std::string remedy = {});

  const std::string& where() const { return where_; }
  const std::string& problem() const { return problem_; }
  const std::string& remedy() const { return remedy_; }

 private:
  std::string where_;
  std::string problem_;
  std::string remedy_;
};

// A number for a message: shortest of fixed and scientific, 6 significant digits (%g).
std::string formatNumber(double value);
// Throws InputError naming `field` unless lo <= value <= hi (and value is finite).
void requireInRange(double value, double lo, double hi, const std::string& field);

}  // namespace hoi
