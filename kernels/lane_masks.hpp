// Bit masks of a SIMD block's lanes (bit l: lane l) and their conversions to and from xsimd's masks.
#pragma once

#include <xsimd/xsimd.hpp>

#include <bit>
#include <cstdint>
#include <type_traits>

namespace vs::kernel {

/// Lane bit masks of a block of W = batch<T, Arch>::size lanes.
template <class T, class Arch> struct LaneMasks {
  using B = xsimd::batch<T, Arch>;
  using M = xsimd::batch_bool<T, Arch>;
  static constexpr int W = static_cast<int>(B::size);
  /// Whether the instruction set's masks are bit masks (AVX-512's mask registers).
  static constexpr bool kBitMasks = std::is_same_v<Arch, xsimd::avx512f>;

  /// The lanes of bit mask k.
  static M from_bits(uint32_t k) {
    if constexpr (kBitMasks) {
      return M(static_cast<typename M::register_type>(k));
    } else {
      alignas(64) T s[W];
      for (int l = 0; l < W; ++l) s[l] = static_cast<T>(k >> l & 1);
      return B::load_aligned(s) > B(T(0.5));
    }
  }

  /// The bit mask of the lanes of m.
  static uint32_t bits(const M& m) {
    if constexpr (kBitMasks) {
      return static_cast<uint32_t>(m.data);
    } else {
      alignas(64) T s[W];
      xsimd::select(m, B(T(1)), B(T(0))).store_aligned(s);
      uint32_t k = 0;
      for (int l = 0; l < W; ++l) k |= uint32_t{s[l] > T(0.5)} << l;
      return k;
    }
  }

  /// The bit mask of the lanes whose entry of v[0, W) is nonzero.
  static uint32_t nonzero(const int32_t* v) {
#if defined(__AVX512F__)
    if constexpr (kBitMasks && W == 16) {
      const __m512i x = _mm512_loadu_si512(v);
      return _mm512_test_epi32_mask(x, x);
    } else if constexpr (kBitMasks && W == 8) {
      const __m512i x = _mm512_castsi256_si512(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(v)));
      return _mm512_mask_test_epi32_mask(0xFF, x, x);
    }
#endif
    uint32_t k = 0;
    for (int l = 0; l < W; ++l) k |= uint32_t{v[l] != 0} << l;
    return k;
  }
};

/// Calls f(l) for every lane l of bit mask k, in increasing order.
template <class F> void for_each_lane(uint32_t k, F&& f) {
  for (; k != 0; k &= k - 1) f(std::countr_zero(k));
}

} // namespace vs::kernel
