#include "cli/param_options.hpp"

#include "model/param_input.hpp"

namespace vs::cli {

void ParamOptions::add_to(CLI::App& app) {
  app.add_option("--preset", preset, "built-in parameter set (paper2007)");
  app.add_option("--config", config, "TOML parameter file");
  app.add_option("--set", sets, "override, section.key=value (repeatable)");
  app.add_option("--modes", modes, "modes per state (overrides model.modes)");
}


Params ParamOptions::load() const {
  std::vector<std::string> all = sets;
  if (modes != 0) all.push_back("model.modes=" + std::to_string(modes));
  return load_params(preset, config, all);
}

} // namespace vs::cli
