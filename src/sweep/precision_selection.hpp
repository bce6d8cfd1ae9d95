// `--precision auto`: float where a sampled float-against-double comparison shows the requested impulse accuracy
// is met, double elsewhere (chaotic or ill-conditioned lanes), decided per block of consecutive lanes: one float
// SIMD batch of the target (a whole number of double batches).
#pragma once

#include "kernels/kernel_api.hpp"
#include "model/modal_model.hpp"
#include "sweep/analysis.hpp"
#include "sweep/sweep.hpp"

#include <atomic>
#include <vector>

namespace vs {

/// Knobs of the automatic precision (docs/model-selection.md).
struct PrecisionSelectionConfig {
  double accuracy = 1e-4; ///< relative impulse accuracy asked for (lane_impulse_error against double)
  double margin = 0.1;    ///< a block's sample must meet margin * accuracy, as must its neighbours' samples
  /// After the float pass, a float lane whose recorded impulses do not repeat to 10 x accuracy with a cycle of
  /// at most 32 impacts sends its block to double. When the kernel also runs the analysis ingredients (tangents and
  /// strobe ring): float lanes whose Benettin exponent is chaotic, that repeat with no period <= pmax, or whose period
  /// changes when the repeat tolerance is loosened 100 times send their block to double.
  AnalysisConfig analysis;
};

/// What was decided and why.
struct PrecisionSelection {
  int block = 0; ///< lanes per block
  double accuracy = 0, margin = 0;
  std::vector<int32_t> lane_float;  ///< per lane: 1 computed in float, 0 in double
  std::vector<int64_t> sample_lane; ///< per block: the lane run in both precisions
  std::vector<double> sample_error; ///< per block: the sample's float error (inf: impacts or status differ)
  std::vector<int32_t> block_float; ///< per block: 1 float
  int64_t blocks_forced = 0;        ///< float blocks sent back to double by the repeat or the analysis rule
};

/// max_k |I*_k(a) - I*_k(b)| / max_k |I*_k(b)| over the recorded impacts of lane la of a and lane lb of b;
/// infinite when the statuses or the numbers of impacts differ or a lane failed; 0 when neither has impacts.
double lane_impulse_error(const LaneResults& a, size_t la, const LaneResults& b, size_t lb);

/// Runs every lane like run_sweep, each block in float or double: first the middle lane of each block runs in
/// both as a probe; a block is float when its sample's error and those of the neighbouring blocks' samples are
/// all <= margin * accuracy (and the repeat and analysis rules find no unsafe lane in it). Double blocks give the
/// all-double results. Lanes not run after an interruption keep run_sweep's prefix rule.
SweepResult run_sweep_auto_precision(const ModalModel& model, const std::vector<LaneSpec>& lanes, const SweepSpec& spec,
                                     const PrecisionSelectionConfig& cfg, const std::atomic<bool>& stop,
                                     const ProgressFn& progress, const std::vector<LaneStart>* starts,
                                     PrecisionSelection& sel);

} // namespace vs
