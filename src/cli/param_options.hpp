// Command-line options shared by every subcommand that needs a parameter set.
#pragma once

#include "sweep/run_inputs.hpp"

#include <CLI/CLI.hpp>

#include <string>
#include <vector>

namespace vs::cli {

/// --preset, --config, --set and --modes as command-line options (vs::ParamInput validates them).
struct ParamOptions : ParamInput {
  void add_to(CLI::App& app);
};

/// Invalid command-line values outside the parameter set; main turns it into exit code 2.
using UsageError = vs::UsageError;

/// Refuses an output path that names one of the inputs (the same file by any path), before any work.
void check_output_is_no_input(const std::string& out, const std::vector<std::pair<const char*, std::string>>& inputs);

} // namespace vs::cli
