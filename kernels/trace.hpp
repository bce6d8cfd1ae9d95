// One lane's time history, sampled on the kernel's own grid, with its exact switch times.
#pragma once

#include "kernels/kernel_api.hpp"
#include "model/modal_model.hpp"

#include <vector>

namespace vs {

/// Samples of one lane (all nondimensional): t*, centroid y* and rotation relative to the base, gap g / L,
/// state, base displacement e* = e / L and the modal coordinates eta (sample-major, N per sample).
struct Trace {
  std::vector<double> time_star, y_star, theta, gap_star, base_star;
  std::vector<int32_t> state;
  std::vector<double> eta, eta_dot; ///< [sample * N + i], in the sample's own state basis
  std::vector<double> switch_time_star;
  std::vector<int32_t> switch_to;
  LaneResults impacts;
};

/// Runs one lane on the scalar reference path for transient + record periods, sampling every
/// 1 / cfg.steps_per_period of a period during the recorded periods.
Trace run_trace(const ModalModel& model, const LaneSpec& lane, const KernelConfig& cfg);

} // namespace vs
