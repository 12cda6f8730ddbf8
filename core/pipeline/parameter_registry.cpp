#include "pipeline/parameter_registry.h"

#include <cmath>
#include <nlohmann/json.hpp>

#include "base/error.h"

namespace hoi {

void ParameterRegistry::addDouble(const std::string& name, double* field, double lo, double hi, const std::string& description) {
  infos_.push_back({name, description, lo, hi, *field, false, false});
  getters_.push_back([field] { return *field; });
  setters_.push_back([field](double v) { *field = v; });
}

void ParameterRegistry::addInt(const std::string& name, int* field, int lo, int hi, const std::string& description) {
  infos_.push_back({name, description, double(lo), double(hi), double(*field), true, false});
  getters_.push_back([field] { return double(*field); });
  setters_.push_back([field](double v) { *field = static_cast<int>(std::lround(v)); });
}

void ParameterRegistry::addBool(const std::string& name, bool* field, const std::string& description) {
  infos_.push_back({name, description, 0.0, 1.0, *field ? 1.0 : 0.0, false, true});
  getters_.push_back([field] { return *field ? 1.0 : 0.0; });
  setters_.push_back([field](double v) { *field = v != 0.0; });
}

size_t ParameterRegistry::indexOf(const std::string& name) const {
  for (size_t i = 0; i < infos_.size(); ++i)
    if (infos_[i].name == name) return i;
  std::string known;
  for (const auto& info : infos_) known += (known.empty() ? "" : ", ") + info.name;
  throw InputError(name, "unknown parameter", "known: " + known);
}

bool ParameterRegistry::contains(const std::string& name) const {
  for (const auto& info : infos_)
    if (info.name == name) return true;
  return false;
}

double ParameterRegistry::get(const std::string& name) const { return getters_[indexOf(name)](); }

void ParameterRegistry::set(const std::string& name, double value) {
  const size_t i = indexOf(name);
  const ParameterInfo& info = infos_[i];
  if (!std::isfinite(value) || value < info.min_value || value > info.max_value)
    throw InputError(name, "must be in [" + std::to_string(info.min_value) + ", " + std::to_string(info.max_value) +
                               "], got " + std::to_string(value));
  if (info.is_integer && std::abs(value - std::round(value)) > 1e-9) throw InputError(name, "must be an integer");
  setters_[i](value);
}

void ParameterRegistry::applyAssignment(const std::string& assignment) {
  const size_t eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) throw InputError("--set " + assignment, "expected stage.field=value");
  const std::string name = assignment.substr(0, eq), text = assignment.substr(eq + 1);
  const size_t i = indexOf(name);
  double value = 0.0;
  if (infos_[i].is_bool && (text == "true" || text == "false")) {
    value = text == "true" ? 1.0 : 0.0;
  } else {
    try {
      size_t used = 0;
      value = std::stod(text, &used);
      if (used != text.size()) throw std::invalid_argument(text);
    } catch (const std::exception&) {
      throw InputError(name, "value \"" + text + "\" is not a number");
    }
  }
  set(name, value);
}

void ParameterRegistry::applyJson(const nlohmann::json& json, const std::string& source) {
  if (!json.is_object()) throw InputError(source, "a parameter file must hold a JSON object");
  for (auto it = json.begin(); it != json.end(); ++it) {
    auto apply = [&](const std::string& name, const nlohmann::json& v) {
      if (!contains(name)) throw InputError(source + ": " + name, "unknown parameter");
      if (v.is_boolean()) set(name, v.get<bool>() ? 1.0 : 0.0);
      else if (v.is_number()) set(name, v.get<double>());
      else throw InputError(source + ": " + name, "must be a number or a boolean");
    };
    if (it.value().is_object()) {
      for (auto field = it.value().begin(); field != it.value().end(); ++field) apply(it.key() + "." + field.key(), field.value());
    } else {
      apply(it.key(), it.value());
    }
  }
}

nlohmann::json ParameterRegistry::toJson() const {
  nlohmann::json j = nlohmann::json::object();
  for (size_t i = 0; i < infos_.size(); ++i) {
    const std::string& name = infos_[i].name;
    const size_t dot = name.find('.');
    const std::string stage = name.substr(0, dot), field = name.substr(dot + 1);
    const double v = getters_[i]();
    if (infos_[i].is_bool) j[stage][field] = v != 0.0;
    else if (infos_[i].is_integer) j[stage][field] = static_cast<int>(std::lround(v));
    else j[stage][field] = v;
  }
  return j;
}

void ParameterRegistry::resetToDefaults() {
  for (size_t i = 0; i < infos_.size(); ++i) setters_[i](infos_[i].default_value);
}

}  // namespace hoi
