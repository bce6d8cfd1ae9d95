// Command-line options and console output of `sweep --modes auto` and `sweep --precision auto`.
#pragma once

#include "cli/run_options.hpp"
#include "model/params.hpp"
#include "sweep/mode_selection.hpp"
#include "sweep/precision_selection.hpp"

#include <CLI/CLI.hpp>

#include <vector>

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

/// --modes auto: solves (or reads) max_modes modes, runs the pilot on the grid's pilot frequencies and solves
/// the chosen N (a modal file is cut to it); p.modes follows. Prints the evidence table on stderr unless quiet. Returns
/// false if a stop signal interrupted the pilot.
bool choose_modes(const RunOptions& run, Params& p, const std::vector<double>& grid, const SweepSpec& spec,
                  const ModeSelectionConfig& cfg, bool quiet, ModalSource& src, ModeSelection& sel);

/// One line on stderr: how many blocks and lanes --precision auto computed in float.
void print_precision_selection(const PrecisionSelection& sel);

} // namespace vs::cli
