// xsimd's exp and sincos in avx2 batches (bench/xsimd_exp_sincos.hpp).
#include "bench/xsimd_exp_sincos.hpp"
#include "kernels/exp_sincos_host.hpp"

namespace vs::bench {

template <class T> void xsimd_exp_sincos_avx2(T* decay, T* angle, int n, T* e, T* s, T* c) {
  kernel::exp_sincos_batch<T, xsimd::fma3<xsimd::avx2>>(decay, angle, n, e, s, c);
}

template void xsimd_exp_sincos_avx2(float*, float*, int, float*, float*, float*);
template void xsimd_exp_sincos_avx2(double*, double*, int, double*, double*, double*);

} // namespace vs::bench
