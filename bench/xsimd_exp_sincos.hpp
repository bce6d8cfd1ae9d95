// xsimd's exp and sincos on the AVX2 and AVX-512 targets (what those targets' event code took before
// exp_sincos_poly), compiled once per instruction set (bench/xsimd_exp_sincos_*.cpp) for BM_ExpSincos.
#pragma once

namespace vs::bench {

/// exp_sincos_batch (kernels/exp_sincos_host.hpp) in AVX2+FMA batches.
template <class T> void xsimd_exp_sincos_avx2(T* decay, T* angle, int n, T* e, T* s, T* c);
/// exp_sincos_batch in AVX-512F batches.
template <class T> void xsimd_exp_sincos_avx512(T* decay, T* angle, int n, T* e, T* s, T* c);

} // namespace vs::bench
