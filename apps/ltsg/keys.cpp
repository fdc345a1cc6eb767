// SPDX-License-Identifier: MIT
// ltsg keys: the scenario-file schema, as the loader enforces it.
#include <fmt/core.h>

#include "commands.hpp"
#include "ltsg/config/scenario.hpp"

namespace ltsg::apps {

Runner AddKeysCommand(CLI::App& app) {
  auto markdown = std::make_shared<bool>(false);
  app.add_flag("--markdown", *markdown, "Print a Markdown table");
  return [markdown]() {
    const auto keys = config::ScenarioKeys();
    if (*markdown) fmt::print("| key | type | default | meaning |\n|---|---|---|---|\n");
    for (const auto& k : keys) {
      const std::string def = k.required     ? "required"
                              : k.start_form ? "start form"
                              : k.when_given ? "unset"
                                             : k.default_value;
      if (*markdown) {
        fmt::print("| `{}` | {} | {} | {} |\n", k.path, k.type,
                   k.required     ? "**required**"
                   : k.start_form ? "**one start form**"
                   : k.when_given ? "unset"
                                  : "`" + def + "`",
                   k.description);
      } else {
        fmt::print("{:<36} {:<18} {:<28} {}\n", k.path, k.type, def, k.description);
      }
    }
    return 0;
  };
}

}  // namespace ltsg::apps
