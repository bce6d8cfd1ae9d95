// Entry points of the block loop compiled once per instruction set (kernels/arch_*.cpp).
#pragma once

#include "kernels/lane_events.hpp"

namespace vs::kernel {

/// Runs one block of lanes with the reference scalar loop (block width 1).
template <class T>
void run_block_scalar(const KernelModel<T>&, LaneBlock<T>&, const KernelConfig&, const PhaseTable<T>&);
/// Runs one block with SSE2 batches (width 2 double, 4 float).
template <class T> void run_block_sse2(const KernelModel<T>&, LaneBlock<T>&, const KernelConfig&, const PhaseTable<T>&);
/// Runs one block with AVX2+FMA batches (width 4 double, 8 float).
template <class T> void run_block_avx2(const KernelModel<T>&, LaneBlock<T>&, const KernelConfig&, const PhaseTable<T>&);
/// Runs one block with AVX-512F batches (width 8 double, 16 float).
template <class T>
void run_block_avx512(const KernelModel<T>&, LaneBlock<T>&, const KernelConfig&, const PhaseTable<T>&);

} // namespace vs::kernel
