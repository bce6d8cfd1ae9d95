// The machine-peak loop instantiated for avx512.
#include "bench/peak_fma.hpp"

namespace vs::bench {

template <class T> double peak_fma_avx512(int64_t rounds) {
  return fma_chains<T, xsimd::avx512f>(rounds);
}

template double peak_fma_avx512<double>(int64_t);
template double peak_fma_avx512<float>(int64_t);

} // namespace vs::bench
