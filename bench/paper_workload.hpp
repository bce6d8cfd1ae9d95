// The benchmarked workload: the paper preset's modal model at N modes and an even omega* sweep over it.
#pragma once

#include "kernels/kernel_api.hpp"
#include "model/modal_model.hpp"

#include <vector>

namespace vs::bench {

/// Lowest and highest omega* of the benchmarked sweep.
inline constexpr double kOmegaMin = 0.5, kOmegaMax = 3.5;

/// Modal model of paper2007() with `modes` modes per state (solved on first use, then cached).
const ModalModel& paper_model(int modes);

/// `count` lanes of the paper preset with omega* evenly spread over [kOmegaMin, kOmegaMax].
std::vector<LaneSpec> paper_lanes(const ModalModel& model, int count);

/// Kernel settings of a benchmark run: `periods` excitation periods, half transient and half recorded, all N modes
/// propagated.
KernelConfig sweep_config(int periods);

/// Periods a sweep of `lanes` lanes with `modes` modes runs: 40 (20 + 20) up to 4096 lanes at 8 modes, fewer beyond
/// (cost grows with lanes x modes) so that one run stays near a second, but at least 10: the first periods from rest
/// cost several times a steady one (every mode is excited, so the detector's curvature bound is loose).
int periods_for(int lanes, int modes);

} // namespace vs::bench
