// Floating-point operations of the kernel's propagate-and-detect loop, counted from kernels/batch_kernel.hpp.
#pragma once

namespace vs::bench {

/// Flops per lane and step of run_block's vector loop for n modes and nt tangent vectors (fma = 2, mul = add = 1;
/// docs/performance.md, "Flop count"): 8 per mode, 6 per mode and tangent, 9 per step for the gap and its test.
constexpr double flops_per_lane_step(int n, int nt = 0) {
  return 8.0 * n + 6.0 * n * nt + 9.0;
}

} // namespace vs::bench
