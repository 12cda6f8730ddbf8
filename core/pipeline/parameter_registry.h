#pragma once
// One parameter registry for the whole pipeline (docs/architecture.md, "How to add a parameter"): every stage's options are
// bound here by name ("stage.field"), with range, unit and description. The same registry drives
// `--set stage.field=value`, JSON config files, results.json and the GUI tuning panel.
#include <functional>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

namespace hoi {

struct ParameterInfo {
  std::string name;         // "slide.beta_m"
  std::string description;  // one line, cites the paper where the value comes from
  double min_value = 0.0;
  double max_value = 0.0;
  double default_value = 0.0;
  bool is_integer = false;
  bool is_bool = false;
};

class ParameterRegistry {
 public:
  void addDouble(const std::string& name, double* field, double min_value, double max_value,
                 const std::string& description);
  void addInt(const std::string& name, int* field, int min_value, int max_value, const std::string& description);
  void addBool(const std::string& name, bool* field, const std::string& description);

  const std::vector<ParameterInfo>& parameters() const { return infos_; }
  bool contains(const std::string& name) const;
  double get(const std::string& name) const;
  // Throws InputError naming the parameter (and its range) for unknown names or bad values.
  void set(const std::string& name, double value);
  // "stage.field=value"
  void applyAssignment(const std::string& assignment);
  // {"stage": {"field": value}} or {"stage.field": value}; `source` names the file in errors.
  void applyJson(const nlohmann::json& json, const std::string& source);
  nlohmann::json toJson() const;  // nested by stage
  void resetToDefaults();

 private:
  size_t indexOf(const std::string& name) const;
  std::vector<ParameterInfo> infos_;
  std::vector<std::function<double()>> getters_;
  std::vector<std::function<void(double)>> setters_;
};

// Binds an options struct's describe(self, fields) (base/option_fields.h) into the registry as
// "stage.field", with the ranges and help the struct gives.
class RegistryFields {
 public:
  RegistryFields(ParameterRegistry& registry, std::string stage) : registry_(registry), stage_(std::move(stage)) {}
  void real(const char* name, double& value, double min_value, double max_value, const char* help) {
    registry_.addDouble(stage_ + "." + name, &value, min_value, max_value, help);
  }
  void integer(const char* name, int& value, int min_value, int max_value, const char* help) {
    registry_.addInt(stage_ + "." + name, &value, min_value, max_value, help);
  }
  void flag(const char* name, bool& value, const char* help) { registry_.addBool(stage_ + "." + name, &value, help); }

 private:
  ParameterRegistry& registry_;
  std::string stage_;
};

// Registers every field `Options::describe` lists, under Options::kParameterStage.
template <class Options>
void registerOptions(ParameterRegistry& registry, Options& options) {
  RegistryFields fields(registry, Options::kParameterStage);
  Options::describe(options, fields);
}

}  // namespace hoi
