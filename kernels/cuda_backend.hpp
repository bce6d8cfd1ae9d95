// The CUDA backend's interface: one lane per GPU thread through the shared per-lane code (docs/gpu.md). Declared in
// every build; without CUDA support the functions report it.
#pragma once

#include "kernels/kernel_api.hpp"

#include <string>
#include <vector>

namespace vs {

/// Timing of one GPU run, for benchmarks.
struct GpuRunStats {
  double kernel_seconds = 0; ///< the lane kernels alone (CUDA events), summed over launches
  double total_seconds = 0;  ///< the whole call: host tables, transfers, kernels, results
};

/// Whether this build has the CUDA backend (VIBROSWEEP_CUDA).
bool cuda_built();

/// Empty when a CUDA device is usable; otherwise why not (no CUDA support built, no device, driver error).
std::string cuda_unavailable();

/// Name of the CUDA device the backend runs on ("" when none is usable).
std::string cuda_device_name();

/// run_lanes on the GPU: the same results as the scalar CPU path (impact counts exactly, values to rounding of the
/// device's exp and sincos). Double or Float only, without tangents or stroboscopic states (std::invalid_argument);
/// std::runtime_error when no device is usable or a CUDA call fails.
void run_lanes_cuda(const ModalModel& model, const std::vector<LaneSpec>& lanes, const KernelConfig& cfg,
                    Precision precision, LaneResults& out, const std::vector<LaneStart>* starts = nullptr,
                    GpuRunStats* stats = nullptr);

} // namespace vs
