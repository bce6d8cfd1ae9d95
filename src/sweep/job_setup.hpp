// Validated inputs turned into the jobs of `sweep`, `trace` and `map`: one place for the CLI and the Python module,
// with the CLI's messages (UsageError or ParamError naming the option, its value and the allowed range).
#pragma once

#include "io/map_h5.hpp"
#include "io/sweep_h5.hpp"
#include "kernels/trace.hpp"
#include "sweep/run_inputs.hpp"
#include "sweep/sweep_job.hpp"

#include <atomic>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace vs {

/// The options of a sweep besides the parameters and the kernel settings.
struct SweepInput {
  std::string omega, omega_list; ///< exactly one: MIN:MAX:COUNT, or a,b,c
  bool analyze = false;
  AnalysisConfig analysis;
  int starts = 1;
  int64_t seed = 1;
  double spread = 3;
  std::string continuation, chain; ///< "", up or down; KEY=v1,v2,...
  std::string backend = "cpu";
  std::string lanes;      ///< FIRST:LAST, or empty for the whole grid
  int64_t part_lanes = 0; ///< 0: automatic
  ModeSelectionConfig modes_auto;
  PrecisionSelectionConfig precision_auto;
};

/// Validates a sweep's inputs and builds its job and what its file records; `check_outputs` runs once the inputs are
/// valid, before any work (the CLI checks its output file there). Returns false if `stop` interrupted the pilot of
/// --modes auto (printed unless quiet).
bool prepare_sweep(const ParamInput& params, const RunInput& run, SweepInput in, bool quiet,
                   const std::atomic<bool>& stop, const std::function<void()>& check_outputs, SweepJob& job,
                   SweepRunInfo& info);

/// One frequency's trace, ready to run: the model, the lane and the kernel settings.
struct TraceJob {
  Params params;
  ModalSource src;
  LaneSpec lane;
  KernelConfig kernel;
};

/// Validates a trace's inputs (samples per period in [4, 100000]) and builds it; `check_outputs` as for a sweep.
TraceJob prepare_trace(const ParamInput& params, RunInput run, double omega_star, int samples,
                       const std::function<void()>& check_outputs);

/// A map: one analyzed sweep of the x grid per value of the y parameter.
struct MapJob {
  std::vector<Params> rows; ///< the parameter set of each y value
  bool structural = false;  ///< the y key changes the modes (each row solves its own)
  ModalSource src;          ///< the base parameter set's modes
  SweepSpec spec;           ///< analysis kernel
  AnalysisConfig analysis;
  MapRunInfo info;

  /// Row r's sweep with the given modal model.
  SweepJob row_job(size_t r, ModalModel model) const;
  /// Row r's sweep with its own modes (solved for a structural key, else the base ones).
  SweepJob row(size_t r) const;
};

/// Validates a map's inputs (--x omega:MIN:MAX:NX, --y KEY:MIN:MAX:NY, --pmax) and builds it; `check_outputs` as for a
/// sweep.
MapJob prepare_map(const ParamInput& params, const RunInput& run, const std::string& x, const std::string& y, int pmax,
                   const std::function<void()>& check_outputs);

} // namespace vs
