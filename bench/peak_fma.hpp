// The machine-peak loop: independent chains of fused multiply-adds on one instruction set's widest batches.
// Included only by the per-architecture translation units (bench/peak_*.cpp), each compiled for its instruction set.
#pragma once

#include "bench/peak_arch.hpp"

#include <xsimd/xsimd.hpp>

#include <cstdint>

namespace vs::bench {

/// Runs `rounds` rounds of kPeakChains independent acc = acc * a + c (one FMA each, or a mul and an add where the
/// instruction set has no FMA) on batch<T, Arch>; returns the sum of the accumulators so that nothing is dropped.
template <class T, class Arch> double fma_chains(int64_t rounds) {
  using B = xsimd::batch<T, Arch>;
  B acc[kPeakChains];
  // Start off the fixed point 1 (a chain that starts there is constant, and the compiler folds it away).
  for (int j = 0; j < kPeakChains; ++j) acc[j] = B(T(2) + T(j) / T(64));
  const B a(T(0.999)), c(T(0.001)); // fixed point 1: no overflow, no denormals
  for (int64_t r = 0; r < rounds; ++r) {
#pragma GCC unroll 32
    for (int j = 0; j < kPeakChains; ++j) acc[j] = xsimd::fma(acc[j], a, c);
  }
  B sum = acc[0];
  for (int j = 1; j < kPeakChains; ++j) sum += acc[j];
  alignas(64) T lanes[B::size];
  sum.store_aligned(lanes); // not xsimd::hadd: xsimd 8.1's float AVX-512 version needs AVX512DQ
  double total = 0;
  for (T x : lanes) total += static_cast<double>(x);
  return total;
}

} // namespace vs::bench
