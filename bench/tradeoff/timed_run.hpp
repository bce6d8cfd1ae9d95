// The study's runs, repeated and timed in interleaved rounds: through the kernel or through Boost.Odeint.
#pragma once

#include "bench/tradeoff/lane_error.hpp"
#include "kernels/kernel_api.hpp"
#include "model/modal_model.hpp"
#include "support/odeint_oracle.hpp"

#include <cstdint>
#include <functional>
#include <vector>

namespace vs::tradeoff {

/// The contacts and status of one run.
struct Outcome {
  Impacts impacts;             ///< per lane (empty for lanes not run)
  std::vector<int32_t> status; ///< per lane (kLaneOk for lanes not run)
};

/// A run that can be repeated, with its wall times once timed.
struct TimedRun {
  std::function<Outcome()> once; ///< does the work once
  double lane_periods = 0;       ///< lanes x periods of one run
  int reps = 1;                  ///< repetitions wanted
  std::vector<double> seconds;   ///< wall time of each repetition done
  Outcome last;                  ///< the outcome of the last repetition

  /// lane_periods / median of `seconds`.
  double lane_periods_per_s() const;
};

/// Runs every run's repetitions in rounds, each round one repetition of every run that still wants one, so that
/// load from other jobs that comes and goes spreads over all runs instead of skewing some.
void time_interleaved(const std::vector<TimedRun*>& runs);

/// run_lanes on every lane from `starts` (current OpenMP thread count).
TimedRun kernel_run(const ModalModel& model, std::vector<LaneSpec> lanes, std::vector<LaneStart> starts,
                    const KernelConfig& cfg, Precision precision, Target target, int reps);

/// The lanes `subset` through tests/support/odeint_oracle at tolerance tol, from rest (the oracle has no other
/// start) with the switch map `map`, lanes spread over the OpenMP threads.
TimedRun odeint_run(const ModalModel& model, std::vector<LaneSpec> lanes, std::vector<int> subset,
                    const KernelConfig& cfg, double tol, int reps, test::SwitchMap map = test::SwitchMap::Plain);

} // namespace vs::tradeoff
