// hoi params: the parameter registry, as --set and config files see it.
#include <fmt/core.h>

#include <memory>
#include <nlohmann/json.hpp>

#include "cli/commands.h"
#include "pipeline/pipeline_options.h"

namespace hoi::cli {

CommandRunner registerParamsCommand(CLI::App& app) {
  auto as_json = std::make_shared<bool>(false);
  app.add_flag("--json", *as_json, "print the defaults as a config file");
  return [as_json]() {
    PipelineOptions options;
    const ParameterRegistry registry = makeParameterRegistry(options);
    if (*as_json) {
      fmt::print("{}\n", registry.toJson().dump(2));
      return kExitOk;
    }
    for (const auto& p : registry.parameters())
      fmt::print("{:<36} {:>10g}  [{:g}, {:g}]  {}\n", p.name, p.default_value, p.min_value, p.max_value, p.description);
    return kExitOk;
  };
}

}  // namespace hoi::cli
