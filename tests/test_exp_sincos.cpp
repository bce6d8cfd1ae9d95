// The event code's exp and sincos (kernels/exp_sincos_host.hpp) on every compiled target, float and double,
// against long double libm. Input range: what the event code passes, decay in [-60, 0] and angle in [-400,
// 400] rad (mode frequency times a step, the excitation phase). Allowed error: exp 1.5 ulp of T relative; sin
// and cos 1.5 ulp of T of max(|result|, 1/4) (absolute near their zeros, where the reduced argument's
// rounding sets the error).
#include "kernels/exp_sincos_host.hpp"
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

// The batch exp/sincos of target t (SSE2 for the scalar and SSE2 targets: the reference the others replace).
template <class T> Fn<T> function_of(Target t) {
  switch (t) {
  case Target::AVX2: return &kernel::exp_sincos_avx2<T>;
  case Target::AVX512: return &kernel::exp_sincos_avx512<T>;
  default: return &kernel::exp_sincos_host<T>;
  }
}

// Largest error in units of T's epsilon over 20000 random arguments, in calls of 1 to kModeSlots - 1 entries
// (so the tails of every batch width are exercised): {exp, sin, cos}.
template <class T> std::vector<double> max_errors(Fn<T> f) {
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> dec(-60, 0), ang(-400, 400);
  std::uniform_int_distribution<int> count(1, kernel::kModeSlots - 1);
  std::vector<double> worst(3, 0);
  const long double eps = std::numeric_limits<T>::epsilon();
  for (int done = 0; done < 20000;) {
    const int n = count(rng);
    alignas(64) T decay[kernel::kModeSlots], angle[kernel::kModeSlots], e[kernel::kModeSlots], s[kernel::kModeSlots],
        c[kernel::kModeSlots];
    for (int i = 0; i < n; ++i) {
      // Every fourth argument small (|x| < 1e-3): a Taylor-step-sized offset.
      const bool small = (done + i) % 4 == 0;
      decay[i] = static_cast<T>(small ? dec(rng) * 1e-5 : dec(rng));
      angle[i] = static_cast<T>(small ? ang(rng) * 1e-6 : ang(rng));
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
    const std::vector<double> err = max_errors<T>(function_of<T>(t));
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

} // namespace
} // namespace vs::test
