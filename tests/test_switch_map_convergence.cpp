// Convergence with N of the switch map: the plain map of MODEL.md (eta+ = T eta-, eta'+ = T eta'-, the kernel's)
// against the gap-consistent map (the plain map, then a correction along psi of the new state setting g = 0 and
// keeping g'), each at N modes against the kernel at a converged N. The gap-consistent map is integrated by the
// Boost.Odeint oracle; the oracle with the plain map must agree with the kernel at the same N, so that both errors are
// of the model, not of the integration.
#include "kernels/kernel_api.hpp"
#include "model/modes.hpp"
#include "model/params.hpp"
#include "support/lane_fixtures.hpp"
#include "support/odeint_oracle.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

namespace vs::test {
namespace {

constexpr int kPeriods = 300;  // from rest
constexpr int kCompared = 12;  // last periods compared
constexpr double kOdeTol = 1e-11;

// One case of the study: a parameter set, a lane, the N compared and the converged N.
struct Case {
  const char* name;
  double k, xi0, xi1, omega_star;
  int n, converged;
};

// The contacts of the last kCompared of kPeriods periods from rest.
std::vector<ImpactRecord> kernel_contacts(const ModalModel& m, const LaneSpec& lane) {
  KernelConfig cfg;
  cfg.transient = kPeriods - kCompared;
  cfg.record = kCompared;
  LaneResults r;
  run_lanes(m, {lane}, cfg, Precision::Double, Target::Best, r);
  EXPECT_EQ(r.status[0], kLaneOk);
  return lane_impacts(r, 0);
}

// Largest impulse difference over the largest impulse of ref; 1 where the contact counts differ.
double impulse_error(const std::vector<ImpactRecord>& got, const std::vector<ImpactRecord>& ref) {
  if (got.size() != ref.size() || ref.empty()) return 1;
  double diff = 0, scale = 0;
  for (size_t i = 0; i < ref.size(); ++i) {
    diff = std::max(diff, std::abs(got[i].impulse_star - ref[i].impulse_star));
    scale = std::max(scale, std::abs(ref[i].impulse_star));
  }
  return diff / scale;
}

class SwitchMapConvergence : public testing::TestWithParam<Case> {};

TEST_P(SwitchMapConvergence, ThePlainMapConvergesBetter) {
  const Case& c = GetParam();
  Params p = paper2007();
  p.contact.k = c.k;
  p.damping = {c.xi0, c.xi1};
  const LaneSpec lane{.omega_star = c.omega_star, .xi0 = c.xi0, .xi1 = c.xi1};
  p.modes = c.converged;
  const std::vector<ImpactRecord> ref = kernel_contacts(solve_modes(p).modal(), lane);
  ASSERT_FALSE(ref.empty());
  p.modes = c.n;
  const ModalModel m = solve_modes(p).modal();
  const std::vector<ImpactRecord> kernel = kernel_contacts(m, lane);
  const std::vector<ImpactRecord> plain =
      odeint_impacts(m, lane, kPeriods - kCompared, kCompared, kOdeTol, nullptr, SwitchMap::Plain);
  const std::vector<ImpactRecord> gap =
      odeint_impacts(m, lane, kPeriods - kCompared, kCompared, kOdeTol, nullptr, SwitchMap::GapConsistent);
  const double integration = impulse_error(plain, kernel), err_plain = impulse_error(kernel, ref),
               err_gap = impulse_error(gap, ref);
  std::printf("[switch map] %s, N = %d against N = %d: impulse error %.2e plain, %.2e gap-consistent (odeint "
              "against the kernel at N = %d: %.2e)\n",
              c.name, c.n, c.converged, err_plain, err_gap, c.n, integration);
  EXPECT_LT(integration, err_plain / 10) << "the oracle does not resolve the model error";
  EXPECT_LT(err_plain, err_gap);
}

TEST(SwitchMapResidual, NoLaneChattersForAnyN) {
  // The plain map leaves a gap residual of the truncation's size after every switch; with N = 2 .. 48, 61 lanes over
  // the paper band (61: no multiple of any SIMD width) must all end ok at the paper's stop. At 1e10 N/m no lane may
  // diverge or turn non-finite, and a lane whose contacts outnumber the recording capacity must be one where the
  // odeint oracle counts as many. There, at low omega*, the approaches are so slow that the map's residual bounces
  // them back: thousands of switches, hundreds within one step, a sequence so sensitive that the compiler's rounding
  // decides whether a step exceeds the event limit (kLaneEventStorm); at most a tenth of the lanes may end so.
  KernelConfig cfg;
  cfg.transient = 40;
  cfg.record = 10;
  std::vector<LaneSpec> lanes;
  for (int i = 0; i < 61; ++i) lanes.push_back(LaneSpec{.omega_star = 0.5 + 3.0 * i / 60});
  for (double k : {1.33e6, 1e10})
    for (int n : {2, 3, 4, 8, 16, 24, 32, 48}) {
      SCOPED_TRACE(testing::Message() << "k = " << k << ", N = " << n);
      Params p = paper2007();
      p.contact.k = k;
      p.modes = n;
      const ModalModel m = solve_modes(p).modal();
      LaneResults r;
      run_lanes(m, lanes, cfg, Precision::Double, Target::Best, r);
      int touching = 0, storms = 0;
      for (size_t l = 0; l < lanes.size(); ++l) {
        touching += r.switches[l] > 0;
        if (r.status[l] == kLaneOk) continue;
        EXPECT_NE(k, 1.33e6) << "omega* = " << lanes[l].omega_star << ", status " << r.status[l];
        if (r.status[l] == kLaneEventStorm) {
          ++storms;
          continue;
        }
        EXPECT_EQ(r.status[l], kLaneImpactOverflow) << "omega* = " << lanes[l].omega_star;
        const size_t capacity = static_cast<size_t>(cfg.max_impacts_per_period) * cfg.record;
        EXPECT_GT(odeint_impacts(m, lanes[l], cfg.transient, cfg.record, kOdeTol).size(), capacity)
            << "omega* = " << lanes[l].omega_star;
      }
      EXPECT_LE(storms, static_cast<int>(lanes.size()) / 10);
      EXPECT_GT(touching, 0);
    }
}

INSTANTIATE_TEST_SUITE_P(
    Cases, SwitchMapConvergence,
    testing::Values(Case{"paper set, omega* 2.30", 1.33e6, 0.01, 0.01, 2.30, 8, 32},
                    Case{"paper set, omega* 2.30", 1.33e6, 0.01, 0.01, 2.30, 16, 32},
                    Case{"k = 1.33e7, xi 1%/5%, omega* 1.68", 1.33e7, 0.01, 0.05, 1.68, 8, 16}),
    [](const testing::TestParamInfo<Case>& i) { return "Case" + std::to_string(i.index); });

} // namespace
} // namespace vs::test
