// The machine-peak loop instantiated for avx2.
#include "bench/peak_fma.hpp"

namespace vs::bench {

template <class T> double peak_fma_avx2(int64_t rounds) {
  return fma_chains<T, xsimd::fma3<xsimd::avx2>>(rounds);
}

template double peak_fma_avx2<double>(int64_t);
template double peak_fma_avx2<float>(int64_t);

} // namespace vs::bench
