// The lane tables of LaneBlock::init (kernels/lane_block.cpp) against the same tables built in long double with
// libm: the one-step propagator of every mode, state and lane. Input range: the paper structure with 24 modes per
// state, omega* in [0.3, 4] and damping ratios 0.01 to 0.5. Allowed error: 4 ulp of double (of float, 1 ulp) of each
// entry's natural size, exp(-zeta w h) times (1 + zeta w / w_d), 1 / w_d and w^2 / w_d (at least T's smallest normal
// number: the most damped modes' entries fall below it in float).
#include "kernels/kernel_model.hpp"
#include "kernels/lane_block.hpp"
#include "model/modes.hpp"
#include "model/params.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <type_traits>
#include <vector>

namespace vs::test {
namespace {

std::vector<LaneSpec> table_lanes() {
  std::vector<LaneSpec> lanes;
  const double xis[][2] = {{0.01, 0.05}, {0.01, 0.01}, {0.2, 0.5}};
  for (int i = 0; i < 37; ++i) {
    const double* xi = xis[i % 3];
    lanes.push_back({.omega_star = 0.3 + 3.7 * i / 36.0, .xi0 = xi[0], .xi1 = xi[1]});
  }
  return lanes;
}

// Largest error of T's propagator tables over every entry, in units of T's epsilon times the entry's scale and, for
// double, times 1 + w_d h (the rounding of the angle w_d h to double, which no exp and sincos can undo). The
// reference: the same formulas in long double from the same inputs (T's mode frequencies, the lane's damping and its
// step in double, as init forms them).
template <class T> double worst_table_error(const ModalModel& model, const std::vector<LaneSpec>& lanes) {
  const KernelConfig cfg;
  const int W = static_cast<int>(lanes.size()), n = model.modes;
  const kernel::KernelModel<T> km = kernel::make_kernel_model<T>(model);
  kernel::LaneBlock<T> b;
  b.init(km, lanes.data(), nullptr, W, W, cfg);
  double worst = 0;
  for (int l = 0; l < W; ++l) {
    const double step = 2 * std::numbers::pi / (lanes[l].omega_star * cfg.steps_per_period);
    const long double h = step, xis[2] = {lanes[l].xi0, lanes[l].xi1};
    for (int s = 0; s < 2; ++s)
      for (int i = 0; i < n; ++i) {
        const long double w = static_cast<double>(km.w[s][i]), z = xis[s], zw = z * w, wd = w * std::sqrt(1 - z * z);
        const long double e = std::exp(-zw * h), sn = std::sin(wd * h), cs = std::cos(wd * h);
        const long double want[4] = {e * (cs + zw / wd * sn), e * sn / wd, -e * w * w / wd * sn,
                                     e * (cs - zw / wd * sn)};
        const long double scale[4] = {e * (1 + zw / wd), e / wd, e * w * w / wd, e * (1 + zw / wd)};
        const long double unit = std::numeric_limits<T>::epsilon() * (std::is_same_v<T, double> ? 1 + wd * h : 1);
        for (int r = 0; r < 4; ++r) {
          const long double got = b.phi[s][(static_cast<size_t>(r) * n + i) * W + l];
          const long double size = std::max<long double>(scale[r], std::numeric_limits<T>::min()); // T's denormals
          worst = std::max(worst, static_cast<double>(std::abs(got - want[r]) / (size * unit)));
        }
      }
  }
  return worst;
}

TEST(LaneTables, DoublePropagatorWithinFourUlpOfLongDouble) {
  Params p = paper2007();
  p.modes = 24;
  const ModalModel model = solve_modes(p).modal();
  EXPECT_LE(worst_table_error<double>(model, table_lanes()), 4.0);
}

TEST(LaneTables, FloatPropagatorWithinOneUlpOfLongDouble) {
  Params p = paper2007();
  p.modes = 24;
  const ModalModel model = solve_modes(p).modal();
  EXPECT_LE(worst_table_error<float>(model, table_lanes()), 1.0);
}

} // namespace
} // namespace vs::test
