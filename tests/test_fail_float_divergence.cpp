// Where methods fail, long runs and chaos: float lanes against double lanes started from the same settled state.
// On a periodic (attracting) orbit the difference stays at float rounding; on the chaotic lane of Fig. 11-12 it grows
// exponentially to the size of the attractor, which is why the CLI warns when float is asked for a chaotic band.
#include "kernels/kernel_api.hpp"
#include "model/modes.hpp"
#include "model/params.hpp"
#include "support/cli_runner.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace vs::test {
namespace {

constexpr int kSettle = 500, kPeriods = 300;

// Paper k* = 3e5 (k = 3.99e7 N/m) with xi = 1%/5%, N = 8: P-1 at omega* 2.50, chaotic at 2.70.
ModalModel stiff_model() {
  Params p = paper2007();
  p.modes = 8;
  p.contact.k = 3.99e7;
  p.damping.xi1 = 0.05;
  return solve_modes(p).modal();
}

// Energy norm sum w_i^2 (a_i - b_i)^2 + (a'_i - b'_i)^2 of two stroboscopic states of contact state s.
double distance(const ModalModel& m, int s, const double* a, const double* b) {
  double sum = 0;
  for (int i = 0; i < m.modes; ++i) {
    const double w = m.state[s].omega[i] / m.omega1, d = a[i] - b[i], v = a[m.modes + i] - b[m.modes + i];
    sum += w * w * d * d + v * v;
  }
  return std::sqrt(sum);
}

// Per period, |z_float - z_double| / max |z_double| of the stroboscopic states over kPeriods periods from the
// double lane's state after kSettle periods (1 where the two are in different contact states).
std::vector<double> divergence(const ModalModel& m, double omega) {
  const std::vector<LaneSpec> lane{LaneSpec{.omega_star = omega, .xi1 = 0.05}};
  KernelConfig settle;
  settle.transient = kSettle;
  settle.record = 0;
  LaneResults r0;
  run_lanes(m, lane, settle, Precision::Double, Target::Scalar, r0);
  const std::vector<LaneStart> start{LaneStart{r0.final_state[0], r0.final_eta, r0.final_eta_dot}};
  KernelConfig cfg;
  cfg.transient = 0;
  cfg.record = kPeriods;
  cfg.strobe = kPeriods;
  LaneResults d, f;
  run_lanes(m, lane, cfg, Precision::Double, Target::Scalar, d, &start);
  run_lanes(m, lane, cfg, Precision::Float, Target::Scalar, f, &start);
  EXPECT_EQ(d.status[0], kLaneOk);
  EXPECT_EQ(f.status[0], kLaneOk);
  const int n2 = 2 * m.modes;
  const std::vector<double> zero(n2, 0.0);
  double scale = 0;
  for (int k = 0; k < kPeriods; ++k)
    scale = std::max(scale, distance(m, d.strobe_state[k], d.strobe.data() + k * n2, zero.data()));
  std::vector<double> out;
  for (int k = 0; k < kPeriods; ++k)
    out.push_back(d.strobe_state[k] != f.strobe_state[k]
                      ? 1.0
                      : distance(m, d.strobe_state[k], d.strobe.data() + k * n2, f.strobe.data() + k * n2) / scale);
  return out;
}

TEST(FailFloatDivergence, PeriodicLaneStaysAtFloatRounding) {
  const std::vector<double> e = divergence(stiff_model(), 2.50);
  const double worst = *std::max_element(e.begin(), e.end());
  std::printf("[float] omega* 2.50 (P-1): largest relative difference over %d periods %.2e\n", kPeriods, worst);
  EXPECT_LT(worst, 1e-5);
  EXPECT_GT(worst, 1e-9); // the lanes did run in different precisions
}

TEST(FailFloatDivergence, ChaoticLaneDivergesExponentially) {
  const std::vector<double> e = divergence(stiff_model(), 2.70);
  // Periods at which the difference first exceeds 1e-5, 1e-3 and 1e-1: it starts at float rounding, then each
  // factor 100 takes a similar number of periods (exponential growth), and it reaches the attractor's size.
  auto first_above = [&](double level) {
    return static_cast<int>(std::find_if(e.begin(), e.end(), [&](double x) { return x > level; }) - e.begin());
  };
  const int a = first_above(1e-5), b = first_above(1e-3), c = first_above(1e-1);
  std::printf("[float] omega* 2.70 (chaotic): first above 1e-5 / 1e-3 / 1e-1 after %d / %d / %d periods\n", a + 1,
              b + 1, c + 1);
  EXPECT_LT(e.front(), 1e-5);
  ASSERT_LT(c, kPeriods) << "never reached 0.1";
  EXPECT_LT(a, b);
  EXPECT_LT(b, c);
  EXPECT_LT(c - b, 3 * (b - a) + 5);
  EXPECT_LT(b - a, 3 * (c - b) + 5);
}

// Runs `sweep --analyze` of the stiff set on the given lanes and precision; returns the run.
RunResult analyzed_sweep(const ScratchDir& dir, const std::string& omegas, const std::string& precision) {
  return run_cli({"sweep", "--preset", "paper2007", "--set", "contact.k=3.99e7", "--set", "damping.xi1=0.05",
                  "--omega-list", omegas, "--transient", "500", "--record", "400", "--analyze", "--precision",
                  precision, "--out", dir.file("s.h5"), "--quiet"});
}

TEST(FailFloatDivergence, CliWarnsForFloatOnChaoticLanesOnly) {
  const ScratchDir dir;
  const std::string warning = "chaotic; in float their trajectories leave the double ones";
  const RunResult chaotic_float = analyzed_sweep(dir, "2.5,2.7", "float");
  ASSERT_TRUE(chaotic_float.ok()) << chaotic_float;
  EXPECT_NE(chaotic_float.err.find("warning: 1 lanes are " + warning), std::string::npos) << chaotic_float;
  const RunResult chaotic_double = analyzed_sweep(dir, "2.5,2.7", "double");
  ASSERT_TRUE(chaotic_double.ok()) << chaotic_double;
  EXPECT_EQ(chaotic_double.err.find("warning"), std::string::npos) << chaotic_double;
  const RunResult periodic_float = analyzed_sweep(dir, "2.5", "float");
  ASSERT_TRUE(periodic_float.ok()) << periodic_float;
  EXPECT_EQ(periodic_float.err.find("warning"), std::string::npos) << periodic_float;
}

} // namespace
} // namespace vs::test
