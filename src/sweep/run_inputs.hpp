// The values a run is asked for (parameters, kernel settings, modal source), validated with the messages the CLI
// prints; the CLI fills them from its options, the Python module from its arguments.
#pragma once

#include "model/modal_model.hpp"
#include "model/params.hpp"
#include "sweep/mode_selection.hpp"
#include "sweep/precision_selection.hpp"
#include "sweep/sweep.hpp"

#include <atomic>
#include <stdexcept>
#include <string>
#include <vector>

namespace vs {

/// An invalid value outside the parameter set (an option, a grid, a count); the CLI exits with code 2.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// --preset, --config, --set and --modes, turned into a validated Params.
struct ParamInput {
  std::string preset, config;
  std::vector<std::string> sets;
  std::string modes;             ///< empty: keep model.modes; a number; or "auto" where allow_auto_modes
  bool allow_auto_modes = false; ///< the command chooses the mode count itself for --modes auto (sweep)

  Params load() const; ///< throws ParamError, or UsageError for --modes auto where it is not allowed
  bool auto_modes() const { return modes == "auto"; } ///< --modes auto was given
};

/// With a modal file: refuses --set of a key the file fixes (the structure, the contact stiffness and place, the mode
/// count), which would otherwise be ignored; --modes N cuts the file's modes (RunInput::modal).
void check_modal_overrides(const ParamInput& params, const std::string& modal_file);

/// The modal model a run uses and where it came from.
struct ModalSource {
  ModalModel model;
  std::string source; ///< "exact" or the modal file
};

/// --transient, --record, --precision, --threads, --target, --steps-per-period, --modal, --all-modes.
struct RunInput {
  int transient = 100, record = 50, steps = 32, threads = 0;
  std::string precision = "double", target = "best", modal_file;
  bool all_modes = false; ///< --all-modes (sweep, map): propagate the modes nothing excites too

  /// Validated kernel settings; throws UsageError. With allow_auto, --precision auto is accepted (and gives Double:
  /// the caller chooses per block).
  SweepSpec spec(bool allow_auto = false) const;
  /// Exact modes of p, or the --modal file (cut to `modes` when a count was asked for: --modes N; more than the file
  /// holds is a UsageError).
  ModalSource modal(const Params& p, int modes = 0) const;
};

/// --backend cpu|cuda; UsageError for another name, a build without CUDA, or no usable CUDA device.
Backend parse_backend(const std::string& name);

/// Rejects a non-finite or non-positive excitation frequency (UsageError naming the option).
void check_omega(double omega_star, const char* option);

/// The ranges of --modes-tol, --modes-max, --modes-pilot and --accuracy (UsageError naming the option).
void check_auto_configs(const ModeSelectionConfig& modes, const PrecisionSelectionConfig& precision);

/// --modes auto: solves (or reads) max_modes modes, runs the pilot on the grid's pilot frequencies and solves
/// the chosen N (a modal file is cut to it); p.modes follows. Prints the evidence table on stderr unless quiet. Returns
/// false if `stop` interrupted the pilot.
bool choose_modes(const RunInput& run, Params& p, const std::vector<double>& grid, const SweepSpec& spec,
                  const ModeSelectionConfig& cfg, bool quiet, const std::atomic<bool>& stop, ModalSource& src,
                  ModeSelection& sel);

} // namespace vs
