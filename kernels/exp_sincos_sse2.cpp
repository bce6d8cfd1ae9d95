// The event code's exp and sincos (kernels/exp_sincos_poly.hpp) in sse2 batches, for lanes that run on the sse2
// target.
#include "kernels/exp_sincos_host.hpp"
#include "kernels/exp_sincos_poly.hpp"

namespace vs::kernel {

template <class T> void exp_sincos_sse2(T* decay, T* angle, int n, T* e, T* s, T* c) {
  exp_sincos_poly<T, xsimd::sse2>(decay, angle, n, e, s, c);
}

template void exp_sincos_sse2(float*, float*, int, float*, float*, float*);
template void exp_sincos_sse2(double*, double*, int, double*, double*, double*);

} // namespace vs::kernel
