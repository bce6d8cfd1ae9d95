// Register groups of steps (kernels/batch_kernel.hpp: group_batch) against the one-step-at-a-time loop they replace:
// the same numbers bit for bit on every compiled SIMD target, on lanes with contacts (groups that fail and are re-run
// step by step) and without (groups that commit); and group_batch itself on a block, for what it commits or refuses.
#include "kernels/batch_kernel.hpp"
#include "kernels/kernel_api.hpp"
#include "kernels/kernel_model.hpp"
#include "kernels/lane_block.hpp"
#include "kernels/lane_events.hpp"
#include "model/modes.hpp"
#include "model/params.hpp"

#include "support/lane_fixtures.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace vs::test {
namespace {

// 45 lanes over omega* in [0.5, 3.5] (no multiple of any batch width): every third far from the stop (c = 50 x the
// free response: no contact), the others touching or with a small clearance.
std::vector<LaneSpec> mixed_lanes(const ModalModel& m) {
  std::vector<LaneSpec> lanes;
  for (int l = 0; l < 45; ++l) {
    const double omega = 0.5 + 3.0 * l / 44, amp = free_gap_amplitude(m, omega, 9.81, 0.01);
    lanes.push_back(LaneSpec{.omega_star = omega, .c = (l % 3 == 0 ? 50.0 : (l % 3 == 1 ? 0.0 : 0.2)) * amp});
  }
  return lanes;
}

TEST(GroupSteps, EqualOneStepAtATimeOnEveryTarget) {
  const ModalModel m = solve_modes(paper2007()).modal();
  const std::vector<LaneSpec> lanes = mixed_lanes(m);
  for (Target t : available_targets()) {
    if (t == Target::Scalar) continue;
    for (Precision p : {Precision::Double, Precision::Float}) {
      SCOPED_TRACE(testing::Message() << "target " << static_cast<int>(t) << " precision " << static_cast<int>(p));
      KernelConfig cfg;
      cfg.transient = 60;
      cfg.record = 20;
      LaneResults grouped, single;
      run_lanes(m, lanes, cfg, p, t, grouped);
      cfg.group_steps = false;
      run_lanes(m, lanes, cfg, p, t, single);
      EXPECT_GT(single.offsets.back(), 500); // contacts happened
      int64_t free_switches = 0;
      for (size_t l = 0; l < lanes.size(); l += 3) free_switches += single.switches[l];
      EXPECT_EQ(free_switches, 0); // and some lanes never touched
      expect_results_identical(grouped, single);
    }
  }
}

// One SSE2 block (2 lanes in double) of the paper model from a state taken after some periods.
struct BlockCase {
  ModalModel model = solve_modes(paper2007()).modal();
  kernel::KernelModel<double> km = kernel::make_kernel_model<double>(model);
  kernel::PhaseTable<double> ph{32};
  KernelConfig cfg;
  kernel::LaneBlock<double> b;

  explicit BlockCase(double clearance_factor) {
    cfg.transient = 3;
    cfg.record = 1;
    const double omega[2] = {1.1, 2.9};
    LaneSpec lanes[2];
    for (int l = 0; l < 2; ++l)
      lanes[l] =
          LaneSpec{.omega_star = omega[l], .c = clearance_factor * free_gap_amplitude(model, omega[l], 9.81, 0.01)};
    b.init(km, lanes, nullptr, 2, 2, cfg);
    kernel::run_block<double, xsimd::sse2>(km, b, cfg, ph); // leaves the state in the A buffers, flip = false
    b.period_boundary(km, 0, false);
  }
};

TEST(GroupSteps, GroupBatchCommitsTheStepByStepStateWhenNoLaneIsFlagged) {
  constexpr int K = kernel::kGroupSteps<xsimd::sse2>;
  BlockCase c(50.0); // far from the stop: no lane can be flagged
  kernel::LaneBlock<double> ref = c.b;
  const auto v = c.b.view();
  ASSERT_TRUE((kernel::group_batch<double, xsimd::sse2, K>(v, c.ph.view(), 0, false)));
  const auto rv = ref.view();
  bool flip = false;
  for (int k = 0; k < K; ++k, flip = !flip)
    EXPECT_FALSE((kernel::step_batch<double, xsimd::sse2, false>(c.km.view(), rv, c.ph.view(), c.cfg, 0, k, flip)));
  // K is even: the step-by-step state is back in the read buffer; the group's is in the write buffer.
  EXPECT_EQ(c.b.xb, ref.xa);
  EXPECT_EQ(c.b.vb, ref.va);
  EXPECT_EQ(c.b.fprev, ref.fprev);
  EXPECT_NE(c.b.xb, c.b.xa); // it did move
}

TEST(GroupSteps, GroupBatchRefusesAndKeepsTheStartWhenALaneIsFlagged) {
  constexpr int K = kernel::kGroupSteps<xsimd::sse2>;
  BlockCase c(0.0); // touching: contacts every period
  const kernel::LaneBlock<double> before = c.b;
  int refused = 0;
  for (int k = 0; k + K <= c.cfg.steps_per_period; k += K) {
    c.b = before; // every group from the same start state, as if the period began there
    const bool committed = kernel::group_batch<double, xsimd::sse2, K>(c.b.view(), c.ph.view(), k, false);
    EXPECT_EQ(c.b.xa, before.xa); // the start state (read buffer) is untouched either way
    if (committed) continue;
    ++refused;
    EXPECT_EQ(c.b.fprev, before.fprev); // and a refused group leaves f at the start
  }
  EXPECT_GT(refused, 0);
}

} // namespace
} // namespace vs::test
