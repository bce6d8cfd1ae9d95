#include "cli/param_options.hpp"

#include <filesystem>

namespace vs::cli {

void ParamOptions::add_to(CLI::App& app) {
  app.add_option("--preset", preset, "built-in parameter set (paper2007)");
  app.add_option("--config", config, "TOML parameter file");
  app.add_option("--set", sets, "override, section.key=value (repeatable)");
  app.add_option("--modes", modes,
                 allow_auto_modes ? "modes per state (overrides model.modes), or auto: the smallest converged count"
                                  : "modes per state (overrides model.modes)");
}

void check_output_is_no_input(const std::string& out, const std::vector<std::pair<const char*, std::string>>& inputs) {
  std::error_code ec;
  for (const auto& [option, path] : inputs)
    if (!path.empty() && std::filesystem::exists(path, ec) && std::filesystem::exists(out, ec) &&
        std::filesystem::equivalent(path, out, ec))
      throw UsageError("--out " + out + " is the " + option + " input; choose another output file");
}

} // namespace vs::cli
