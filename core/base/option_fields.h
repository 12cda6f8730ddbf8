#pragma once
// One description of an options struct's fields (docs/architecture.md, "How to add a parameter").
// A struct names its stage once, `static constexpr const char* kParameterStage = "stage";`, and
// lists its fields once, in
//   template <class Self, class Fields> static void describe(Self& self, Fields& fields)
// calling fields.real / integer / flag with the field's name, its member, its range and a one-line
// help. Its validate() runs that list through checkOptionRanges; the parameter registry
// (pipeline/parameter_registry.h, registerOptions) binds the same list as "stage.field".
#include <string>

namespace hoi {

// Throws InputError naming "stage.field" and its range for a value outside it (or NaN).
class OptionRangeCheck {
 public:
  explicit OptionRangeCheck(std::string stage) : stage_(std::move(stage)) {}
  void real(const char* name, const double& value, double min_value, double max_value, const char* help) const;
  void integer(const char* name, const int& value, int min_value, int max_value, const char* help) const;
  void flag(const char*, const bool&, const char*) const {}

 private:
  std::string stage_;
};

// The range checks of `options`' describe list, named "stage.field" (Options::kParameterStage).
template <class Options>
void checkOptionRanges(const Options& options) {
  OptionRangeCheck check(Options::kParameterStage);
  Options::describe(options, check);
}

}  // namespace hoi
