// The speed-accuracy study's error measure and Pareto front (bench/tradeoff): pairing of contacts, the whole-period
// shift between two models' phases of one orbit, miscounted lanes, and dominance.
#include "bench/tradeoff/lane_error.hpp"
#include "bench/tradeoff/pareto.hpp"

#include <gtest/gtest.h>

#include <numbers>
#include <vector>

namespace vs::tradeoff {
namespace {

constexpr double kPeriod = 2 * std::numbers::pi; // omega* = 1

// A P-2 orbit's contacts over `periods` periods, the first at `phase` periods: impulses alternate a, b.
std::vector<ImpactRecord> p2(int periods, int phase, double a, double b) {
  std::vector<ImpactRecord> v;
  for (int k = phase; k < periods; ++k) v.push_back({(k + 0.25) * kPeriod, k % 2 == phase % 2 ? a : b, 0.1});
  return v;
}

TEST(TradeoffError, PairsContactByContactRelativeToTheLargestImpulse) {
  const std::vector<LaneSpec> lanes(1, LaneSpec{.omega_star = 1});
  Impacts ref{p2(8, 0, 1.0, 0.5)}, got = ref;
  got[0][3].impulse_star += 1e-6;
  got[0][5].time_star += 1e-3 * kPeriod;
  const RunError e = run_error(got, ref, {0}, lanes);
  EXPECT_NEAR(e.impulse_rel, 1e-6, 1e-15);
  EXPECT_NEAR(e.time_rel, 1e-3, 1e-12);
  EXPECT_EQ(e.mismatched, 0);
}

TEST(TradeoffError, MiscountedOrFailedLanesAreCountedAndLeftOut) {
  const std::vector<LaneSpec> lanes(2, LaneSpec{.omega_star = 1});
  const Impacts ref{p2(8, 0, 1.0, 0.5), p2(8, 0, 1.0, 0.5)};
  Impacts got = ref;
  got[1].pop_back();
  got[1][0].impulse_star = 9;
  EXPECT_EQ(run_error(got, ref, {0, 1}, lanes).mismatched, 1);
  EXPECT_EQ(run_error(got, ref, {0, 1}, lanes).impulse_rel, 0);
  const std::vector<int32_t> status{kLaneEventStorm, kLaneOk};
  EXPECT_EQ(run_error(ref, ref, {0, 1}, lanes, Pairing{.status = &status}).mismatched, 1);
}

TEST(TradeoffError, OffsetClockAndWholePeriodShiftOfAPeriodicOrbit) {
  const std::vector<LaneSpec> lanes(1, LaneSpec{.omega_star = 1});
  const Impacts ref{p2(10, 0, 1.0, 0.5)};
  Impacts late = ref;
  for (ImpactRecord& r : late[0]) r.time_star += 1000 * kPeriod;
  EXPECT_NEAR(run_error(late, ref, {0}, lanes, Pairing{.offset = 1000}).time_rel, 0, 1e-9);
  // The same P-2 orbit on its other phase: contacts one period later, so contact k meets contact k of the other
  // impulse. Pairing k with k sees a full period and the wrong impulses; the shifted pairing sees none of it
  // (shifts of +1 and -1 period both match the times, only +1 the impulses).
  const Impacts other{p2(11, 1, 0.5, 1.0)};
  const std::vector<int32_t> period{2};
  EXPECT_NEAR(run_error(other, ref, {0}, lanes).time_rel, 1, 1e-12);
  EXPECT_NEAR(run_error(other, ref, {0}, lanes).impulse_rel, 0.5, 1e-15);
  const RunError e = run_error(other, ref, {0}, lanes, Pairing{.period = &period});
  EXPECT_NEAR(e.time_rel, 0, 1e-12);
  EXPECT_NEAR(e.impulse_rel, 0, 1e-15);
}

TEST(TradeoffPareto, KeepsTheUndominatedAndLeavesOutFailuresAndTheExcludedKnob) {
  auto pt = [](const char* knob, double speed, double err, int miscounted = 0) {
    StudyPoint p;
    p.knob = knob;
    p.lane_periods_per_s = speed;
    p.impulse_rel_err = err;
    p.count_mismatches = miscounted;
    return p;
  };
  std::vector<StudyPoint> pts{pt("a", 1, 1e-14),   pt("a", 2, 1e-10),      pt("b", 2, 1e-8), pt("b", 3, 1e-4),
                              pt("b", 0.5, 1e-12), pt("modes", 10, 1e-15), pt("c", 9, 1, 3)};
  mark_pareto(pts, {"modes"});
  const std::vector<bool> want{true, true, false, true, false, false, false};
  for (size_t i = 0; i < pts.size(); ++i) EXPECT_EQ(pts[i].pareto, want[i]) << "point " << i;
}

} // namespace
} // namespace vs::tradeoff
