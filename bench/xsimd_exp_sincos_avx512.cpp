// xsimd's exp and sincos in avx512 batches (bench/xsimd_exp_sincos.hpp).
#include "bench/xsimd_exp_sincos.hpp"
#include "kernels/exp_sincos_host.hpp"

namespace vs::bench {

template <class T> void xsimd_exp_sincos_avx512(T* decay, T* angle, int n, T* e, T* s, T* c) {
  kernel::exp_sincos_batch<T, xsimd::avx512f>(decay, angle, n, e, s, c);
}

template void xsimd_exp_sincos_avx512(float*, float*, int, float*, float*, float*);
template void xsimd_exp_sincos_avx512(double*, double*, int, double*, double*, double*);

} // namespace vs::bench
