// Where methods fail, stiff contact: as k grows from 1e5 to 1e9 N/m the explicit integrator (Boost.Odeint's
// Dormand-Prince on the same switched modal equations) needs more and more steps, while the closed-form kernel keeps
// its fixed grid and still agrees with it, up to 1e10 N/m. Work is counted here; seconds are measured in
// bench/bench_stiff.cpp.
#include "kernels/kernel_api.hpp"
#include "model/modes.hpp"
#include "model/params.hpp"
#include "support/odeint_oracle.hpp"

#include "support/lane_fixtures.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <numbers>
#include <vector>

namespace vs::test {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr int kRecord = 20; // periods from rest, all recorded
constexpr double kTol = 1e-11;
constexpr size_t kFirst = 5; // contacts of a lane before a sensitive trajectory has amplified rounding

// The paper set with N = 8 and contact stiffness k.
ModalModel model_at(double k) {
  Params p = paper2007();
  p.modes = 8;
  p.contact.k = k;
  return solve_modes(p).modal();
}

// Three lanes across the band whose contacts repeat every period or two (the switch-map tests).
std::vector<LaneSpec> switch_map_lanes() {
  return {LaneSpec{.omega_star = 1.3}, LaneSpec{.omega_star = 1.9}, LaneSpec{.omega_star = 2.7}};
}

// `record` periods from rest, all recorded.
KernelConfig from_rest(int record) {
  KernelConfig cfg;
  cfg.transient = 0;
  cfg.record = record;
  return cfg;
}

// Largest impulse of a contact list.
double largest_impulse(const std::vector<ImpactRecord>& r) {
  double scale = 0;
  for (const ImpactRecord& c : r) scale = std::max(scale, std::abs(c.impulse_star));
  return scale;
}

// |difference| of contact a from contact b: the largest of their times' and durations' (in periods) and impulses'
// (relative to `scale`).
double contact_difference(const ImpactRecord& a, const ImpactRecord& b, double period, double scale) {
  return std::max({std::abs(a.time_star - b.time_star) / period, std::abs(a.duration_star - b.duration_star) / period,
                   std::abs(a.impulse_star - b.impulse_star) / scale});
}

// Largest contact_difference of two contact lists of equal length (impulses relative to b's largest), over contacts
// begin .. end - 1 (all by default).
double max_difference(const std::vector<ImpactRecord>& a, const std::vector<ImpactRecord>& b, double period,
                      size_t begin = 0, size_t end = SIZE_MAX) {
  const double scale = largest_impulse(b);
  double worst = 0;
  for (size_t i = begin; i < std::min(end, b.size()); ++i)
    worst = std::max(worst, contact_difference(a[i], b[i], period, scale));
  return worst;
}

TEST(FailStiff, OdeintStepsGrowWithStiffnessKernelAgrees) {
  // omega* 1.9 and 2.7 from rest (over 20 periods their contact sequences do not split by precision or step grid: at
  // k = 1e9 omega* 1.3 does after some 35 periods, so it is left out). The kernel (double, 32 steps per period) against
  // the long double reference (512 steps, safety 2) and against odeint. Over all contacts the kernel's difference
  // reaches some 1e-12 at k = 1e9, where omega* 2.7 amplifies any difference from contact to contact (the
  // trajectory's sensitivity: see FailStiff.TheDifferenceGrowsWithTheTrajectory); over the first kFirst contacts of
  // each lane, before that growth, it is a few ulp. Odeint's steps grow up to k = 1e9; beyond, a contact's duration
  // shrinks as fast as its frequency grows (both as sqrt(k)), so its steps per contact level off.
  const std::vector<LaneSpec> lanes = {LaneSpec{.omega_star = 1.9}, LaneSpec{.omega_star = 2.7}};
  int64_t previous = 0, first = 0;
  for (double k : {1e5, 1e7, 1e9, 1e10}) {
    const ModalModel m = model_at(k);
    KernelConfig cfg;
    cfg.transient = 0;
    cfg.record = kRecord;
    KernelConfig ref_cfg = cfg;
    ref_cfg.steps_per_period = 512;
    ref_cfg.safety = 2;
    LaneResults got, ref;
    run_lanes(m, lanes, cfg, Precision::Double, Target::Scalar, got);
    run_lanes(m, lanes, ref_cfg, Precision::LongDouble, Target::Scalar, ref);
    OdeintWork work;
    double kernel_err = 0, kernel_first_err = 0, odeint_err = 0;
    for (size_t l = 0; l < lanes.size(); ++l) {
      SCOPED_TRACE(testing::Message() << "k = " << k << ", omega* = " << lanes[l].omega_star);
      ASSERT_EQ(got.status[l], kLaneOk);
      const auto want = odeint_impacts(m, lanes[l], 0, kRecord, kTol, &work);
      const auto have = lane_impacts(got, l), best = lane_impacts(ref, l);
      ASSERT_EQ(have.size(), best.size());
      ASSERT_EQ(want.size(), best.size());
      ASSERT_GE(have.size(), 5u);
      const double period = 2 * kPi / lanes[l].omega_star;
      kernel_err = std::max(kernel_err, max_difference(have, best, period));
      kernel_first_err = std::max(kernel_first_err, max_difference(have, best, period, 0, kFirst));
      odeint_err = std::max(odeint_err, max_difference(want, best, period));
    }
    std::printf("[stiff] k = %.0e: odeint %lld steps, %lld RHS evaluations, error %.1e; kernel %d steps per period, "
                "error %.1e (first %zu contacts %.1e)\n",
                k, static_cast<long long>(work.steps), static_cast<long long>(work.rhs_evals), odeint_err,
                cfg.steps_per_period, kernel_err, kFirst, kernel_first_err);
    EXPECT_LT(kernel_err, 1e-9);
    EXPECT_LT(kernel_first_err, 1e-13);
    EXPECT_LT(odeint_err, 1e-4);
    EXPECT_GE(work.rhs_evals, 6 * work.steps); // Dormand-Prince: 6 new stages per accepted step
    if (k > 1e9) {
      EXPECT_GT(work.steps, previous / 2) << "odeint's steps drop at k = " << k;
      continue;
    }
    EXPECT_GT(work.steps, previous) << "odeint's steps do not grow at k = " << k;
    if (previous == 0) first = work.steps;
    previous = work.steps;
  }
  EXPECT_GT(previous, 5 * first) << "k = 1e9 against 1e5";
}

TEST(FailStiff, TheDifferenceGrowsWithTheTrajectory) {
  // At k = 1e9 the kernel's difference from the long double reference grows from contact to contact on omega* 2.7
  // and not on omega* 1.9. If that is the trajectory's sensitivity and not an error of the method that builds up,
  // two double runs that differ only in rounding (32 and 64 steps per period) part the same way: their difference
  // grows as much and reaches the same size, while on omega* 1.9 neither grows.
  const ModalModel m = model_at(1e9);
  KernelConfig cfg;
  cfg.transient = 0;
  cfg.record = kRecord;
  KernelConfig fine = cfg;
  fine.steps_per_period = 64;
  KernelConfig ref_cfg = cfg;
  ref_cfg.steps_per_period = 512;
  ref_cfg.safety = 2;
  const std::vector<LaneSpec> lanes = {LaneSpec{.omega_star = 1.9}, LaneSpec{.omega_star = 2.7}};
  LaneResults got, other, ref;
  run_lanes(m, lanes, cfg, Precision::Double, Target::Scalar, got);
  run_lanes(m, lanes, fine, Precision::Double, Target::Scalar, other);
  run_lanes(m, lanes, ref_cfg, Precision::LongDouble, Target::Scalar, ref);
  for (size_t l = 0; l < lanes.size(); ++l) {
    SCOPED_TRACE(testing::Message() << "omega* = " << lanes[l].omega_star);
    const auto have = lane_impacts(got, l), again = lane_impacts(other, l), best = lane_impacts(ref, l);
    ASSERT_EQ(have.size(), best.size());
    ASSERT_EQ(again.size(), best.size());
    const size_t n = best.size();
    ASSERT_GE(n, 2 * kFirst);
    const double period = 2 * kPi / lanes[l].omega_star;
    const double ld_first = max_difference(have, best, period, 0, kFirst);
    const double ld_last = max_difference(have, best, period, n - kFirst);
    const double dd_first = max_difference(have, again, period, 0, kFirst);
    const double dd_last = max_difference(have, again, period, n - kFirst);
    std::printf("[stiff] omega* %.1f, k = 1e9, %zu contacts: against long double %.1e -> %.1e, 32 against 64 steps "
                "%.1e -> %.1e (first and last %zu)\n",
                lanes[l].omega_star, n, ld_first, ld_last, dd_first, dd_last, kFirst);
    EXPECT_LT(ld_first, 1e-13);
    EXPECT_LT(dd_first, 1e-13);
    if (l == 0) { // no growth
      EXPECT_LT(ld_last, 1e-13);
      EXPECT_LT(dd_last, 1e-13);
    } else { // both grow by two orders of magnitude or more, to the same size
      EXPECT_GT(ld_last, 1e2 * std::max(ld_first, 1e-16));
      EXPECT_GT(dd_last, 1e2 * std::max(dd_first, 1e-16));
      EXPECT_LT(std::max(ld_last, dd_last), 30 * std::min(ld_last, dd_last));
    }
  }
}

TEST(FailStiff, TheGapConsistentMapGainsEnergyThePlainMapDoesNot) {
  // At k = 1e10 N/m and N = 8 modes per state, a switch map that forces g = 0 and keeps g' after T01 / T10 (the
  // gap-consistent correction) gains energy every few contacts: odeint, integrating the switched equations with it,
  // reaches impulses far beyond N = 16's. The plain map T01 / T10 of the model does not: the kernel's N = 8 lanes stay
  // ok, their impulses below twice N = 16's, and odeint with the plain map agrees with them.
  const std::vector<LaneSpec> lanes = switch_map_lanes();
  const KernelConfig cfg = from_rest(80);
  Params p = paper2007();
  p.contact.k = 1e10;
  p.modes = 16;
  const ModalModel converged = solve_modes(p).modal();
  LaneResults ok, few_run;
  run_lanes(converged, lanes, cfg, Precision::Double, Target::Best, ok);
  const ModalModel few = model_at(1e10);
  run_lanes(few, lanes, cfg, Precision::Double, Target::Best, few_run);
  double physical = 0, plain = 0;
  for (size_t l = 0; l < lanes.size(); ++l) {
    EXPECT_EQ(ok.status[l], kLaneOk) << "N = 16, omega* = " << lanes[l].omega_star;
    EXPECT_EQ(few_run.status[l], kLaneOk) << "N = 8, omega* = " << lanes[l].omega_star;
    for (const ImpactRecord& r : lane_impacts(ok, l)) physical = std::max(physical, std::abs(r.impulse_star));
    for (const ImpactRecord& r : lane_impacts(few_run, l)) plain = std::max(plain, std::abs(r.impulse_star));
  }
  ASSERT_GT(physical, 0);
  EXPECT_LT(plain, 2 * physical);
  const std::vector<ImpactRecord> grown =
      odeint_impacts(few, lanes[0], 0, 15, 1e-10, nullptr, SwitchMap::GapConsistent);
  const std::vector<ImpactRecord> kept = odeint_impacts(few, lanes[0], 0, 15, 1e-10);
  double largest = 0, largest_plain = 0;
  for (const ImpactRecord& r : grown) largest = std::max(largest, std::abs(r.impulse_star));
  for (const ImpactRecord& r : kept) largest_plain = std::max(largest_plain, std::abs(r.impulse_star));
  std::printf("[stiff] k = 1e10, N = 8, 15 periods: odeint's largest impulse %.2e with the gap-consistent map, %.2e "
              "with the plain map; the kernel's N = 8 %.2e, N = 16 %.2e\n",
              largest, largest_plain, plain, physical);
  EXPECT_GT(largest, 100 * physical);
  EXPECT_LT(largest_plain, 2 * physical);
}

TEST(FailStiff, SwitchMapsThatGainEnergyAreFlagged) {
  // Switch maps scaled to gain energy (T01 x 1.25, an independent construction of the runaway a too-short modal
  // basis can give): every touching lane's state grows without bound, and the kernel flags it (kLaneDiverged) within
  // the run instead of recording overflowing numbers.
  const std::vector<LaneSpec> lanes = switch_map_lanes();
  const KernelConfig cfg = from_rest(80);
  ModalModel gaining = model_at(paper2007().contact.k);
  gaining.T01 *= 1.25;
  LaneResults bad;
  run_lanes(gaining, lanes, cfg, Precision::Double, Target::Best, bad);
  for (size_t l = 0; l < lanes.size(); ++l)
    EXPECT_EQ(bad.status[l], kLaneDiverged) << "omega* = " << lanes[l].omega_star;
}

} // namespace
} // namespace vs::test
