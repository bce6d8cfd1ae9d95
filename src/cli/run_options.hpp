// Command-line options shared by the commands that run the kernel (sweep, trace).
#pragma once

#include "sweep/run_inputs.hpp"

#include <CLI/CLI.hpp>

#include <string>

namespace vs::cli {

/// --transient, --record, --precision, --threads, --target, --steps-per-period, --modal as command-line options
/// (vs::RunInput validates them).
struct RunOptions : RunInput {
  void add_to(CLI::App& app);
};

} // namespace vs::cli
