// The event detector's exclusion bounds (kernels/lane_event_code.hpp, kernels/lane_state.hpp): cubic_max against
// dense sampling of the polynomial, single_crossing against dense sampling of sinusoid sums, and the per-lane bounds
// on |f''| and |f'''| (curvature, jerk) against the exact free trajectory of paper-model lanes, sampled densely over
// several steps.
#include "kernels/kernel_model.hpp"
#include "kernels/lane_block.hpp"
#include "kernels/lane_event_code.hpp"
#include "kernels/lane_events.hpp"
#include "model/modes.hpp"
#include "model/params.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

namespace vs::test {
namespace {

// Largest of p over 20001 evenly spaced points of [0, len].
double sampled_max(double c0, double c1, double c2, double c3, double len) {
  double best = -INFINITY;
  for (int k = 0; k <= 20000; ++k) {
    const double t = len * k / 20000;
    best = std::max(best, c0 + t * (c1 + t * (c2 + t * c3)));
  }
  return best;
}

TEST(EventBounds, CubicMaxIsTheMaximumOverTheInterval) {
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int trial = 0; trial < 2000; ++trial) {
    const double c0 = u(rng), c1 = u(rng) * 10, c3 = trial % 5 == 0 ? 0.0 : std::abs(u(rng)) * 100;
    // Every fourth: a turning point close to t = 0 with a large c2 (the cancellation-prone root).
    const double c2 = trial % 4 == 0 ? -1e4 * std::abs(u(rng)) : u(rng) * 30, len = 0.05 + std::abs(u(rng));
    const double got = kernel::detail::cubic_max(c0, c1, c2, c3, len);
    const double ref = sampled_max(c0, c1, c2, c3, len);
    const double scale = std::abs(c0) + std::abs(c1) * len + std::abs(c2) * len * len + c3 * len * len * len;
    EXPECT_GE(got, ref - 1e-13 * scale) << trial; // never below the true maximum
    // Above it at most by what the sampling can miss near a maximum: |p''| (len / 20000)^2 / 8.
    EXPECT_LE(got, ref + (2 * std::abs(c2) + 6 * c3 * len) * (len / 2e4) * (len / 2e4) + 1e-13 * scale) << trial;
  }
}

// Lanes of the paper model at rest (S0) and, for c < 0, preloaded (S1): the bounds from refresh_bound hold along the
// exact free trajectory over 3 steps, sampled at 3000 points: |f''| <= curvature, |f'''| <= jerk.
TEST(EventBounds, CurvatureAndJerkBoundTheExactTrajectory) {
  const ModalModel model = solve_modes(paper2007()).modal();
  const kernel::KernelModel<double> km = kernel::make_kernel_model<double>(model);
  const kernel::PhaseTable<double> ph(32);
  KernelConfig cfg;
  std::vector<LaneSpec> lanes;
  for (double om : {0.6, 1.3, 2.2, 3.4}) lanes.push_back(LaneSpec{.omega_star = om});
  lanes.push_back(LaneSpec{.omega_star = 1.7, .c = -1e-5});
  const int W = static_cast<int>(lanes.size());
  kernel::LaneBlock<double> b;
  b.init(km, lanes.data(), nullptr, W, W, cfg);
  const kernel::LaneView<double> v = b.view();
  const kernel::ModalView<double> mv = km.view();
  int checked = 0;
  for (int l = 0; l < W; ++l) {
    const int s = b.state[l];
    EXPECT_EQ(s, l == W - 1 ? 1 : 0);
    const kernel::detail::EventLane<double> lv{mv, v, l, W, km.n, ph.sin[0], ph.cos[0], ph.sin[1], ph.cos[1]};
    kernel::detail::LaneState<double> o, at;
    for (int i = 0; i < km.n; ++i) o.x[i] = b.xa[i * W + l], o.v[i] = b.va[i * W + l];
    o.s = 0;
    double max_dd = 0, max_ddd = 0;
    for (int k = 1; k <= 3000; ++k) {
      const double t = 3 * b.h[l] * k / 3000;
      const auto p = lv.evaluate(o, t, &at);
      const double sp = at.sp, cp = at.cp; // the excitation phase at t
      const double om = b.omega[l], z = b.xi[s][l];
      double ddd = -om * om * om * (b.gs[s][l] * cp - b.gc[s][l] * sp); // the forcing's third derivative
      for (int i = 0; i < km.n; ++i) {
        const double w = km.w[s][i], a = -2 * z * w * at.v[i] - w * w * at.x[i];
        ddd += km.psi[s][i] * (-2 * z * w * a - w * w * at.v[i]);
      }
      max_dd = std::max(max_dd, std::abs(p.dd));
      max_ddd = std::max(max_ddd, std::abs(ddd));
    }
    EXPECT_LE(max_dd, b.curvature[l]) << "lane " << l;
    EXPECT_LE(max_ddd, b.jerk[l]) << "lane " << l;
    // Not vacuous: the bounds are within a small factor of what the trajectory reaches.
    EXPECT_GT(max_dd, 0.05 * b.curvature[l]) << "lane " << l;
    EXPECT_GT(max_ddd, 0.01 * b.jerk[l]) << "lane " << l;
    ++checked;
  }
  EXPECT_EQ(checked, W);
}

// single_crossing on random sums of three sinusoids (|f'''| <= J = sum |a| w^3) over random intervals whose ends
// straddle zero: wherever it answers yes, dense sampling finds exactly one upward crossing; it answers yes on many
// intervals where the endpoint-slope test (f' > 0 at both ends and f'_a + f'_b > M len) cannot decide.
TEST(EventBounds, SingleCrossingHoldsAgainstDenseSampling) {
  std::mt19937_64 rng(2024);
  std::uniform_real_distribution<double> u(-1, 1);
  int accepted = 0, beyond_slope_test = 0, straddling = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    double a[3], w[3], p[3], J = 0, M = 0;
    for (int j = 0; j < 3; ++j) {
      a[j] = u(rng), w[j] = 1 + 9 * std::abs(u(rng)), p[j] = 3 * u(rng);
      J += std::abs(a[j]) * w[j] * w[j] * w[j], M += std::abs(a[j]) * w[j] * w[j];
    }
    auto sample = [&](double t) {
      kernel::detail::Sample<double> s{t, 0, 0, 0};
      for (int j = 0; j < 3; ++j) {
        const double ph = w[j] * t + p[j];
        s.f += a[j] * std::sin(ph), s.d += a[j] * w[j] * std::cos(ph), s.dd -= a[j] * w[j] * w[j] * std::sin(ph);
      }
      return s;
    };
    const double t0 = 5 * u(rng), len = 0.02 + 1.5 * std::abs(u(rng));
    const auto lo = sample(t0), hi = sample(t0 + len);
    if (!(lo.f <= 0 && hi.f > 0)) continue;
    ++straddling;
    if (!kernel::detail::single_crossing(lo, hi, J)) continue;
    ++accepted;
    beyond_slope_test += !(lo.d > 0 && hi.d > 0 && lo.d + hi.d > M * len);
    int upward = 0;
    double prev = lo.f;
    for (int k = 1; k <= 20000; ++k) {
      const double f = sample(t0 + len * k / 20000).f;
      upward += prev <= 0 && f > 0;
      prev = f;
    }
    EXPECT_EQ(upward, 1) << trial;
  }
  EXPECT_GT(straddling, 2000);
  EXPECT_GT(accepted, straddling / 10);
  EXPECT_GT(beyond_slope_test, accepted / 10);
}

} // namespace
} // namespace vs::test
