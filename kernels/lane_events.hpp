// The per-lane event handler as compiled for the CPU (one translation unit without FMA contraction, called by every
// instruction set's block loop), and the excitation phase table.
#pragma once

#include "kernels/kernel_api.hpp"
#include "kernels/kernel_model.hpp"
#include "kernels/lane_block.hpp"
#include "kernels/lane_view.hpp"

#include <vector>

namespace vs::kernel {

/// sin and cos of the excitation phase 2 pi k / n at the step boundaries k = 0..n (the same for every lane).
template <class T> struct PhaseTable {
  std::vector<T> sin, cos;
  explicit PhaseTable(int steps_per_period);
  PhaseView<T> view() const { return {sin.data(), cos.data()}; } ///< raw-pointer view for the per-lane code
};

/// handle_lane_step (kernels/lane_event_code.hpp) for lane l of a CPU block.
template <class T>
void handle_step(const ModalView<T>& km, const LaneView<T>& b, const PhaseView<T>& ph, int l, int m, int k, bool flip,
                 const KernelConfig& cfg);

} // namespace vs::kernel
