// Per-lane results of a finished block, copied into the run's LaneResults (every field but the impacts).
#pragma once

#include "kernels/kernel_api.hpp"
#include "kernels/lane_block.hpp"

namespace vs::kernel {

/// Sizes every per-lane field of `out` for n lanes of N modes (impacts and offsets untouched).
void size_results(LaneResults& out, int n, int N, const KernelConfig& cfg);

/// Lanes [from, n) of `out` as not run: status kLaneNotRun, every other per-lane field as size_results leaves it.
void mark_not_run(LaneResults& out, int from, int N, const KernelConfig& cfg);

/// Copies lane l of a finished block (final state in the A buffers) to lane `dst` of `out`, impacts excepted.
template <class T> void collect_lane(LaneBlock<T>& b, int l, int dst, int N, const KernelConfig& cfg, LaneResults& out);

} // namespace vs::kernel
