// Entry points of the machine-peak loop compiled once per instruction set (bench/peak_*.cpp).
#pragma once

#include <cstdint>

namespace vs::bench {

/// Independent FMA chains per round: enough to cover FMA latency x issue width on current x86 cores (4 x 2 or 3),
/// few enough to stay in the 16 vector registers of SSE2 / AVX2.
inline constexpr int kPeakChains = 12;

/// kPeakChains x rounds FMAs on SSE2 batches (2 double / 4 float lanes; a mul and an add each).
template <class T> double peak_fma_sse2(int64_t rounds);
/// kPeakChains x rounds FMAs on AVX2+FMA batches (4 double / 8 float lanes).
template <class T> double peak_fma_avx2(int64_t rounds);
/// kPeakChains x rounds FMAs on AVX-512F batches (8 double / 16 float lanes).
template <class T> double peak_fma_avx512(int64_t rounds);

} // namespace vs::bench
