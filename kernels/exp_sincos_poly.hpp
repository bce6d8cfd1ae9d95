// exp and sincos of the event code's arguments in SIMD batches without division, one range test each: Cody-Waite
// reduction by ln 2 and pi/2 with exactly multiplied split constants, Taylor polynomials on the reduced interval,
// the power of two and the quadrant taken from the bits of the rounded multiple. Slots with arguments outside the
// range take xsimd's exp and sincos (the reference, kernels/exp_sincos_host.hpp).
#pragma once

#include "kernels/exp_sincos.hpp"
#include "kernels/exp_sincos_host.hpp"
#include "kernels/undefined_operand_warnings.hpp"

#include <xsimd/xsimd.hpp>

#include <cstddef>
#include <cstdint>

namespace vs::kernel {

/// The constants of exp_sincos_poly per precision: reduction splits (hi parts with trailing zero bits, so that the
/// product with any multiple in range is exact), the rounding shift 1.5 2^mantissa, the ranges handled without the
/// fallback and the Taylor coefficients (highest first) of the reduced functions.
template <class T> struct PolyConstants;

template <> struct PolyConstants<double> {
  using Int = int64_t;
  static constexpr int mantissa = 52, bias = 1023;
  static constexpr double shift = 0x1.8p52;
  static constexpr double inv_ln2 = 0x1.71547652b82fep+0, ln2_hi = 0x1.62e42fefa3800p-1, ln2_lo = 0x1.ef35793c76730p-45;
  static constexpr double exp_lo = -708.0, exp_hi = 709.78; ///< multiples -1021 .. 1024: 2^(k-1) normal
  static constexpr double two_over_pi = 0x1.45f306dc9c883p-1;
  static constexpr double pio2_1 = 0x1.921fb54400000p+0, pio2_2 = 0x1.0b4611a600000p-34, pio2_3 = 0x1.3198a2e037073p-69;
  static constexpr double angle_max = 1.0e4; ///< k pio2_1, k pio2_2 exact below 2^20; 1.2 ulp up to here
  static constexpr double exp_small = 0.34, angle_small = 0.78; ///< below: the rounded multiple is 0
  // exp(r) = 1 + r (1 + r / 2 + ... + r^12 / 13!) on |r| <= ln 2 / 2: remainder below 4e-18 relative.
  static constexpr double exp_c[] = {
      1.0 / 6227020800, 1.0 / 479001600, 1.0 / 39916800, 1.0 / 3628800, 1.0 / 362880, 1.0 / 40320, 1.0 / 5040,
      1.0 / 720,        1.0 / 120,       1.0 / 24,       1.0 / 6,       1.0 / 2,      1.0};
  // sin(r) = r + r^3 S(r^2) up to r^15, cos(r) = 1 + r^2 C(r^2) up to r^16 on |r| <= pi / 4: remainders below
  // 5e-17 and 3e-18 absolute.
  static constexpr double sin_c[] = {-1.0 / 1307674368000, 1.0 / 6227020800, -1.0 / 39916800, 1.0 / 362880,
                                     -1.0 / 5040,          1.0 / 120,        -1.0 / 6};
  static constexpr double cos_c[] = {1.0 / 20922789888000, -1.0 / 87178291200, 1.0 / 479001600, -1.0 / 3628800,
                                     1.0 / 40320,          -1.0 / 720,         1.0 / 24,        -1.0 / 2};
};

template <> struct PolyConstants<float> {
  using Int = int32_t;
  static constexpr int mantissa = 23, bias = 127;
  static constexpr float shift = 0x1.8p23f;
  static constexpr float inv_ln2 = 0x1.715476p+0f, ln2_hi = 0x1.62e4p-1f, ln2_lo = 0x1.7f7d1cp-20f;
  static constexpr float exp_lo = -86.5f, exp_hi = 88.72f; ///< multiples -125 .. 128
  static constexpr float two_over_pi = 0x1.45f306p-1f;
  static constexpr float pio2_1 = 0x1.921p+0f, pio2_2 = 0x1.f6ap-13f, pio2_3 = 0x1.110b46p-26f;
  static constexpr float angle_max = 3000.0f;                    ///< quadrant multiples below 2^11
  static constexpr float exp_small = 0.34f, angle_small = 0.78f; ///< below: the rounded multiple is 0
  // exp up to r^7 (remainder below 6e-9 relative), sin up to r^9 and cos up to r^10 (below 3e-9 absolute).
  static constexpr float exp_c[] = {1.0f / 5040, 1.0f / 720, 1.0f / 120, 1.0f / 24, 1.0f / 6, 1.0f / 2, 1.0f};
  static constexpr float sin_c[] = {1.0f / 362880, -1.0f / 5040, 1.0f / 120, -1.0f / 6};
  static constexpr float cos_c[] = {-1.0f / 3628800, 1.0f / 40320, -1.0f / 720, 1.0f / 24, -1.0f / 2};
};

namespace detail {

// c[0] x^(N-1) + ... + c[N-1] by Horner's rule (Estrin's scheme measured slower: the batches are independent, so
// the loop is bound by throughput, not by the chain's latency).
template <class B, class T, size_t N> B poly(const B& x, const T (&c)[N]) {
  B p(c[0]);
#pragma GCC unroll 16
  for (size_t i = 1; i < N; ++i) p = xsimd::fma(p, x, B(c[i]));
  return p;
}

} // namespace detail

VS_UNDEFINED_OPERAND_WARNINGS_OFF
/// exp(r) on the reduced interval |r| <= ln 2 / 2: the polynomial of exp_poly alone.
template <class T, class Arch> inline xsimd::batch<T, Arch> exp_reduced(const xsimd::batch<T, Arch>& r) {
  return xsimd::fma(r, detail::poly(r, PolyConstants<T>::exp_c), xsimd::batch<T, Arch>(T(1)));
}

/// sin(r) into s and cos(r) into c on the reduced interval |r| <= pi / 4: the polynomials of sincos_poly alone.
template <class T, class Arch>
inline void sincos_reduced(const xsimd::batch<T, Arch>& r, xsimd::batch<T, Arch>& s, xsimd::batch<T, Arch>& c) {
  using K = PolyConstants<T>;
  const xsimd::batch<T, Arch> z = r * r;
  s = xsimd::fma(r * z, detail::poly(z, K::sin_c), r);
  c = xsimd::fma(z, detail::poly(z, K::cos_c), xsimd::batch<T, Arch>(T(1)));
}

/// exp(d) for d in [exp_lo, exp_hi]. Reference: libm in long double; allowed error 1.5 ulp of T relative.
template <class T, class Arch> inline xsimd::batch<T, Arch> exp_poly(const xsimd::batch<T, Arch>& d) {
  using K = PolyConstants<T>;
  using B = xsimd::batch<T, Arch>;
  using I = xsimd::batch<typename K::Int, Arch>;
  const B shift(K::shift);
  const B t = xsimd::fma(d, B(K::inv_ln2), shift); // k = round(d / ln 2) in the low bits of t
  const B k = t - shift;
  B r = xsimd::fnma(k, B(K::ln2_hi), d);
  r = xsimd::fnma(k, B(K::ln2_lo), r);
  const B p = exp_reduced<T, Arch>(r);
  const I scale = ((xsimd::bitwise_cast<I>(t) - xsimd::bitwise_cast<I>(shift)) + I(K::bias - 1)) << K::mantissa;
  return (p + p) * xsimd::bitwise_cast<B>(scale); // 2^(k-1) 2 p: one rounding, up to the overflow threshold
}

/// sin(a) into s and cos(a) into c for |a| <= angle_max. Reference: libm in long double; allowed error 1.5 ulp of T
/// of max(|result|, 1/4).
template <class T, class Arch>
inline void sincos_poly(const xsimd::batch<T, Arch>& a, xsimd::batch<T, Arch>& s, xsimd::batch<T, Arch>& c) {
  using K = PolyConstants<T>;
  using B = xsimd::batch<T, Arch>;
  using I = xsimd::batch<typename K::Int, Arch>;
  constexpr int top = 8 * static_cast<int>(sizeof(T)) - 1; // the sign bit
  const B shift(K::shift), one(T(1));
  const B t = xsimd::fma(a, B(K::two_over_pi), shift); // quadrant k = round(a 2 / pi) in the low bits of t
  const B k = t - shift;
  B r = xsimd::fnma(k, B(K::pio2_1), a);
  r = xsimd::fnma(k, B(K::pio2_2), r);
  r = xsimd::fnma(k, B(K::pio2_3), r);
  B sr, cr;
  sincos_reduced<T, Arch>(r, sr, cr);
  const I q = xsimd::bitwise_cast<I>(t);
  const I sign(static_cast<typename K::Int>(typename std::make_unsigned<typename K::Int>::type(1) << top));
  // k odd: sine and cosine swap; bit 1 of k (of k + 1) is the sign of sin (of cos).
  const auto odd = xsimd::bitwise_cast<B>((q << top) | xsimd::bitwise_cast<I>(one)) < B(T(0));
  const B sign_s = xsimd::bitwise_cast<B>((q << (top - 1)) & sign);
  const B sign_c = xsimd::bitwise_cast<B>(((q + I(1)) << (top - 1)) & sign);
  s = xsimd::select(odd, cr, sr) ^ sign_s;
  c = xsimd::select(odd, sr, cr) ^ sign_c;
}

/// exp(d) into e and sin(a), cos(a) into s, c for one batch, any arguments: exp_poly and sincos_poly where they
/// apply, xsimd's exp and sincos in the other slots (outside the range, NaN), so that no slot's result depends on
/// another's argument. A batch whose arguments all reduce to multiple 0 (|d| <= exp_small, |a| <= angle_small: the
/// low modes, the excitation phase over a step) skips the reduction, which would leave them unchanged: the same bits.
template <class T, class Arch>
inline void exp_sincos_poly_batch(const xsimd::batch<T, Arch>& d, const xsimd::batch<T, Arch>& a,
                                  xsimd::batch<T, Arch>& e, xsimd::batch<T, Arch>& s, xsimd::batch<T, Arch>& c) {
  using K = PolyConstants<T>;
  using B = xsimd::batch<T, Arch>;
  const B zero(T(0));
  const auto exp_in = d >= B(K::exp_lo) && d <= B(K::exp_hi);
  if (xsimd::all(xsimd::abs(d) <= B(K::exp_small)))
    e = exp_reduced<T, Arch>(d);
  else if (xsimd::all(exp_in))
    e = exp_poly<T, Arch>(d);
  else
    e = xsimd::select(exp_in, exp_poly<T, Arch>(xsimd::select(exp_in, d, zero)), xsimd::exp(d));
  const auto angle_in = xsimd::abs(a) <= B(K::angle_max);
  if (xsimd::all(xsimd::abs(a) <= B(K::angle_small))) {
    sincos_reduced<T, Arch>(a, s, c);
  } else if (xsimd::all(angle_in)) {
    sincos_poly<T, Arch>(a, s, c);
  } else {
    sincos_poly<T, Arch>(xsimd::select(angle_in, a, zero), s, c);
    const auto [bs, bc] = xsimd::sincos(a);
    s = xsimd::select(angle_in, s, bs), c = xsimd::select(angle_in, c, bc);
  }
}

/// The exp/sincos contract (kernels/exp_sincos_host.hpp) in batches of exp_sincos_poly_batch for instruction set
/// Arch.
template <class T, class Arch> inline void exp_sincos_poly(T* decay, T* angle, int n, T* e, T* s, T* c) {
  using B = xsimd::batch<T, Arch>;
  exp_sincos_rows<T, Arch>(decay, angle, n, e, s, c, [](const B& d, const B& a, B& be, B& bs, B& bc) {
    exp_sincos_poly_batch<T, Arch>(d, a, be, bs, bc);
  });
}
VS_UNDEFINED_OPERAND_WARNINGS_ON

} // namespace vs::kernel
