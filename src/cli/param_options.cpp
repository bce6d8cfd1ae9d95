#include "cli/param_options.hpp"

#include "model/param_input.hpp"

#include <cstdlib>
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

Params ParamOptions::load() const {
  std::vector<std::string> all = sets;
  if (auto_modes() && !allow_auto_modes)
    throw UsageError("--modes = auto: only sweep chooses the mode count; give a number in [1, " +
                     std::to_string(kMaxModes) + "]");
  if (!modes.empty() && !auto_modes()) {
    char* end = nullptr;
    const long n = std::strtol(modes.c_str(), &end, 10);
    if (end == modes.c_str() || *end != '\0' || n < 1 || n > kMaxModes)
      throw UsageError("--modes = " + modes + ": must be an integer in [1, " + std::to_string(kMaxModes) + "]" +
                       (allow_auto_modes ? " or auto" : ""));
    all.push_back("model.modes=" + modes);
  }
  return load_params(preset, config, all);
}

void check_output_is_no_input(const std::string& out, const std::vector<std::pair<const char*, std::string>>& inputs) {
  std::error_code ec;
  for (const auto& [option, path] : inputs)
    if (!path.empty() && std::filesystem::exists(path, ec) && std::filesystem::exists(out, ec) &&
        std::filesystem::equivalent(path, out, ec))
      throw UsageError("--out " + out + " is the " + option + " input; choose another output file");
}

void check_modal_overrides(const ParamOptions& params, const std::string& modal_file) {
  if (modal_file.empty()) return;
  for (const std::string& set : params.sets) {
    const std::string key = set.substr(0, set.find('='));
    const bool fixed = key.starts_with("beam1.") || key.starts_with("beam2.") || key.starts_with("body.") ||
                       key == "contact.k" || key == "contact.kstar" || key == "contact.a" || key == "model.modes";
    if (fixed)
      throw UsageError("--set " + key + ": the --modal file " + modal_file +
                       " fixes it (its modes were solved for its own structure and contact); solve the modes "
                       "again with `vibrosweep modes`, or leave out --modal");
  }
}

} // namespace vs::cli
