// Per-lane event handling on scalars: rigorous crossing exclusion, root location, T-map switch and impulse.
#pragma once

#include "kernels/kernel_api.hpp"
#include "kernels/kernel_model.hpp"
#include "kernels/lane_block.hpp"

#include <vector>

namespace vs::kernel {

/// sin and cos of the excitation phase 2 pi k / n at the step boundaries k = 0..n (the same for every lane).
template <class T> struct PhaseTable {
  std::vector<T> sin, cos;
  explicit PhaseTable(int steps_per_period);
};

/// Re-does lane l's step k of period m exactly when the batch's cheap test could not rule out a crossing:
/// finds every contact or release inside the step (none is missed: a curvature bound on g excludes crossings,
/// bisection refines where it cannot), switches state through T01 / T10 and records completed impacts.
/// Reads the step-start state from the block's read buffer and writes the step-end state to its write buffer.
template <class T>
void handle_step(const KernelModel<T>& km, LaneBlock<T>& b, int l, int m, int k, bool flip, const PhaseTable<T>& ph,
                 const KernelConfig& cfg);

} // namespace vs::kernel
