#include "base/option_fields.h"

#include "base/error.h"

namespace hoi {

void OptionRangeCheck::real(const char* name, const double& value, double min_value, double max_value,
                            const char*) const {
  requireInRange(value, min_value, max_value, stage_ + "." + name);
}

void OptionRangeCheck::integer(const char* name, const int& value, int min_value, int max_value, const char*) const {
  requireInRange(value, min_value, max_value, stage_ + "." + name);
}

}  // namespace hoi
