// The batch event handler (kernels/batch_events.hpp: a block's flagged lanes in lock step, evaluations and switches
// in SIMD across lanes) against the per-lane handler it replaces: the same numbers bit for bit on every compiled SIMD
// target, in double and float, on lanes that touch, clear, are preloaded, or graze (where intervals need bisection
// and lanes leave the lock step for the per-lane code).
#include "kernels/batch_kernel.hpp"
#include "kernels/kernel_api.hpp"
#include "kernels/kernel_model.hpp"
#include "kernels/lane_block.hpp"
#include "kernels/lane_events.hpp"
#include "model/modes.hpp"
#include "model/params.hpp"

#include "support/lane_fixtures.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

namespace vs::test {
namespace {

// 43 lanes (no multiple of any batch width): omega* over [0.5, 3.5] cycling a touching, open and preloaded gap, and
// 7 lanes just below the paper set's grazing frequency (2.3912714, tests/test_fail_grazing.cpp).
std::vector<LaneSpec> event_lanes(const ModalModel& m) {
  std::vector<LaneSpec> lanes;
  for (int l = 0; l < 36; ++l) {
    const double omega = 0.5 + 3.0 * l / 35, amp = free_gap_amplitude(m, omega, 9.81, 0.01);
    lanes.push_back(LaneSpec{.omega_star = omega, .c = (l % 3 == 0 ? 0.0 : (l % 3 == 1 ? 0.2 : -0.2)) * amp});
  }
  for (int l = 0; l < 7; ++l) lanes.push_back(LaneSpec{.omega_star = 2.3912714477 - std::pow(10.0, -3.0 - l)});
  return lanes;
}

// Whole runs with the batch handler (which must have run) and with the per-lane one on every SIMD target and
// precision, compared bit for bit: `lanes` of `p` over transient + record periods, at most `per_period` impacts
// recorded per period, `steps` steps per period. Returns how many lanes of the last run ended with `status`.
int expect_batch_equals_per_lane(const ModalModel& m, const std::vector<LaneSpec>& lanes, int transient, int record,
                                 int per_period = 16, int32_t status = kLaneOk, int steps = 32) {
  int with_status = 0;
  for (Target t : available_targets()) {
    if (t == Target::Scalar) continue;
    for (Precision prec : {Precision::Double, Precision::Float}) {
      SCOPED_TRACE(testing::Message() << "target " << static_cast<int>(t) << " precision " << static_cast<int>(prec));
      KernelConfig cfg;
      cfg.transient = transient;
      cfg.record = record;
      cfg.max_impacts_per_period = per_period;
      cfg.steps_per_period = steps;
      LaneResults batch, single;
      const int64_t calls0 = batch_handler_calls();
      run_lanes(m, lanes, cfg, prec, t, batch);
      const int64_t calls1 = batch_handler_calls();
      cfg.batch_events = false;
      run_lanes(m, lanes, cfg, prec, t, single);
      EXPECT_GT(calls1, calls0) << "the batch handler never ran";
      EXPECT_EQ(batch_handler_calls(), calls1) << "the per-lane reference ran the batch handler";
      int64_t switches = 0;
      for (int64_t s : single.switches) switches += s;
      EXPECT_GT(switches, 100);
      expect_results_identical(batch, single);
      with_status = static_cast<int>(std::count(single.status.begin(), single.status.end(), status));
    }
  }
  return with_status;
}

TEST(BatchEvents, EqualThePerLaneHandlerOnEveryTarget) {
  const ModalModel m = solve_modes(paper2007()).modal();
  expect_batch_equals_per_lane(m, event_lanes(m), 150, 30);
}

// One and two modes per state (the shortest mode loops), a stiff stop at N = 8 with switch maps scaled to gain energy
// (T01 x 1.25), where lanes end as diverged (status 5), and a recording capacity of one impact per period (overflow).
TEST(BatchEvents, EqualThePerLaneHandlerAtEdges) {
  for (int modes : {1, 2}) {
    SCOPED_TRACE(testing::Message() << "modes " << modes);
    Params p = paper2007();
    p.modes = modes;
    std::vector<LaneSpec> lanes;
    for (int l = 0; l < 29; ++l) lanes.push_back(LaneSpec{.omega_star = 0.5 + 3.0 * l / 28});
    expect_batch_equals_per_lane(solve_modes(p).modal(), lanes, 80, 20);
  }
  Params stiff_params = paper2007();
  stiff_params.contact.k = 1e10;
  ModalModel stiff = solve_modes(stiff_params).modal();
  stiff.T01 *= 1.25;
  std::vector<LaneSpec> lanes;
  for (int l = 0; l < 21; ++l) lanes.push_back(LaneSpec{.omega_star = 0.5 + 3.0 * l / 20});
  {
    SCOPED_TRACE("stiff");
    EXPECT_GT(expect_batch_equals_per_lane(stiff, lanes, 60, 10, 16, kLaneDiverged), 0);
  }
  SCOPED_TRACE("overflow");
  const ModalModel m = solve_modes(paper2007()).modal();
  EXPECT_GT(expect_batch_equals_per_lane(m, event_lanes(m), 40, 20, 1, kLaneImpactOverflow), 0);
}

// A second switch in one step of a block (rare: the interval after a contact's start holds its end and passes the
// convexity test): N = 2, a stiff stop (k = 1e9 N/m: short contacts) and 64 steps per period, 512 lanes. The lanes
// of the block that completed the step at the first switch keep their step ends (the switch once used their buffers
// as scratch: an AVX-512 double lane near omega* 2.78 then ran on from a wrong state, one contact more).
TEST(BatchEvents, EqualThePerLaneHandlerAtASecondSwitchInAStep) {
  Params p = paper2007();
  p.modes = 2;
  p.contact.k = 1e9;
  std::vector<LaneSpec> lanes;
  for (int l = 0; l < 512; ++l) lanes.push_back(LaneSpec{.omega_star = 0.5 + 3.0 * l / 511});
  expect_batch_equals_per_lane(solve_modes(p).modal(), lanes, 10, 10, 16, kLaneOk, 64);
}

// A grid of models and grids: N = 2 .. 8, k = 1e5 .. 1e10 N/m, 16 .. 64 steps per period, 97 lanes over [0.5, 3.5],
// 20 + 10 periods from rest. Before the fix of the second switch (above), 54 of these 36 x 6 runs differed: 9 of the
// 36 models on every target and precision, among them N = 4 at k = 1e9 on the default 32 steps.
TEST(BatchEvents, EqualThePerLaneHandlerOverAGridOfModels) {
  std::vector<LaneSpec> lanes;
  for (int l = 0; l < 97; ++l) lanes.push_back(LaneSpec{.omega_star = 0.5 + 3.0 * l / 96});
  for (int modes : {2, 4, 8})
    for (double k : {1e5, 1e8, 1e9, 1e10})
      for (int steps : {16, 32, 64}) {
        SCOPED_TRACE(testing::Message() << "modes " << modes << " k " << k << " steps " << steps);
        Params p = paper2007();
        p.modes = modes;
        p.contact.k = k;
        expect_batch_equals_per_lane(solve_modes(p).modal(), lanes, 20, 10, 16, kLaneOk, steps);
      }
}

// One SSE2 block (2 lanes in double, close in frequency, touching: they switch in the same steps) taken through the
// steps of a period from the same state twice, by step_batch with the batch handler and with the per-lane one: every
// array of the block equal after each step, and steps where both lanes switched (the batch handler ran) do occur.
TEST(BatchEvents, BlockStepEqualsPerLaneStepOnSse2) {
  static_assert(kernel::kBatchEventMinLanes <= 2, "two flagged lanes must take the batch handler");
  const ModalModel model = solve_modes(paper2007()).modal();
  const kernel::KernelModel<double> km = kernel::make_kernel_model<double>(model);
  const kernel::PhaseTable<double> ph(32);
  KernelConfig cfg;
  cfg.transient = 20;
  cfg.record = 2;
  LaneSpec lanes[2] = {LaneSpec{.omega_star = 1.36}, LaneSpec{.omega_star = 1.3605}};
  kernel::LaneBlock<double> start;
  start.init(km, lanes, nullptr, 2, 2, cfg);
  cfg.transient = 10, cfg.record = 1; // settle for 11 periods first
  kernel::run_block<double, xsimd::sse2>(km, start, cfg, ph);
  cfg.transient = 0, cfg.record = 22;
  int both_switched = 0;
  bool flip = false;
  for (int k = 0; k < 32; ++k, flip = !flip) {
    kernel::LaneBlock<double> a = start, b = start;
    KernelConfig off = cfg;
    off.batch_events = false;
    kernel::step_batch<double, xsimd::sse2, false>(km.view(), a.view(), ph.view(), cfg, 11, k, flip);
    kernel::step_batch<double, xsimd::sse2, false>(km.view(), b.view(), ph.view(), off, 11, k, flip);
    EXPECT_EQ(a.xa, b.xa) << k;
    EXPECT_EQ(a.xb, b.xb) << k;
    EXPECT_EQ(a.va, b.va) << k;
    EXPECT_EQ(a.vb, b.vb) << k;
    EXPECT_EQ(a.state, b.state) << k;
    EXPECT_EQ(a.switches, b.switches) << k;
    EXPECT_EQ(a.count, b.count) << k;
    EXPECT_EQ(a.status, b.status) << k;
    EXPECT_EQ(a.fprev, b.fprev) << k;
    EXPECT_EQ(a.curvature, b.curvature) << k;
    EXPECT_EQ(a.jerk, b.jerk) << k;
    EXPECT_EQ(a.noise, b.noise) << k;
    EXPECT_EQ(a.phi_cur, b.phi_cur) << k;
    EXPECT_EQ(a.tau_in, b.tau_in) << k;
    EXPECT_EQ(a.q_in, b.q_in) << k;
    EXPECT_EQ(std::memcmp(a.impacts.data(), b.impacts.data(), a.impacts.size() * sizeof(ImpactRecord)), 0) << k;
    both_switched += a.switches[0] > start.switches[0] && a.switches[1] > start.switches[1];
    start = std::move(a);
  }
  EXPECT_GT(both_switched, 0);
}

} // namespace
} // namespace vs::test
