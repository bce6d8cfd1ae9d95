// The event code's exp and sincos (kernels/exp_sincos_poly.hpp) in avx512 batches, for lanes that run on the avx512
// target.
#include "kernels/exp_sincos_host.hpp"
#include "kernels/exp_sincos_poly.hpp"

namespace vs::kernel {

template <class T> void exp_sincos_avx512(T* decay, T* angle, int n, T* e, T* s, T* c) {
  exp_sincos_poly<T, xsimd::avx512f>(decay, angle, n, e, s, c);
}

template void exp_sincos_avx512(float*, float*, int, float*, float*, float*);
template void exp_sincos_avx512(double*, double*, int, double*, double*, double*);

} // namespace vs::kernel
