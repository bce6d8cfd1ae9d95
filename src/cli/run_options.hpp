// Command-line options shared by the commands that run the kernel (sweep, trace).
#pragma once

#include "model/modal_model.hpp"
#include "model/params.hpp"
#include "sweep/sweep.hpp"

#include <CLI/CLI.hpp>

#include <string>

namespace vs::cli {

/// The modal model a run uses and where it came from.
struct ModalSource {
  ModalModel model;
  std::string source; ///< "exact" or the modal file
};

/// --transient, --record, --precision, --threads, --target, --steps-per-period, --modal.
struct RunOptions {
  int transient = 100, record = 50, steps = 32, threads = 0;
  std::string precision = "double", target = "best", modal_file;
  bool all_modes = false; ///< --all-modes (sweep, map): propagate the modes nothing excites too

  void add_to(CLI::App& app);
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

} // namespace vs::cli
