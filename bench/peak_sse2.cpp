// The machine-peak loop instantiated for sse2.
#include "bench/peak_fma.hpp"

namespace vs::bench {

template <class T> double peak_fma_sse2(int64_t rounds) {
  return fma_chains<T, xsimd::sse2>(rounds);
}

template double peak_fma_sse2<double>(int64_t);
template double peak_fma_sse2<float>(int64_t);

} // namespace vs::bench
