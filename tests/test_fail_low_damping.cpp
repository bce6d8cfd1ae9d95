// Where methods fail, low damping (xi -> 1e-4): transients last ~1/xi periods, and the stroboscopic period detector
// (detect_period) sees them. What it does on such lanes: nothing (period 0, unresolved) while the transient is far
// too short; the right period once it is long enough (checked against the recurrence of the recorded impacts, which
// the detector does not read); in between it can report a multiple of the true period (a slowly decaying transient
// whose oscillation nearly repeats after p periods: docs/performance.md, "Where methods fail").
#include "kernels/kernel_api.hpp"
#include "model/modes.hpp"
#include "model/params.hpp"
#include "sweep/analysis.hpp"

#include "support/lane_fixtures.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <utility>
#include <vector>

namespace vs::test {
namespace {

constexpr double kPi = std::numbers::pi;
// 7 lanes of the paper set (no SIMD width divides 7): settled P-1, P-2, P-3 and (at xi = 1e-3) P-5 orbits.
const std::vector<double> kOmegas = {0.8, 1.36, 1.7, 2.04, 2.3, 2.5, 3.0};

// The paper set with N = 8, solved once.
const ModalModel& model() {
  static const ModalModel m = [] {
    Params p = paper2007();
    p.modes = 8;
    return solve_modes(p).modal();
  }();
  return m;
}

// The period detect_period reports for each lane, and the run it read.
struct Detected {
  std::vector<int> period;
  LaneResults run;
};

// Damping xi in both states, `transient` periods, then a record of 2 pmax periods (the ring the detector reads).
Detected detect(double xi, int transient) {
  const AnalysisConfig ac;
  std::vector<LaneSpec> lanes;
  for (double w : kOmegas) lanes.push_back(LaneSpec{.omega_star = w, .xi0 = xi, .xi1 = xi});
  KernelConfig cfg;
  cfg.transient = transient;
  cfg.record = 2 * ac.pmax;
  cfg = analysis_kernel(cfg, ac);
  cfg.tangents = 0;
  Detected d;
  run_lanes(model(), lanes, cfg, Precision::Double, Target::Best, d.run);
  for (size_t l = 0; l < lanes.size(); ++l) {
    EXPECT_EQ(d.run.status[l], kLaneOk);
    d.period.push_back(detect_period(model(), d.run, static_cast<int>(l), cfg.strobe, ac));
  }
  return d;
}

// Largest mismatch of "contact k + q is contact k, p periods later" over the recorded contacts (times and
// durations in periods, impulses relative to the largest); 1 if there are too few contacts.
double recurrence_mismatch(const std::vector<ImpactRecord>& imp, int p, double period) {
  const double t_end = imp.empty() ? 0 : imp.back().time_star;
  size_t q = 0; // contacts per p periods: those in the last p periods before the last contact's start
  for (const ImpactRecord& r : imp) q += r.time_star > t_end - p * period + 1e-6 * period;
  if (q == 0 || imp.size() <= q) return 1;
  double scale = 0, worst = 0;
  for (const ImpactRecord& r : imp) scale = std::max(scale, std::abs(r.impulse_star));
  for (size_t k = 0; k + q < imp.size(); ++k) {
    worst = std::max(worst, std::abs(imp[k + q].time_star - imp[k].time_star - p * period) / period);
    worst = std::max(worst, std::abs(imp[k + q].duration_star - imp[k].duration_star) / period);
    worst = std::max(worst, std::abs(imp[k + q].impulse_star - imp[k].impulse_star) / scale);
  }
  return worst;
}

TEST(FailLowDamping, TooShortTransientIsUnresolved) {
  // xi = 1e-3 and 1e-4 after 300 periods: ~1 and ~0.1 damping times; no lane repeats, none gets a period.
  for (double xi : {1e-3, 1e-4}) {
    const Detected d = detect(xi, 300);
    for (size_t l = 0; l < kOmegas.size(); ++l)
      EXPECT_EQ(d.period[l], 0) << "xi = " << xi << ", omega* = " << kOmegas[l];
  }
}

TEST(FailLowDamping, LongEnoughTransientGivesTheImpactsPeriod) {
  // xi = 1e-2 after 1000 periods and 1e-3 after 10000: the same period as after 3x longer, and the recorded impacts
  // repeat after that period (to 1e-6).
  for (const auto& [xi, transient] : {std::pair{1e-2, 1000}, {1e-3, 10000}}) {
    const Detected d = detect(xi, transient), longer = detect(xi, 3 * transient);
    for (size_t l = 0; l < kOmegas.size(); ++l) {
      SCOPED_TRACE(testing::Message() << "xi = " << xi << ", transient " << transient << ", omega* = " << kOmegas[l]);
      ASSERT_GT(d.period[l], 0);
      EXPECT_EQ(d.period[l], longer.period[l]);
      EXPECT_LT(recurrence_mismatch(lane_impacts(d.run, l), d.period[l], 2 * kPi / kOmegas[l]), 1e-6);
    }
  }
}

TEST(FailLowDamping, MidTransientPeriodsAreMultiplesOfTheTrueOne) {
  // xi = 1e-3 at 1000 and 3000 periods, part-way through the transient: where a period is reported it is a multiple
  // of the settled one (10000 periods), never an unrelated one. (Some lanes report a proper multiple: the failure the
  // count printed below shows; a convergence check in detect_period would turn them into period 0.)
  const Detected settled = detect(1e-3, 10000);
  int multiples = 0;
  for (int transient : {1000, 3000}) {
    const Detected d = detect(1e-3, transient);
    for (size_t l = 0; l < kOmegas.size(); ++l) {
      SCOPED_TRACE(testing::Message() << "transient " << transient << ", omega* = " << kOmegas[l]);
      ASSERT_GT(settled.period[l], 0);
      if (d.period[l] == 0) continue;
      EXPECT_EQ(d.period[l] % settled.period[l], 0) << d.period[l] << " vs settled " << settled.period[l];
      multiples += d.period[l] != settled.period[l];
    }
  }
  std::printf("[damping] xi = 1e-3: %d lanes report a proper multiple of the settled period mid-transient\n",
              multiples);
}

} // namespace
} // namespace vs::test
