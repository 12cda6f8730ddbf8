#include "base/error.h"

#include <cstdio>

#include <cmath>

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

std::string formatNumber(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", value);
  return text;
}

void requireInRange(double value, double lo, double hi, const std::string& field) {
  if (!std::isfinite(value) || value < lo || value > hi)
    throw InputError(field, "must be in [" + formatNumber(lo) + ", " + formatNumber(hi) + "], got " + formatNumber(value));
}

}  // namespace hoi
