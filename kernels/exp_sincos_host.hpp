// The host's exp and sincos of a lane's modal arguments (inline, so the CPU kernels keep it in their hot loop).
#pragma once

#include "kernels/exp_sincos.hpp"

#include <xsimd/xsimd.hpp>

#include <cmath>

namespace vs::kernel {

template <class T> inline void exp_sincos_host(T* decay, T* angle, int n, T* e, T* s, T* c) {
  if constexpr (sizeof(T) > sizeof(double)) { // the long double reference: libm at full precision
    for (int i = 0; i < n; ++i) e[i] = std::exp(decay[i]), s[i] = std::sin(angle[i]), c[i] = std::cos(angle[i]);
    return;
  }
  using B = xsimd::batch<double, xsimd::sse2>;
  constexpr int w = static_cast<int>(B::size);
  for (int i = n; i % w != 0; ++i) decay[i] = angle[i] = 0;
  for (int i = 0; i < n; i += w) {
    alignas(16) double d[w], a[w], eo[w], so[w], co[w];
    for (int k = 0; k < w; ++k) d[k] = decay[i + k], a[k] = angle[i + k];
    xsimd::exp(B::load_aligned(d)).store_aligned(eo);
    const auto [bs, bc] = xsimd::sincos(B::load_aligned(a));
    bs.store_aligned(so);
    bc.store_aligned(co);
    for (int k = 0; k < w; ++k)
      e[i + k] = static_cast<T>(eo[k]), s[i + k] = static_cast<T>(so[k]), c[i + k] = static_cast<T>(co[k]);
  }
}

} // namespace vs::kernel
