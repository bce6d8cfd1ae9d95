// exp and sincos of a lane's modal arguments: the one place where the CPU and the GPU lane code differ.
#pragma once

#include "kernels/vs_hd.hpp"
#include "model/params.hpp"

#include <cmath>

namespace vs::kernel {

/// Mode arrays, plus one slot for the excitation phase, padded to whole AVX-512 float batches.
inline constexpr int kModeSlots = (kMaxModes + 1 + 15) / 16 * 16;

/// Host version (kernels/exp_sincos_host.hpp, inline where nvcc is not compiling): SSE2 batches of T (the x86-64
/// baseline), entries up to the next whole batch computed too and ignored; long double: libm per entry.
template <class T> void exp_sincos_host(T* decay, T* angle, int n, T* e, T* s, T* c);

/// e[i] = exp(decay[i]), s[i] = sin(angle[i]), c[i] = cos(angle[i]) for i < n (arrays of kModeSlots). On the GPU
/// CUDA's double exp and sincos, rounded to T.
template <class T> VS_HD inline void exp_sincos(T* decay, T* angle, int n, T* e, T* s, T* c) {
#ifdef __CUDA_ARCH__
  for (int i = 0; i < n; ++i) {
    double sd, cd;
    ::sincos(static_cast<double>(angle[i]), &sd, &cd);
    e[i] = static_cast<T>(::exp(static_cast<double>(decay[i])));
    s[i] = static_cast<T>(sd);
    c[i] = static_cast<T>(cd);
  }
#else
  exp_sincos_host(decay, angle, n, e, s, c);
#endif
}

} // namespace vs::kernel
