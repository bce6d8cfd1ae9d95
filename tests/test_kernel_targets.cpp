// Every instruction set and precision of the ensemble kernel against the scalar double reference: the same
// contacts, independent of the thread count and of whether a lane runs in a full batch or in the scalar tail.
#include "kernels/kernel_api.hpp"
#include "model/modes.hpp"
#include "model/params.hpp"

#include "support/lane_fixtures.hpp"

#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstring>
#include <limits>
#include <numbers>
#include <vector>

namespace vs::test {
namespace {

constexpr double kPi = std::numbers::pi;
// 37 lanes: prime, so no batch width (2, 4, 8, 16) divides it and every target runs a scalar tail.
constexpr int kLanes = 37;
constexpr int kTransient = 40, kRecord = 10;

// The paper set's modal model (N = 8).
const ModalModel& paper_model() {
  static const ModalModel m = solve_modes(paper2007()).modal();
  return m;
}

// n lanes over omega* in [lo, hi], cycling c = 0 (touching at rest), an open gap and a preload (starting in
// S1) of 0.2 of the free gap amplitude.
std::vector<LaneSpec> sweep_lanes(const ModalModel& m, int n, double lo, double hi) {
  std::vector<LaneSpec> lanes;
  for (int l = 0; l < n; ++l) {
    const double omega = lo + (hi - lo) * l / (n - 1);
    const double amp = free_gap_amplitude(m, omega, 9.81, 0.01);
    const double c = l % 3 == 0 ? 0.0 : (l % 3 == 1 ? 0.2 : -0.2) * amp;
    lanes.push_back(LaneSpec{.omega_star = omega, .c = c});
  }
  return lanes;
}

KernelConfig config(int transient = kTransient, int record = kRecord) {
  KernelConfig cfg;
  cfg.transient = transient;
  cfg.record = record;
  return cfg;
}

LaneResults run(const std::vector<LaneSpec>& lanes, const KernelConfig& cfg, Precision p, Target t) {
  LaneResults out;
  run_lanes(paper_model(), lanes, cfg, p, t, out);
  return out;
}

// Same count, times and durations within time_tol (absolute, t*), impulses within impulse_rel * max(|a|,
// |b|).
void expect_same_contacts(const std::vector<ImpactRecord>& got, const std::vector<ImpactRecord>& want, double time_tol,
                          double impulse_rel) {
  ASSERT_EQ(got.size(), want.size());
  for (size_t k = 0; k < got.size(); ++k) {
    SCOPED_TRACE(testing::Message() << "impact " << k << " at t* = " << want[k].time_star);
    EXPECT_NEAR(got[k].time_star, want[k].time_star, time_tol);
    EXPECT_NEAR(got[k].duration_star, want[k].duration_star, time_tol);
    EXPECT_NEAR(got[k].impulse_star, want[k].impulse_star,
                impulse_rel * std::max(std::abs(got[k].impulse_star), std::abs(want[k].impulse_star)));
  }
}

// Byte-for-byte equality of two results (offsets, impacts, status, switches).
void expect_bit_identical(const LaneResults& a, const LaneResults& b) {
  ASSERT_EQ(a.offsets, b.offsets);
  ASSERT_EQ(a.status, b.status);
  ASSERT_EQ(a.switches, b.switches);
  ASSERT_EQ(a.impacts.size(), b.impacts.size());
  EXPECT_EQ(std::memcmp(a.impacts.data(), b.impacts.data(), a.impacts.size() * sizeof(ImpactRecord)), 0);
}

// Restores OpenMP's thread count on scope exit.
struct ThreadCountGuard {
  int saved = omp_get_max_threads();
  ~ThreadCountGuard() { omp_set_num_threads(saved); }
};

// --- Double precision: every SIMD target reproduces the scalar reference to rounding level. ---

TEST(KernelTargetsDouble, MatchesScalarReference) {
  // The targets differ from Scalar only in FMA contraction of the propagator (AVX2, AVX-512; SSE2 has none
  // and is bit-identical); on this sweep that rounding stays below 1e-12 of a period in time (measured 4e-14)
  // and below 1e-12 of each impulse (measured 5e-13, on a weak contact of 2% of its lane's largest impulse),
  // so no absolute floor is needed. Rounding-sensitive (chaotic) lanes amplify it: omega* = 0.846, c = 0
  // reaches 1e-11 in 60 periods with any 1-ulp perturbation, which is why the run is kept at 40 + 10 periods.
  const std::vector<LaneSpec> lanes = sweep_lanes(paper_model(), kLanes, 0.5, 3.5);
  const LaneResults ref = run(lanes, config(), Precision::Double, Target::Scalar);
  int64_t total = 0;
  for (size_t l = 0; l < lanes.size(); ++l) {
    EXPECT_EQ(ref.status[l], kLaneOk) << "lane " << l;
    EXPECT_GE(ref.offsets[l + 1] - ref.offsets[l], 3) << "lane " << l << " records too few contacts to compare";
    total += ref.offsets[l + 1] - ref.offsets[l];
  }
  EXPECT_GT(total, 300);
  for (Target t : available_targets()) {
    if (t == Target::Scalar) continue;
    const LaneResults got = run(lanes, config(), Precision::Double, t);
    for (size_t l = 0; l < lanes.size(); ++l) {
      SCOPED_TRACE(testing::Message() << target_name(t) << " lane " << l << ": omega* = " << lanes[l].omega_star
                                      << ", c = " << lanes[l].c);
      EXPECT_EQ(got.status[l], ref.status[l]);
      EXPECT_EQ(got.switches[l], ref.switches[l]);
      expect_same_contacts(lane_impacts(got, l), lane_impacts(ref, l), 1e-12 * 2 * kPi / lanes[l].omega_star, 1e-12);
    }
  }
}

// --- Long double: the high-precision reference of the accuracy studies. ---

TEST(KernelTargetsLongDouble, AgreesWithDoubleAndIsStepIndependentBeyondIt) {
  // Double and long double must give the same contacts to double's rounding level; and the long double path must
  // itself be more precise than double: its event times and impulses do not move by more than 1e-14 when the
  // detector's step grid changes from 32 to 48 steps per period, beyond the double rounding of the stored times
  // (double moves by about 1e-13 of a period there).
  // 11 lanes, and only non-chaotic frequencies, since chaotic lanes amplify any rounding difference.
  std::vector<LaneSpec> lanes;
  for (double om : {0.9, 1.2, 1.36, 1.6, 2.04, 2.3, 2.6, 3.0, 3.2, 3.4, 1.0})
    lanes.push_back(LaneSpec{.omega_star = om, .c = 0});
  const LaneResults dbl = run(lanes, config(), Precision::Double, Target::Scalar);
  const LaneResults ld = run(lanes, config(), Precision::LongDouble, Target::Scalar);
  KernelConfig fine = config();
  fine.steps_per_period = 48;
  const LaneResults ld48 = run(lanes, fine, Precision::LongDouble, Target::Scalar);
  for (size_t l = 0; l < lanes.size(); ++l) {
    SCOPED_TRACE(testing::Message() << "omega* = " << lanes[l].omega_star);
    const double period = 2 * kPi / lanes[l].omega_star;
    EXPECT_GE(ld.offsets[l + 1] - ld.offsets[l], 3);
    expect_same_contacts(lane_impacts(dbl, l), lane_impacts(ld, l), 1e-11 * period, 1e-11);
    // Event times are stored in double: allow 4 ulps of the last recorded time beside the 1e-14 of a period.
    const double time_ulp = std::numeric_limits<double>::epsilon() * (kTransient + kRecord) * period;
    expect_same_contacts(lane_impacts(ld48, l), lane_impacts(ld, l), 1e-14 * period + 4 * time_ulp, 1e-14);
  }
  EXPECT_THROW(
      run(lanes, config(), Precision::LongDouble, best_target() == Target::Scalar ? Target::Best : best_target()),
      std::invalid_argument);
}

TEST(KernelTargetsDouble, LooseRootToleranceStaysWithinIt) {
  // A root tolerance of 1e-4 of a step moves each event time by at most that much; the lane's later motion starts
  // from the perturbed switch, so errors accumulate over the damped transient (measured: 1.3e-4 of a step in
  // duration, 1.2e-5 of the impulse). Bound: 1e-3 of a step and 1e-4 of an impulse; and the knob has an effect.
  const std::vector<LaneSpec> lanes = sweep_lanes(paper_model(), 7, 1.0, 2.0);
  const LaneResults full = run(lanes, config(), Precision::Double, Target::Scalar);
  KernelConfig loose = config();
  loose.root_tolerance = 1e-4;
  const LaneResults got = run(lanes, loose, Precision::Double, Target::Scalar);
  double moved = 0;
  for (size_t l = 0; l < lanes.size(); ++l) {
    const double h = 2 * kPi / lanes[l].omega_star / loose.steps_per_period;
    expect_same_contacts(lane_impacts(got, l), lane_impacts(full, l), 1e-3 * h, 1e-4);
    for (int64_t k = full.offsets[l]; k < std::min(full.offsets[l + 1], got.offsets[l + 1]); ++k)
      moved = std::max(moved, std::abs(got.impacts[k].time_star - full.impacts[k].time_star) / h);
  }
  EXPECT_GT(moved, 1e-9);
  loose.root_tolerance = 0.5;
  EXPECT_THROW(run(lanes, loose, Precision::Double, Target::Scalar), std::invalid_argument);
}

// --- Single precision: the same contacts as the float reference, and the double result on P-1 orbits. ---

TEST(KernelTargetsFloat, MatchesScalarFloatCounts) {
  // Float rounding (6e-8) is amplified on sensitive lanes, so only the contact counts are compared and a few
  // lanes may differ: at least 34 of 37 must agree (measured: all 37, times within 4e-5 of a period). Status
  // must agree everywhere.
  const std::vector<LaneSpec> lanes = sweep_lanes(paper_model(), kLanes, 0.5, 3.5);
  const LaneResults ref = run(lanes, config(), Precision::Float, Target::Scalar);
  for (size_t l = 0; l < lanes.size(); ++l) EXPECT_EQ(ref.status[l], kLaneOk) << "lane " << l;
  for (Target t : available_targets()) {
    if (t == Target::Scalar) continue;
    SCOPED_TRACE(target_name(t));
    const LaneResults got = run(lanes, config(), Precision::Float, t);
    int same = 0;
    for (size_t l = 0; l < lanes.size(); ++l) {
      EXPECT_EQ(got.status[l], ref.status[l]) << "lane " << l;
      same += got.offsets[l + 1] - got.offsets[l] == ref.offsets[l + 1] - ref.offsets[l];
    }
    EXPECT_GE(same, 34);
  }
}

TEST(KernelTargetsFloat, TracksDoubleOnPeriodOneOrbits) {
  // omega* 1.2..1.5, c = 0 settles on the n = 1 P-1 orbit (checked: the double impulses repeat to 1e-6).
  // There float stays within 2e-5 of the double impulse and 2e-6 of a period in contact phase (measured up
  // to 5.2e-6 and 5.4e-7 on every target: the orbit is stable, so float rounding is not amplified).
  std::vector<LaneSpec> lanes;
  for (int l = 0; l < 7; ++l) lanes.push_back(LaneSpec{.omega_star = 1.2 + 0.05 * l});
  const KernelConfig cfg = config(300, 10);
  const LaneResults ref = run(lanes, cfg, Precision::Double, Target::Scalar);
  for (size_t l = 0; l < lanes.size(); ++l) {
    const auto want = lane_impacts(ref, l);
    ASSERT_GE(want.size(), 9u);
    for (const ImpactRecord& r : want) EXPECT_NEAR(r.impulse_star, want[0].impulse_star, 1e-6 * want[0].impulse_star);
  }
  for (Target t : available_targets()) {
    const LaneResults got = run(lanes, cfg, Precision::Float, t);
    for (size_t l = 0; l < lanes.size(); ++l) {
      SCOPED_TRACE(testing::Message() << target_name(t) << " omega* = " << lanes[l].omega_star);
      EXPECT_EQ(got.status[l], kLaneOk);
      const auto want = lane_impacts(ref, l), have = lane_impacts(got, l);
      ASSERT_EQ(have.size(), want.size());
      const double period = 2 * kPi / lanes[l].omega_star;
      for (size_t k = 0; k < want.size(); ++k) {
        EXPECT_NEAR(std::remainder(have[k].time_star - want[k].time_star, period), 0.0, 2e-6 * period);
        EXPECT_NEAR(have[k].impulse_star, want[k].impulse_star, 2e-5 * want[k].impulse_star);
      }
    }
  }
}

// --- Scheduling: neither the thread count nor a lane's place in the batch layout changes its result. ---

TEST(KernelTargetsScheduling, ThreadCountIndependent) {
  // Blocks are independent and each thread re-initialises its block: 1 and 2 threads give identical bytes.
  const std::vector<LaneSpec> lanes = sweep_lanes(paper_model(), kLanes, 0.5, 3.5);
  ThreadCountGuard guard;
  for (Precision p : {Precision::Double, Precision::Float})
    for (Target t : available_targets()) {
      SCOPED_TRACE(testing::Message() << target_name(t) << (p == Precision::Double ? " double" : " float"));
      omp_set_num_threads(1);
      const LaneResults one = run(lanes, config(), p, t);
      omp_set_num_threads(2);
      const LaneResults two = run(lanes, config(), p, t);
      expect_bit_identical(one, two);
    }
}

TEST(KernelTargetsScheduling, TailLaneMatchesBatchMember) {
  // n = W + 1: lane W is the tail after a full batch, run as a batch padded with copies of it. It must be bit-identical
  // to the same spec run as lane 0 of a full batch of other lanes (a lane's arithmetic does not depend on where it
  // stands in a call, so results do not depend on how a run is cut into calls), and agree with a Scalar run of that
  // lane by itself within the double tolerances above (float: same count, 1e-5 of a period and 1e-4 of the impulse,
  // measured 4.4e-6 and 3.7e-5 on the unsettled omega* = 2.04 lanes).
  const ModalModel& m = paper_model();
  const std::vector<LaneSpec> others = sweep_lanes(m, 16, 0.6, 3.2);
  const double amp = free_gap_amplitude(m, 2.04, 9.81, 0.01);
  for (const LaneSpec& spec : {LaneSpec{.omega_star = 1.36}, LaneSpec{.omega_star = 2.04, .c = 0.3 * amp},
                               LaneSpec{.omega_star = 2.04, .c = -0.3 * amp}})
    for (Precision p : {Precision::Double, Precision::Float})
      for (Target t : available_targets()) {
        const int W = batch_width(t, p);
        if (W == 1) continue;
        SCOPED_TRACE(testing::Message() << target_name(t) << (p == Precision::Double ? " double" : " float")
                                        << ", omega* = " << spec.omega_star << ", c = " << spec.c);
        std::vector<LaneSpec> with_tail(others.begin(), others.begin() + W),
            as_member(others.begin(), others.begin() + W);
        with_tail.push_back(spec);
        as_member[0] = spec;
        const LaneResults tail = run(with_tail, config(), p, t), member = run(as_member, config(), p, t);
        const LaneResults alone = run({spec}, config(), p, Target::Scalar);
        ASSERT_EQ(tail.status[W], kLaneOk);
        EXPECT_EQ(member.status[0], kLaneOk);
        EXPECT_EQ(tail.switches[W], member.switches[0]);
        const auto tail_impacts = lane_impacts(tail, W), member_impacts = lane_impacts(member, 0);
        ASSERT_GE(tail_impacts.size(), 5u);
        ASSERT_EQ(tail_impacts.size(), member_impacts.size());
        EXPECT_EQ(std::memcmp(tail_impacts.data(), member_impacts.data(), tail_impacts.size() * sizeof(ImpactRecord)),
                  0);
        const double period = 2 * kPi / spec.omega_star;
        EXPECT_EQ(tail.switches[W], alone.switches[0]);
        if (p == Precision::Double)
          expect_same_contacts(tail_impacts, lane_impacts(alone, 0), 1e-12 * period, 1e-12);
        else
          expect_same_contacts(tail_impacts, lane_impacts(alone, 0), 1e-5 * period, 1e-4);
      }
}

} // namespace
} // namespace vs::test
