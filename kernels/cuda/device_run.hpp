// The host side's entry to the device code (kernels/cuda/lane_kernel.cu, compiled by nvcc).
#pragma once

#include "kernels/kernel_api.hpp"
#include "kernels/lane_view.hpp"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace vs::kernel {

/// Copies the lanes of `host` (tables set up, impacts not allocated) to device structure-of-arrays buffers, runs
/// every lane's whole trajectory in one launch (one thread per lane) and copies back: the final state into host.xa /
/// host.va, state, status, switches, approach; the impacts in CSR layout (offsets[0] = 0, W + 1 entries).
/// Returns the kernel's time in seconds. Throws std::runtime_error naming the failed CUDA call.
template <class T>
double device_run(const LaneView<T>& host, const ModalView<T>& km, const PhaseView<T>& ph, const KernelConfig& cfg,
                  std::vector<int64_t>& offsets, std::vector<ImpactRecord>& impacts);

/// Device bytes one lane of n modes needs at a recording capacity (what device_run allocates per lane).
size_t device_bytes_per_lane(size_t value_size, int n, int capacity);

/// Free memory of the current device in bytes.
size_t device_free_bytes();

} // namespace vs::kernel
