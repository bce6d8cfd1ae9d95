// Event handling of the ensemble kernel: the T-map switch over whole sweeps at several mode counts, contacts
// much shorter than one kernel step (grazing), and event times that do not depend on the step grid.
#include "kernels/kernel_api.hpp"
#include "kernels/lane_event_code.hpp"
#include "model/modes.hpp"
#include "model/params.hpp"
#include "support/odeint_oracle.hpp"

#include "support/lane_fixtures.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <cstdio>
#include <limits>
#include <numbers>
#include <vector>

namespace vs::test {
namespace {

constexpr double kPi = std::numbers::pi;

// The paper set with n modes per state and the contact at a = a_frac * Lm (paper: 1/2, on the centroid).
ModalModel paper_model(int n, double a_frac = 0.5) {
  Params p = paper2007();
  p.modes = n;
  p.contact.a = a_frac * p.body.Lm;
  return solve_modes(p).modal();
}

// 30 lanes over omega* 0.5..3.5 cycling c = 0, an open gap and a preload of 0.2 of the free gap amplitude.
std::vector<LaneSpec> sweep_lanes(const ModalModel& m) {
  std::vector<LaneSpec> lanes;
  for (int l = 0; l < 30; ++l) {
    const double omega = 0.5 + 3.0 * l / 29;
    const double c = (l % 3 == 0 ? 0.0 : l % 3 == 1 ? 0.2 : -0.2) * free_gap_amplitude(m, omega, 9.81, 0.01);
    lanes.push_back(LaneSpec{.omega_star = omega, .c = c});
  }
  return lanes;
}

LaneResults run(const ModalModel& m, const std::vector<LaneSpec>& lanes, int transient, int record,
                Target target = Target::Scalar, int steps_per_period = 32, Precision precision = Precision::Double) {
  KernelConfig cfg;
  cfg.transient = transient;
  cfg.record = record;
  cfg.steps_per_period = steps_per_period;
  LaneResults out;
  run_lanes(m, lanes, cfg, precision, target, out);
  return out;
}

// The linear S0 response of the gap from rest (c = 0) in closed form, mode by mode: (g, g') at tau.
struct FreeGap {
  struct Mode {
    double w, zeta, f, psi;
  };
  std::vector<Mode> modes;
  double omega;

  FreeGap(const ModalModel& m, const LaneSpec& lane) : omega(lane.omega_star) {
    for (int i = 0; i < m.modes; ++i)
      modes.push_back({m.state[0].omega[i] / m.omega1, lane.xi0,
                       m.state[0].gamma[i] * lane.accel / (m.omega1 * m.omega1), m.state[0].psi[i]});
  }

