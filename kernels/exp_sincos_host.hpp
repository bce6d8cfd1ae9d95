// The host's exp and sincos of a lane's modal arguments (inline, so the CPU kernels keep it in their hot
// loop).
#pragma once

#include "kernels/exp_sincos.hpp"
#include "kernels/undefined_operand_warnings.hpp"

#include <xsimd/xsimd.hpp>

#include <cmath>

namespace vs::kernel {

/// The exp/sincos contract (e = exp(decay), s, c = sin, cos(angle) for i < n) in batches of T for instruction set
/// Arch, one batch at a time through batch_fn(decay, angle, e, s, c); entries up to the next whole batch are computed
/// too and ignored (the arrays hold kModeSlots).
template <class T, class Arch, class F>
inline void exp_sincos_rows(T* decay, T* angle, int n, T* e, T* s, T* c, F&& batch_fn) {
  using B = xsimd::batch<T, Arch>;
  constexpr int w = static_cast<int>(B::size);
  static_assert(kModeSlots % w == 0, "mode slots must be whole batches");
  for (int i = n; i % w != 0; ++i) decay[i] = angle[i] = 0;
  for (int i = 0; i < n; i += w) {
    B be, bs, bc;
    batch_fn(B::load_unaligned(decay + i), B::load_unaligned(angle + i), be, bs, bc);
    be.store_unaligned(e + i);
    bs.store_unaligned(s + i);
    bc.store_unaligned(c + i);
  }
}

VS_UNDEFINED_OPERAND_WARNINGS_OFF
/// exp and sincos of n entries in batches of T for instruction set Arch. Reference: xsimd's exp and sincos, 1-2 ulp
/// of T.
template <class T, class Arch> inline void exp_sincos_batch(T* decay, T* angle, int n, T* e, T* s, T* c) {
  using B = xsimd::batch<T, Arch>;
  exp_sincos_rows<T, Arch>(decay, angle, n, e, s, c, [](const B& d, const B& a, B& be, B& bs, B& bc) {
    be = xsimd::exp(d);
    const auto [x, y] = xsimd::sincos(a);
    bs = x, bc = y;
  });
}
VS_UNDEFINED_OPERAND_WARNINGS_ON

template <class T> inline void exp_sincos_host(T* decay, T* angle, int n, T* e, T* s, T* c) {
  if constexpr (sizeof(T) > sizeof(double)) { // the long double reference: libm at full precision
    for (int i = 0; i < n; ++i) e[i] = std::exp(decay[i]), s[i] = std::sin(angle[i]), c[i] = std::cos(angle[i]);
  } else {
    exp_sincos_batch<T, xsimd::sse2>(decay, angle, n, e, s, c);
  }
}

/// exp_sincos_poly (kernels/exp_sincos_poly.hpp) in SSE2 batches (kernels/exp_sincos_sse2.cpp).
template <class T> void exp_sincos_sse2(T* decay, T* angle, int n, T* e, T* s, T* c);
/// exp_sincos_poly in AVX2+FMA batches (kernels/exp_sincos_avx2.cpp, compiled for that instruction set).
template <class T> void exp_sincos_avx2(T* decay, T* angle, int n, T* e, T* s, T* c);
/// exp_sincos_poly in AVX-512F batches (kernels/exp_sincos_avx512.cpp, compiled for that instruction set).
template <class T> void exp_sincos_avx512(T* decay, T* angle, int n, T* e, T* s, T* c);

} // namespace vs::kernel
