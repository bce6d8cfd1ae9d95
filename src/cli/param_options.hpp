// Command-line options shared by every subcommand that needs a parameter set.
#pragma once

#include "model/params.hpp"

#include <CLI/CLI.hpp>

#include <string>
#include <vector>

namespace vs::cli {

/// --preset, --config, --set and --modes, turned into a validated Params.
struct ParamOptions {
  std::string preset, config;
  std::vector<std::string> sets;
  int modes = 0; ///< 0: keep model.modes

  void add_to(CLI::App& app);
  Params load() const; ///< throws ParamError
};

/// Thrown for invalid command-line values outside the parameter set; main turns it into exit code 2.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

} // namespace vs::cli
