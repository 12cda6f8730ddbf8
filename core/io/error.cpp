#include "io/error.h"

namespace hoi {
namespace {
std::string composeMessage(const std::string& where, const std::string& problem,
                           const std::string& remedy) {
  std::string message = where.empty() ? problem : where + ": " + problem;
  if (!remedy.empty()) message += " (" + remedy + ")";
  return message;
}
}  // namespace

InputError::InputError(std::string where, std::string problem, std::string remedy)
    : std::runtime_error(composeMessage(where, problem, remedy)),
      where_(std::move(where)),
      problem_(std::move(problem)),
      remedy_(std::move(remedy)) {}

}  // namespace hoi