  std::array<double, 2> operator()(double tau) const {
    double g = 0, gd = 0;
    const double s = std::sin(omega * tau), c = std::cos(omega * tau);
    for (const Mode& md : modes) {
      // eta'' + 2 zeta w eta' + w^2 eta = f sin(Omega tau), eta(0) = eta'(0) = 0.
      const std::complex<double> h =
          1.0 / std::complex<double>(md.w * md.w - omega * omega, 2 * md.zeta * md.w * omega);
      const double a = -md.f * h.imag(), b = -md.f * h.real() * omega;
      const double alpha = md.zeta * md.w, wd = md.w * std::sqrt(1 - md.zeta * md.zeta), bb = (b + alpha * a) / wd;
      const double e = std::exp(-alpha * tau), cd = std::cos(wd * tau), sd = std::sin(wd * tau);
      g += md.psi * (md.f * (h.real() * s + h.imag() * c) + e * (a * cd + bb * sd));
      gd += md.psi * (md.f * omega * (h.real() * c - h.imag() * s) + e * (b * cd - (alpha * bb + a * wd) * sd));
    }
    return {g, gd};
  }
};

// Root of f in [lo, hi] by bisection to the last bit, given f(lo) and f(hi) of opposite signs.
template <class F> double bisect(const F& f, double lo, double hi) {
  const bool lo_negative = f(lo) < 0;
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    if (mid <= lo || mid >= hi) break;
    ((f(mid) < 0) == lo_negative ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

// --- T-map switch over whole sweeps: no stuck lanes, consistent bookkeeping, counts as in the oracle. ---

// Checks one lane's contacts over a run from t = 0 (transient 0): ordered, disjoint, positive durations, and
// the switch count implied by them. Returns whether the lane holds a contact for more than two periods (a
// recorded one, or one still open at the end after more than two periods without a release).
bool check_lane_bookkeeping(const LaneSpec& lane, const std::vector<ImpactRecord>& imp, int64_t switches, int record) {
  const double period = 2 * kPi / lane.omega_star, t_end = record * period;
  for (size_t k = 0; k < imp.size(); ++k) {
    SCOPED_TRACE(testing::Message() << "contact " << k << " at t* = " << imp[k].time_star);
    EXPECT_GT(imp[k].duration_star, 0);
    EXPECT_GE(imp[k].time_star, 0);
    EXPECT_LE(imp[k].time_star + imp[k].duration_star, t_end);
    if (k + 1 < imp.size()) {
      EXPECT_LT(imp[k].time_star + imp[k].duration_star, imp[k + 1].time_star);
    }
  }
  // A lane at rest starts in S0 (c >= 0) or in S1 (c < 0); the initial S1 interval is not a recorded contact.
  const int start = lane.c < 0 ? 1 : 0;
  const int64_t completed = start == 0 ? switches / 2 : std::max<int64_t>(switches - 1, 0) / 2;
  EXPECT_EQ(static_cast<int64_t>(imp.size()), completed) << switches << " switches";
  const bool open_at_end = (start + switches) % 2 == 1;
  const double last_release = imp.empty() ? 0.0 : imp.back().time_star + imp.back().duration_star;
  bool long_contact = open_at_end && t_end - last_release > 2 * period;
  for (const ImpactRecord& r : imp) long_contact = long_contact || r.duration_star > 2 * period;
  return long_contact;
}

TEST(KernelEventsSwitchMap, SweepBookkeepingAtSeveralModeCounts) {
  // N = 1, 2, 8 on the paper set, and N = 2, 8 with the contact at Lm/4 (at Lm/2 the antisymmetric mode 2 has
  // psi = 0 and does not couple, so N = 2 would repeat N = 1). T01 is not orthogonal after truncation (N = 1:
  // 0.99986), so every switch leaves a residual that the gap-consistent correction must absorb without a
  // spurious re-crossing. Lanes that hold a contact for more than two periods are checked against the oracle
  // (same contacts there).
  constexpr int kRecord = 50;
  for (const auto& [n, a_frac] : {std::pair{1, 0.5}, {2, 0.5}, {2, 0.25}, {8, 0.5}, {8, 0.25}}) {
    const ModalModel m = paper_model(n, a_frac);
    const std::vector<LaneSpec> lanes = sweep_lanes(m);
    const LaneResults got = run(m, lanes, 0, kRecord);
    int busy = 0;
    for (size_t l = 0; l < lanes.size(); ++l) {
      SCOPED_TRACE(testing::Message() << "N = " << n << ", a = " << a_frac << " Lm, omega* = " << lanes[l].omega_star
                                      << ", c = " << lanes[l].c);
      ASSERT_EQ(got.status[l], kLaneOk);
      const auto imp = lane_impacts(got, l);
      busy += imp.size() >= 10;
      if (!check_lane_bookkeeping(lanes[l], imp, got.switches[l], kRecord)) continue;
      std::vector<ImpactRecord> want = odeint_impacts(m, lanes[l], 0, kRecord, 1e-12);
      // The oracle records the contact a preloaded lane starts in (tau_in = 0); the kernel leaves it out.
      if (lanes[l].c < 0 && !want.empty() && want.front().time_star == 0) want.erase(want.begin());
      ASSERT_EQ(imp.size(), want.size()) << "a long contact the oracle does not have";
      const double period = 2 * kPi / lanes[l].omega_star;
      for (size_t k = 0; k < imp.size(); ++k) {
        EXPECT_NEAR(imp[k].time_star, want[k].time_star, 1e-6 * period);
        EXPECT_NEAR(imp[k].duration_star, want[k].duration_star, 1e-6 * period);
      }
    }
    EXPECT_GE(busy, 25) << "N = " << n << ": too few lanes with 10 or more contacts to exercise the switch";
  }
}

TEST(KernelEventsSwitchMap, CountsMatchOracleAtOneAndTwoModes) {
  // Every lane of the sweep, transient 40, record 10: the same number of contacts as the Boost.Odeint oracle
  // (N = 1 on the paper set; N = 2 with the contact at Lm/4 so that both modes take part).
  for (const auto& [n, a_frac] : {std::pair{1, 0.5}, {2, 0.25}}) {
    const ModalModel m = paper_model(n, a_frac);
    const std::vector<LaneSpec> lanes = sweep_lanes(m);
    const LaneResults got = run(m, lanes, 40, 10);
    for (size_t l = 0; l < lanes.size(); ++l) {
      SCOPED_TRACE(testing::Message() << "N = " << n << ", omega* = " << lanes[l].omega_star << ", c = " << lanes[l].c);
      EXPECT_EQ(got.status[l], kLaneOk);
      EXPECT_EQ(got.offsets[l + 1] - got.offsets[l],
                static_cast<int64_t>(odeint_impacts(m, lanes[l], 40, 10, 1e-12).size()));
    }
  }
}

// --- Grazing: a penetration far shorter than a step, invisible at the step ends, is still a contact. ---

// One full batch of copies of a lane, so that on a SIMD target it runs through the batch's cheap test, not
// the tail.
std::vector<LaneSpec> batch_of(Target t, const LaneSpec& lane) {
  return std::vector<LaneSpec>(batch_width(t, Precision::Double), lane);
}

// The free response from rest of one lane over `record` periods (transient 0), and the clearances that make
// its deepest excursion penetrate by `depth` times its amplitude (below) or miss by as much (above).
struct Graze {
  double period = 0, h = 0, t_end = 0;
  double amplitude = 0;        ///< max |g| of the free response over the run
  double t_min = 0, g_min = 0; ///< the deepest local minimum of g
  double second_min = 0;       ///< the next-deepest local minimum more than a step away
  double c_below = 0,
         c_above = 0;         ///< clearances for a penetration of depth * amplitude, and a miss by as much
  double t_in = 0, t_out = 0; ///< the penetration interval at c_below

  Graze(const FreeGap& gap, double omega_star, int steps_per_period, int record, double depth) {
    period = 2 * kPi / omega_star;
    h = period / steps_per_period;
    t_end = record * period;
    const double dt = h / 64;
    g_min = std::numeric_limits<double>::infinity();
    std::vector<std::array<double, 2>> minima; // (t, g) of every local minimum, refined on g' = 0
    double prev = gap(0)[1];
    for (double t = dt; t <= t_end; t += dt) {
      const auto g = gap(t);
      amplitude = std::max(amplitude, std::abs(g[0]));
      if (prev < 0 && g[1] >= 0) {
        const double tm = bisect([&](double s) { return gap(s)[1]; }, t - dt, t);
        minima.push_back({tm, gap(tm)[0]});
        if (minima.back()[1] < g_min) t_min = tm, g_min = minima.back()[1];
      }
      prev = g[1];
    }
    second_min = std::numeric_limits<double>::infinity();
    for (const auto& [t, g] : minima)
      if (std::abs(t - t_min) > h) second_min = std::min(second_min, g);
    c_below = -g_min - depth * amplitude;
    c_above = -g_min + depth * amplitude;
    const auto f = [&](double s) { return gap(s)[0] + c_below; };
    t_in = bisect(f, t_min - h, t_min);
    t_out = bisect(f, t_min, t_min + h);
  }
};

TEST(KernelEventsGrazing, SubStepPenetrationIsRecorded) {
  // N = 8. The penetration (1e-6 and 1e-9 of the amplitude) lasts under a tenth of a step, lies between two
  // step ends, and g > 0 at every step end of the run, so a sign test at the step ends would see nothing; the
  // curvature bound sends the step to the exact re-check, which must find the contact at the analytic time on
  // every target.
  const ModalModel m = paper_model(8);
  for (double omega : {0.5, 1.7})
    for (double depth : {1e-6, 1e-9}) {
      SCOPED_TRACE(testing::Message() << "omega* = " << omega << ", depth = " << depth);
      const LaneSpec free_lane{.omega_star = omega};
      const FreeGap gap(m, free_lane);
      const Graze gz(gap, omega, 32, 20, depth);
      // The independent side: one dip below -c_below, much shorter than a step, and not at a step end.
      ASSERT_GT(gz.second_min, gz.g_min + 100 * depth * gz.amplitude);
      ASSERT_GT(gap(gz.t_min - gz.h)[0] + gz.c_below, 0);
      ASSERT_GT(gap(gz.t_min + gz.h)[0] + gz.c_below, 0);
      ASSERT_GT(gz.t_out, gz.t_in);
      ASSERT_LT(gz.t_out - gz.t_in, gz.h / 10);
      double step_end_min = std::numeric_limits<double>::infinity();
      for (int j = 0; j * gz.h <= gz.t_end; ++j) step_end_min = std::min(step_end_min, gap(j * gz.h)[0] + gz.c_below);
      ASSERT_GT(step_end_min, 0);
      EXPECT_EQ(std::floor(gz.t_in / gz.h), std::floor(gz.t_out / gz.h)) << "the dip straddles a step end";
      // The kernel: start at t_in (measured within 8e-12 of a period), duration under one step, and duration and
      // impulse those of the odeint oracle where its step-end sign checks see the contact (depth 1e-6; the plain
      // switch map leaves a gap residual of the truncation's size, so the contact is shorter than the S0 dip and
      // its impulse can take either sign). On a SIMD target the grazing lane shares its batch with lanes that miss
      // by as much (and must stay free).
      const std::vector<ImpactRecord> oracle = odeint_impacts(m, LaneSpec{.omega_star = omega, .c = gz.c_below}, 0,
                                                              20, 1e-12);
      if (depth >= 1e-6) {
        ASSERT_EQ(oracle.size(), 1u);
      }
      for (Target t : {Target::Scalar, Target::Best}) {
        SCOPED_TRACE(target_name(t));
        std::vector<LaneSpec> lanes = batch_of(t, LaneSpec{.omega_star = omega, .c = gz.c_above});
        lanes[0].c = gz.c_below;
        const LaneResults got = run(m, lanes, 0, 20, t);
        for (size_t l = 0; l < lanes.size(); ++l) ASSERT_EQ(got.status[l], kLaneOk);
        for (size_t l = 1; l < lanes.size(); ++l) EXPECT_EQ(got.switches[l], 0) << "lane " << l;
        const auto imp = lane_impacts(got, 0);
        ASSERT_GE(imp.size(), 1u) << "the sub-step penetration was missed";
        EXPECT_NEAR(imp[0].time_star, gz.t_in, 1e-10 * gz.period);
        EXPECT_GT(imp[0].duration_star, 0);
        EXPECT_LT(imp[0].duration_star, gz.h);
        if (!oracle.empty()) {
          EXPECT_NEAR(imp[0].duration_star, oracle[0].duration_star, 1e-6 * oracle[0].duration_star);
          EXPECT_NEAR(imp[0].impulse_star, oracle[0].impulse_star, 1e-6 * std::abs(oracle[0].impulse_star));
        }
      }
    }
}

TEST(KernelEventsGrazing, JustAboveGrazeNoContact) {
  // The same lanes with the clearance larger than the deepest excursion by 1e-6 of the amplitude: no contact
  // at all.
  const ModalModel m = paper_model(8);
  for (double omega : {0.5, 1.7}) {
    SCOPED_TRACE(testing::Message() << "omega* = " << omega);
    const FreeGap gap(m, LaneSpec{.omega_star = omega});
    const Graze gz(gap, omega, 32, 20, 1e-6);
    for (Target t : {Target::Scalar, Target::Best}) {
      const LaneResults got = run(m, batch_of(t, LaneSpec{.omega_star = omega, .c = gz.c_above}), 0, 20, t);
      EXPECT_EQ(got.status[0], kLaneOk);
      EXPECT_EQ(got.offsets[1], 0) << target_name(t);
      EXPECT_EQ(got.switches[0], 0) << target_name(t);
    }
  }
}

// --- Precision of event times: closed-form propagation, so the step grid only changes rounding. ---

// A copy of the lanes with accel and c scaled by 1 + 2^-40: the exact response scales with them and its
// contact times do not change, so the copy measures how much the lane amplifies rounding (large on chaotic
// lanes).
std::vector<LaneSpec> rescaled_twin(const std::vector<LaneSpec>& lanes, double f) {
  std::vector<LaneSpec> twin = lanes;
  for (LaneSpec& l : twin) l.accel *= f, l.c *= f;
  return twin;
}

TEST(KernelEventsPrecision, EventsIndependentOfStepGrid) {
  // steps_per_period 17, 32 and 64 give the same contacts to 1e-12 of a period and impulses to 1e-11
  // (measured 1.4e-13 and 2.5e-12, the latter on a weak contact of 2% of its lane's largest impulse).
  // Precondition: the lanes do not amplify rounding (the rescaled twin agrees to 1e-13 of a period); omega*
  // 0.6 with a preload fails it (chaotic: its twin drifts by 1e-9 in 50 periods) and is not used.
  const ModalModel m = paper_model(8);
  std::vector<LaneSpec> lanes;
  for (double omega : {1.0, 1.36, 1.5, 2.04, 2.2, 2.5, 3.0}) {
    const double amp = free_gap_amplitude(m, omega, 9.81, 0.01);
    for (double cf : {0.0, 0.3, -0.3}) lanes.push_back(LaneSpec{.omega_star = omega, .c = cf * amp});
  }
  const double f = 1 + std::ldexp(1.0, -40);
  const LaneResults ref = run(m, lanes, 40, 10), twin = run(m, rescaled_twin(lanes, f), 40, 10);
  int64_t total = 0;
  for (size_t l = 0; l < lanes.size(); ++l) {
    SCOPED_TRACE(testing::Message() << "twin, omega* = " << lanes[l].omega_star << ", c = " << lanes[l].c);
    const double period = 2 * kPi / lanes[l].omega_star;
    const auto a = lane_impacts(ref, l), b = lane_impacts(twin, l);
    ASSERT_EQ(a.size(), b.size());
    total += a.size();
    for (size_t k = 0; k < a.size(); ++k) EXPECT_NEAR(a[k].time_star, b[k].time_star, 1e-13 * period);
  }
  EXPECT_GT(total, 100);
  for (int spp : {17, 64}) {
    const LaneResults got = run(m, lanes, 40, 10, Target::Scalar, spp);
    for (size_t l = 0; l < lanes.size(); ++l) {
      SCOPED_TRACE(testing::Message() << spp << " steps, omega* = " << lanes[l].omega_star << ", c = " << lanes[l].c);
      EXPECT_EQ(got.status[l], kLaneOk);
      const double period = 2 * kPi / lanes[l].omega_star;
      const auto a = lane_impacts(ref, l), b = lane_impacts(got, l);
      ASSERT_EQ(a.size(), b.size());
      for (size_t k = 0; k < a.size(); ++k) {
        EXPECT_NEAR(b[k].time_star, a[k].time_star, 1e-12 * period);
        EXPECT_NEAR(b[k].duration_star, a[k].duration_star, 1e-12 * period);
        EXPECT_NEAR(b[k].impulse_star, a[k].impulse_star, 1e-11 * std::abs(a[k].impulse_star));
      }
    }
  }
}

// The first root of c + g_free from rest (the lane's first contact) within 4 periods, by bisection on the closed
// form; NaN if there is none.
double first_contact_root(const FreeGap& gap, const LaneSpec& lane) {
  const double period = 2 * kPi / lane.omega_star, dt = period / 4096;
  double t = 0;
  while (gap(t + dt)[0] + lane.c > 0 && t < 4 * period) t += dt;
  if (t >= 4 * period) return std::numeric_limits<double>::quiet_NaN();
  return bisect([&](double s) { return gap(s)[0] + lane.c; }, t, t + dt);
}

TEST(KernelEventsPrecision, FirstContactAtAnalyticRoot) {
  // Before its first contact a lane follows the linear S0 response from rest exactly, so the first contact
  // starts at the first root of c + g_free, found here by bisection on the closed form; the kernel must
  // report it to 1e-13 of a period on every step grid (measured 1e-15: the crossing is transversal, so the
  // root is well conditioned).
  const ModalModel m = paper_model(8);
  for (double omega : {0.6, 1.36, 2.04, 3.0}) {
    const LaneSpec lane{.omega_star = omega, .c = 0.3 * free_gap_amplitude(m, omega, 9.81, 0.01)};
    const FreeGap gap(m, lane);
    const double period = 2 * kPi / omega, root = first_contact_root(gap, lane);
    ASSERT_TRUE(std::isfinite(root)) << "no contact in the first 4 periods";
    ASSERT_LT(gap(root)[1], -1e-2 * omega * lane.c) << "not a transversal crossing";
    for (int spp : {17, 32, 64}) {
      SCOPED_TRACE(testing::Message() << "omega* = " << omega << ", " << spp << " steps");
      const LaneResults got = run(m, {lane}, 0, 4, Target::Scalar, spp);
      ASSERT_GE(got.offsets[1], 1);
      EXPECT_NEAR(got.impacts[0].time_star, root, 1e-13 * period);
    }
  }
}

TEST(KernelEventsPrecision, FloatFirstContactAtAnalyticRoot) {
  // The float kernel's first contact against the same analytic root, and its impulse and duration against the
  // double kernel's, on every target and step grid, in full blocks and a tail lane: float rounding of the event
  // time (t* up to 4 periods, eps 6e-8) is a few 1e-7 of a period (measured 3.7e-7; impulse 2.0e-6), so 1e-6 of a
  // period holds it with room, and the contact's impulse and duration within 1e-5 (relative, and of a period).
  const ModalModel m = paper_model(8);
  double worst_t = 0, worst_i = 0;
  for (double omega : {0.6, 1.36, 2.04, 3.0}) {
    const LaneSpec lane{.omega_star = omega, .c = 0.3 * free_gap_amplitude(m, omega, 9.81, 0.01)};
    const double period = 2 * kPi / omega, root = first_contact_root(FreeGap(m, lane), lane);
    ASSERT_TRUE(std::isfinite(root)) << "no contact in the first 4 periods";
    const std::vector<LaneSpec> lanes(17, lane); // float blocks of 16, 8 or 4 lanes, and a tail lane
    for (int spp : {17, 32, 64}) {
      const LaneResults ref = run(m, {lane}, 0, 4, Target::Scalar, spp);
      ASSERT_GE(ref.offsets[1], 1);
      const ImpactRecord& d = ref.impacts[0];
      for (Target target : available_targets()) {
        SCOPED_TRACE(testing::Message() << "omega* = " << omega << ", " << spp << " steps, " << target_name(target));
        const LaneResults got = run(m, lanes, 0, 4, target, spp, Precision::Float);
        for (size_t l = 0; l < lanes.size(); ++l) {
          ASSERT_GE(got.offsets[l + 1] - got.offsets[l], 1);
          const ImpactRecord& f = got.impacts[got.offsets[l]];
          EXPECT_NEAR(f.time_star, root, 1e-6 * period);
          EXPECT_NEAR(f.duration_star, d.duration_star, 1e-5 * period);
          EXPECT_NEAR(f.impulse_star, d.impulse_star, 1e-5 * std::abs(d.impulse_star));
          worst_t = std::max(worst_t, std::abs(f.time_star - root) / period);
          worst_i = std::max(worst_i, std::abs(f.impulse_star - d.impulse_star) / std::abs(d.impulse_star));
        }
      }
    }
  }
  std::printf("[float] first contact: time within %.2e of a period, impulse within %.2e\n", worst_t, worst_i);
}

TEST(KernelEventsPrecision, TaylorFinishIsAtRoundingInEveryPrecision) {
  // locate_root ends by taylor_advance over a Halley correction of up to taylor_finish() of the bracket (at most a
  // step h); its truncation is (w d)^4 / 24 of the mode's amplitude, which taylor_finish keeps at the precision's
  // rounding for modes up to w h = 25. Reference: the damped oscillator's closed form in long double over the same d,
  // for w h = 1 .. 25 and damping 0 .. 0.1, from unit displacement and from unit velocity (scaled by w); allowed:
  // 8 epsilon of the precision in the amplitude.
  auto check = [](auto zero) {
    using T = decltype(zero);
    using R = long double;
    const R h = 0.2L;
    const R d = static_cast<R>(kernel::detail::taylor_finish<T>()) * h;
    R worst = 0;
    for (R wh : {1.0L, 5.0L, 12.5L, 25.0L})
      for (R z : {0.0L, 0.01L, 0.1L})
        for (int start = 0; start < 2; ++start) {
          const R w = wh / h, wd = w * std::sqrt(1 - z * z), x0 = start == 0 ? 1 : 0, v0 = start == 0 ? 0 : w;
          const R e = std::exp(-z * w * d), c = std::cos(wd * d), s = std::sin(wd * d);
          const R x = e * (x0 * (c + z * w / wd * s) + v0 * s / wd);
          const R v = e * (v0 * (c - z * w / wd * s) - x0 * w * w / wd * s);
          T xt = static_cast<T>(x0), vt = static_cast<T>(v0);
          kernel::detail::taylor_advance(xt, vt, static_cast<T>(2 * z * w), static_cast<T>(w * w), static_cast<T>(d));
          worst = std::max({worst, std::abs(static_cast<R>(xt) - x), std::abs(static_cast<R>(vt) - v) / w});
        }
    EXPECT_LT(worst, 8 * static_cast<R>(std::numeric_limits<T>::epsilon())) << sizeof(T) << "-byte precision";
    std::printf("[taylor finish] %zu-byte: d = %.0e of h, error %.2e (%.2f epsilon)\n", sizeof(T),
                static_cast<double>(kernel::detail::taylor_finish<T>()), static_cast<double>(worst),
                static_cast<double>(worst / static_cast<R>(std::numeric_limits<T>::epsilon())));
  };
  check(0.0f);
  check(0.0);
  check(0.0L);
}

} // namespace
} // namespace vs::test
