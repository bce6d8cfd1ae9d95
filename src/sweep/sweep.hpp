// An ensemble sweep: one lane per excitation frequency, run in chunks with progress and clean interruption.
#pragma once

#include "kernels/kernel_api.hpp"
#include "model/modal_model.hpp"
#include "model/params.hpp"

#include <atomic>
#include <functional>
#include <string>
#include <vector>

namespace vs {

/// What to sweep and how.
struct SweepSpec {
  std::vector<double> omega_star; ///< one lane per entry
  KernelConfig kernel;
  Precision precision = Precision::Double;
  Target target = Target::Best;
  Backend backend = Backend::Cpu;
  int threads = 0; ///< 0: OpenMP default
};

/// The results of a sweep, complete or interrupted (lanes not run carry kLaneNotRun).
struct SweepResult {
  LaneResults lanes;
  int64_t lanes_done = 0;
  bool complete = false;
  double seconds = 0;
};

/// Progress report: lanes finished so far, of total, after `seconds`.
using ProgressFn = std::function<void(int64_t done, int64_t total, double seconds)>;

/// Largest number of lanes of one run (sweep: grid x starts x chain values; map: cells), from the disk a run needs
/// (docs/reliability.md).
inline constexpr double kMaxRunLanes = 1e8;

/// A count as a limit is written: 1e8 for a power of ten, else its digits.
std::string count_text(double n);

/// Parses "MIN:MAX:COUNT" (inclusive, evenly spaced, COUNT <= max_count) into values; throws std::invalid_argument
/// naming `option`.
std::vector<double> parse_omega_grid(const std::string& text, const std::string& option = "--omega",
                                     double max_count = kMaxRunLanes);

/// Parses "a,b,c" into numbers; throws std::invalid_argument naming `option`.
std::vector<double> parse_number_list(const std::string& text, const std::string& option);

/// One lane per omega*: the parameter set's amplitude (constant acceleration, or constant displacement
/// turned into A = e0 omega^2), damping and clearance.
std::vector<LaneSpec> lanes_for(const Params& p, double omega1, const std::vector<double>& omega_star);

/// Runs every lane (from rest, or from `starts`); when `stop` becomes true it stops before the next block of lanes
/// (CPU) or kernel call (GPU), keeping the lanes finished before it (a prefix: lanes_done).
SweepResult run_sweep(const ModalModel& model, const std::vector<LaneSpec>& lanes, const SweepSpec& spec,
                      const std::atomic<bool>& stop, const ProgressFn& progress,
                      const std::vector<LaneStart>* starts = nullptr);

/// Pads the results of an interrupted run to n lanes with lanes marked not run, and sets `complete`.
void pad_not_run(SweepResult& r, int64_t n, int N, const KernelConfig& cfg);

/// Lane c of a results set, as a one-lane results set (append_results puts lanes back together).
LaneResults lane_of(const LaneResults& r, int64_t c, int N, const KernelConfig& cfg);

/// Stepped-sine continuation: `chains` independent chains, each over `steps` frequencies; lane (c, i) is
/// lanes[c * steps + i], and step i of every chain starts from the final state of step i - 1 (visited in
/// ascending omega* for up, descending for down; the first step from its lane's entry of `first`, or rest). One kernel
/// call per step advances all chains together, so the SIMD width is used by the chains. Interrupted, it keeps the
/// steps finished (lanes_done = chains x steps); the lanes of the others are not run.
SweepResult run_continuation(const ModalModel& model, const std::vector<LaneSpec>& lanes, int chains, bool up,
                             const SweepSpec& spec, const std::atomic<bool>& stop, const ProgressFn& progress,
                             const std::vector<LaneStart>* first = nullptr);

} // namespace vs
