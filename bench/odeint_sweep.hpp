// The baseline a user would write instead of the kernel, as the benchmarks run it: every lane of a sweep through
// Boost.Odeint's dense-output Dormand-Prince with bisection event location (tests/support/odeint_oracle.cpp).
#pragma once

#include "kernels/kernel_api.hpp"
#include "model/modal_model.hpp"

#include <vector>

namespace vs::bench {

/// Lanes and periods of every odeint benchmark (omega* spread as in BM_Sweep) and the modes of the model.
inline constexpr int kOdeintLanes = 32, kOdeintPeriods = 40, kOdeintModes = 8;

/// Every lane's recorded impacts, lane by lane.
using Impacts = std::vector<std::vector<ImpactRecord>>;

/// Every lane through odeint at tolerance tol (absolute and relative), lanes spread over the current OpenMP threads.
Impacts odeint_sweep(const ModalModel& model, const std::vector<LaneSpec>& lanes, const KernelConfig& cfg, double tol);

} // namespace vs::bench
