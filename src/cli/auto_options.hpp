// Command-line options of `sweep --modes auto` and `sweep --precision auto`, and the console line of the latter.
#pragma once

#include "sweep/run_inputs.hpp"

#include <CLI/CLI.hpp>

namespace vs::cli {

/// --modes-tol, --modes-max, --modes-pilot (with --modes auto) and --accuracy (with --precision auto).
struct AutoOptions {
  ModeSelectionConfig modes;
  PrecisionSelectionConfig precision;

  void add_to(CLI::App& app);
  /// Throws UsageError naming the option, its value and the allowed range, or an option given without its auto.
  void check(bool auto_modes, bool auto_precision) const;

private:
  CLI::Option *tol_ = nullptr, *max_ = nullptr, *pilot_ = nullptr, *accuracy_ = nullptr;
};

/// One line on stderr: how many blocks and lanes --precision auto computed in float.
void print_precision_selection(const PrecisionSelection& sel);

} // namespace vs::cli
