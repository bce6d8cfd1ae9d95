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
  std::string modes;             ///< empty: keep model.modes; a number; or "auto" where allow_auto_modes
  bool allow_auto_modes = false; ///< the command chooses the mode count itself for --modes auto (sweep)

  void add_to(CLI::App& app);
  Params load() const; ///< throws ParamError, or UsageError for --modes auto where it is not allowed
  bool auto_modes() const { return modes == "auto"; } ///< --modes auto was given
};

/// Thrown for invalid command-line values outside the parameter set; main turns it into exit code 2.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// With a modal file: refuses --set of a key the file fixes (the structure, the contact stiffness and place, the mode
/// count), which would otherwise be ignored; --modes N cuts the file's modes (RunOptions::modal).
void check_modal_overrides(const ParamOptions& params, const std::string& modal_file);

/// Refuses an output path that names one of the inputs (the same file by any path), before any work.
void check_output_is_no_input(const std::string& out, const std::vector<std::pair<const char*, std::string>>& inputs);

} // namespace vs::cli
