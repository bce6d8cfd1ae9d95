// The event code's exp and sincos on every compiled target, float and double, against long double libm: the SSE2
// reference (kernels/exp_sincos_host.hpp) and each target's exp_sincos_poly (kernels/exp_sincos_poly.hpp). Input range:
// what the event code passes, decay in [-60, 0] and angle in [-400, 400] rad (mode frequency times a step, the
// excitation phase), and for exp_sincos_poly its polynomials' whole range. Allowed error: exp 1.5 ulp of T relative;
// sin and cos 1.5 ulp of T of max(|result|, 1/4) (absolute near their zeros, where the reduced argument's rounding sets
// the error).
#include "kernels/exp_sincos_host.hpp"
#include "kernels/exp_sincos_poly.hpp"
#include "kernels/kernel_api.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

namespace vs::test {
namespace {

template <class T> using Fn = void (*)(T*, T*, int, T*, T*, T*);

// The batch exp/sincos of target t (the scalar target: the reference the others replace).
template <class T> Fn<T> function_of(Target t) {
  switch (t) {
  case Target::SSE2: return &kernel::exp_sincos_sse2<T>;
  case Target::AVX2: return &kernel::exp_sincos_avx2<T>;
  case Target::AVX512: return &kernel::exp_sincos_avx512<T>;
  default: return &kernel::exp_sincos_host<T>;
  }
}

// Largest error in units of T's epsilon over 20000 random arguments, in calls of 1 to kModeSlots - 1 entries
// (so the tails of every batch width are exercised): {exp, sin, cos}. whole_range: a quarter of them over
// exp_sincos_poly's whole polynomial range (the reference's exp overflows early, near 709.4 in double).
template <class T> std::vector<double> max_errors(Fn<T> f, bool whole_range) {
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> dec(-60, 0), ang(-400, 400);
  using K = kernel::PolyConstants<T>;
  std::uniform_real_distribution<double> wide_dec(K::exp_lo, K::exp_hi), wide_ang(-K::angle_max, K::angle_max);
  std::uniform_int_distribution<int> count(1, kernel::kModeSlots - 1);
  std::vector<double> worst(3, 0);
  const long double eps = std::numeric_limits<T>::epsilon();
  for (int done = 0; done < 20000;) {
    const int n = count(rng);
    alignas(64) T decay[kernel::kModeSlots], angle[kernel::kModeSlots], e[kernel::kModeSlots], s[kernel::kModeSlots],
        c[kernel::kModeSlots];
    for (int i = 0; i < n; ++i) {
      // Every fourth argument small (|x| < 1e-3): a Taylor-step-sized offset; every fourth over the whole range of
      // exp_sincos_poly's polynomials.
      const int kind = (done + i) % 4 == 1 && !whole_range ? 2 : (done + i) % 4;
      decay[i] = static_cast<T>(kind == 0 ? dec(rng) * 1e-5 : kind == 1 ? wide_dec(rng) : dec(rng));
      angle[i] = static_cast<T>(kind == 0 ? ang(rng) * 1e-6 : kind == 1 ? wide_ang(rng) : ang(rng));
    }
    f(decay, angle, n, e, s, c);
    for (int i = 0; i < n; ++i) {
      const long double d = decay[i], a = angle[i];
      const long double re = std::exp(d), rs = std::sin(a), rc = std::cos(a);
      worst[0] = std::max(worst[0], static_cast<double>(std::abs(e[i] - re) / (re * eps)));
      worst[1] = std::max(worst[1], static_cast<double>(std::abs(s[i] - rs) / (std::max(std::abs(rs), 0.25L) * eps)));
      worst[2] = std::max(worst[2], static_cast<double>(std::abs(c[i] - rc) / (std::max(std::abs(rc), 0.25L) * eps)));
    }
    done += n;
  }
  return worst;
}

template <class T> void check_every_target(const char* type) {
  for (Target t : available_targets()) {
    const std::vector<double> err = max_errors<T>(function_of<T>(t), t != Target::Scalar);
    EXPECT_LE(err[0], 1.5) << type << " exp on " << target_name(t);
    EXPECT_LE(err[1], 1.5) << type << " sin on " << target_name(t);
    EXPECT_LE(err[2], 1.5) << type << " cos on " << target_name(t);
  }
}

TEST(ExpSincos, DoubleWithinOneAndAHalfUlpOnEveryTarget) {
  check_every_target<double>("double");
}

TEST(ExpSincos, FloatWithinOneAndAHalfUlpOnEveryTarget) {
  check_every_target<float>("float");
}

// Whether x is within 1.5 ulp of T of the long double reference r, relative to max(|r|, floor); NaN where r is
// NaN, exactly r rounded to T where that is 0 or infinite.
template <class T> bool near_reference(T x, long double r, long double floor) {
  if (std::isnan(r)) return std::isnan(x);
  if (static_cast<T>(r) == 0 || std::isinf(static_cast<T>(r))) return x == static_cast<T>(r);
  return std::abs(x - r) <= 1.5L * std::numeric_limits<T>::epsilon() * std::max(std::abs(r), floor);
}

// exp_sincos_poly with arguments outside the polynomial range (their batch takes xsimd's exp or sincos) among
// in-range ones: every result within 1.5 ulp of libm in long double; underflow to 0, overflow to infinity and NaN
// as libm.
template <class T> void check_outside_range(const char* type) {
  constexpr int n = kernel::kModeSlots - 3;
  const T huge_angle = std::is_same_v<T, float> ? T(5000.5) : T(3.0e6), inf = std::numeric_limits<T>::infinity();
  const T low = std::is_same_v<T, float> ? T(-110) : T(-800), high = std::is_same_v<T, float> ? T(89) : T(710);
  const T near_high = std::is_same_v<T, float> ? T(88.5) : T(709.5); // finite, where the reference overflows
  for (Target t : available_targets()) {
    if (t == Target::Scalar) continue; // the reference
    alignas(64) T decay[kernel::kModeSlots], angle[kernel::kModeSlots], e[kernel::kModeSlots], s[kernel::kModeSlots],
        c[kernel::kModeSlots];
    for (int i = 0; i < n; ++i) decay[i] = T(-0.37) * T(i), angle[i] = T(1.9) * T(i) - T(20);
    decay[3] = low, decay[7] = high, decay[8] = near_high, decay[11] = std::numeric_limits<T>::quiet_NaN();
    decay[12] = -inf;
    angle[4] = huge_angle, angle[9] = -huge_angle, angle[13] = std::numeric_limits<T>::quiet_NaN(), angle[14] = inf;
    function_of<T>(t)(decay, angle, n, e, s, c);
    for (int i = 0; i < n; ++i) {
      const long double d = decay[i], a = angle[i];
      EXPECT_TRUE(near_reference(e[i], std::exp(d), 0.0L)) << type << " exp(" << d << ") on " << target_name(t);
      EXPECT_TRUE(near_reference(s[i], std::isinf(a) ? NAN : std::sin(a), 0.25L)) << type << " sin(" << a << ")";
      EXPECT_TRUE(near_reference(c[i], std::isinf(a) ? NAN : std::cos(a), 0.25L)) << type << " cos(" << a << ")";
    }
    EXPECT_EQ(e[3], T(0)) << type << " underflow on " << target_name(t);
    EXPECT_EQ(e[7], inf) << type << " overflow on " << target_name(t);
  }
}

// exp_sincos_poly: every slot's results are those of its own arguments, whatever the other slots hold (an
// out-of-range or NaN neighbour sends only its own slot to the fallback), bit for bit.
template <class T> void check_slots_independent(const char* type) {
  constexpr int n = kernel::kModeSlots - 5;
  const T outside[] = {std::numeric_limits<T>::quiet_NaN(), T(-1e4), T(1e4), std::numeric_limits<T>::infinity()};
  for (Target t : available_targets()) {
    if (t == Target::Scalar) continue;
    alignas(64) T decay[kernel::kModeSlots], angle[kernel::kModeSlots], e[kernel::kModeSlots], s[kernel::kModeSlots],
        c[kernel::kModeSlots], e2[kernel::kModeSlots], s2[kernel::kModeSlots], c2[kernel::kModeSlots];
    for (int i = 0; i < n; ++i) decay[i] = T(-0.013) * T(i), angle[i] = T(0.77) * T(i) - T(9);
    function_of<T>(t)(decay, angle, n, e, s, c);
    for (int j = 0; j < n; j += 7) {
      alignas(64) T d2[kernel::kModeSlots], a2[kernel::kModeSlots];
      std::copy(decay, decay + n, d2), std::copy(angle, angle + n, a2);
      d2[j] = outside[j % 4], a2[j] = outside[(j + 1) % 4] * T(100);
      function_of<T>(t)(d2, a2, n, e2, s2, c2);
      for (int i = 0; i < n; ++i) {
        if (i == j) continue;
        ASSERT_TRUE(e2[i] == e[i] && s2[i] == s[i] && c2[i] == c[i])
            << type << " slot " << i << " with slot " << j << " outside, on " << target_name(t);
      }
    }
  }
}

TEST(ExpSincos, DoubleSlotsIndependentOfEachOther) {
  check_slots_independent<double>("double");
}

TEST(ExpSincos, FloatSlotsIndependentOfEachOther) {
  check_slots_independent<float>("float");
}

// exp_sincos_poly: batches whose arguments all reduce to multiple 0 skip the reduction; their results are those of
// the same arguments in batches that take it (every other slot there holds a large argument), bit for bit.
template <class T> void check_small_batches_as_reduced(const char* type) {
  using K = kernel::PolyConstants<T>;
  constexpr int n = kernel::kModeSlots - 1;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> dec(-K::exp_small, K::exp_small), ang(-K::angle_small, K::angle_small);
  for (Target t : available_targets()) {
    if (t == Target::Scalar) continue;
    for (int round = 0; round < 200; ++round) {
      alignas(64) T decay[kernel::kModeSlots], angle[kernel::kModeSlots], e[kernel::kModeSlots], s[kernel::kModeSlots],
          c[kernel::kModeSlots], d2[kernel::kModeSlots], a2[kernel::kModeSlots], e2[kernel::kModeSlots],
          s2[kernel::kModeSlots], c2[kernel::kModeSlots];
      for (int i = 0; i < n; ++i) {
        // A quarter at the ends of the small range, where a wrong bound would show.
        const bool edge = round % 4 == 0;
        decay[i] = static_cast<T>(edge ? (i % 2 ? 1 : -1) * K::exp_small : dec(rng));
        angle[i] = static_cast<T>(edge ? (i % 3 ? 1 : -1) * K::angle_small : ang(rng));
        d2[i] = i % 2 ? T(-3) - T(i) : decay[i];
        a2[i] = i % 2 ? T(5) + T(i) : angle[i];
      }
      function_of<T>(t)(decay, angle, n, e, s, c);
      function_of<T>(t)(d2, a2, n, e2, s2, c2);
      for (int i = 0; i < n; i += 2)
        ASSERT_TRUE(e2[i] == e[i] && s2[i] == s[i] && c2[i] == c[i])
            << type << " slot " << i << " (" << decay[i] << ", " << angle[i] << ") on " << target_name(t);
    }
  }
}

TEST(ExpSincos, DoubleSmallArgumentsSkipTheReductionBitForBit) {
  check_small_batches_as_reduced<double>("double");
}

TEST(ExpSincos, FloatSmallArgumentsSkipTheReductionBitForBit) {
  check_small_batches_as_reduced<float>("float");
}

TEST(ExpSincos, DoubleOutsideThePolynomialRangeAsLibm) {
  check_outside_range<double>("double");
}

TEST(ExpSincos, FloatOutsideThePolynomialRangeAsLibm) {
  check_outside_range<float>("float");
}

} // namespace
} // namespace vs::test
