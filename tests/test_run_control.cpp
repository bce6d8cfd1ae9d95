// Interruption and progress of the kernel (RunControl) and of the sweep: a stop keeps a prefix of finished lanes,
// each equal to the same lane of an uninterrupted run, and marks the rest not run.
#include "kernels/kernel_api.hpp"
#include "model/modes.hpp"
#include "model/params.hpp"
#include "sweep/sweep.hpp"

#include "support/lane_fixtures.hpp"

#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <atomic>
#include <cstring>
#include <vector>

namespace vs::test {
namespace {

// 4099 lanes: no batch width divides it, so the interrupted run also has a scalar tail after its full blocks.
constexpr int kLanes = 4099;

const ModalModel& paper_model() {
  static const ModalModel m = solve_modes(paper2007()).modal();
  return m;
}

std::vector<LaneSpec> lanes() {
  const Params p = paper2007();
  std::vector<double> w(kLanes);
  for (int l = 0; l < kLanes; ++l) w[l] = 0.5 + 3.0 * l / (kLanes - 1);
  return lanes_for(p, paper_model().omega1, w);
}

KernelConfig config() {
  KernelConfig cfg;
  cfg.transient = 4;
  cfg.record = 4;
  cfg.strobe = 2;
  return cfg;
}

// Lanes [0, ran) equal the uninterrupted run's, bit for bit; the others are not run and hold nothing.
void expect_prefix_of(const LaneResults& got, int64_t ran, const LaneResults& all, int N) {
  ASSERT_EQ(got.status.size(), all.status.size());
  for (int64_t l = 0; l < kLanes; ++l) {
    if (l < ran) {
      ASSERT_EQ(got.status[l], all.status[l]) << "lane " << l;
      const auto a = lane_impacts(got, l), b = lane_impacts(all, l);
      ASSERT_EQ(a.size(), b.size()) << "lane " << l;
      EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(ImpactRecord)), 0) << "lane " << l;
      EXPECT_EQ(got.final_eta[l * N], all.final_eta[l * N]) << "lane " << l;
    } else {
      ASSERT_EQ(got.status[l], kLaneNotRun) << "lane " << l;
      EXPECT_EQ(got.offsets[l + 1], got.offsets[l]) << "lane " << l;
      EXPECT_EQ(got.switches[l], 0) << "lane " << l;
      for (int i = 0; i < N; ++i) EXPECT_EQ(got.final_eta[l * N + i], 0.0) << "lane " << l;
    }
  }
}

// A stop raised at the first progress report, on 2 threads and every target: the lanes run are a proper prefix, the
// reports never exceed the lanes finished, and the prefix is the uninterrupted run's.
TEST(RunControl, StopKeepsAPrefixOfFinishedLanes) {
  const std::vector<LaneSpec> ls = lanes();
  const int N = paper_model().modes;
  omp_set_num_threads(2);
  for (Target t : available_targets()) {
    SCOPED_TRACE(target_name(t));
    LaneResults all, got;
    ASSERT_EQ(run_lanes(paper_model(), ls, config(), Precision::Double, t, all), kLanes);
    std::atomic<bool> stop{false};
    std::vector<int64_t> reports;
    RunControl control{&stop, [&](int64_t done) {
                         reports.push_back(done);
                         stop = true;
                       }};
    const int64_t ran = run_lanes(paper_model(), ls, config(), Precision::Double, t, got, nullptr, &control);
    EXPECT_GT(ran, 0);
    EXPECT_LT(ran, kLanes);
    ASSERT_FALSE(reports.empty());
    for (int64_t r : reports) EXPECT_LE(r, ran);
    expect_prefix_of(got, ran, all, N);
  }
}

// Without a stop every lane runs; the reports rise and never exceed the lane count.
TEST(RunControl, ProgressRisesToTheLaneCount) {
  const std::vector<LaneSpec> ls = lanes();
  omp_set_num_threads(2);
  std::vector<int64_t> reports;
  RunControl control{nullptr, [&](int64_t done) { reports.push_back(done); }};
  LaneResults got;
  EXPECT_EQ(run_lanes(paper_model(), ls, config(), Precision::Double, Target::Best, got, nullptr, &control), kLanes);
  ASSERT_GT(reports.size(), 1u);
  EXPECT_TRUE(std::is_sorted(reports.begin(), reports.end()));
  EXPECT_LE(reports.back(), kLanes);
  EXPECT_EQ(std::count(got.status.begin(), got.status.end(), kLaneNotRun), 0);
}

// run_sweep stops inside its kernel call: lanes_done is the prefix, the file-level result is incomplete, and the
// prefix is the uninterrupted sweep's. A stop raised before the sweep runs nothing.
TEST(RunControl, SweepStopsWithinAKernelCall) {
  SweepSpec spec;
  for (int l = 0; l < kLanes; ++l) spec.omega_star.push_back(0.5 + 3.0 * l / (kLanes - 1));
  spec.kernel = config();
  spec.threads = 2;
  const std::vector<LaneSpec> ls = lanes();
  const std::atomic<bool> never{false};
  const SweepResult all = run_sweep(paper_model(), ls, spec, never, nullptr);
  ASSERT_TRUE(all.complete);
  std::atomic<bool> stop{false};
  int64_t last = 0;
  const SweepResult got = run_sweep(paper_model(), ls, spec, stop, [&](int64_t done, int64_t total, double) {
    EXPECT_EQ(total, kLanes);
    EXPECT_GE(done, last);
    last = done;
    stop = true;
  });
  EXPECT_FALSE(got.complete);
  EXPECT_GT(got.lanes_done, 0);
  EXPECT_LT(got.lanes_done, kLanes);
  EXPECT_EQ(last, got.lanes_done);
  expect_prefix_of(got.lanes, got.lanes_done, all.lanes, paper_model().modes);

  const std::atomic<bool> stopped{true};
  const SweepResult none = run_sweep(paper_model(), ls, spec, stopped, nullptr);
  EXPECT_EQ(none.lanes_done, 0);
  EXPECT_FALSE(none.complete);
  EXPECT_EQ(std::count(none.lanes.status.begin(), none.lanes.status.end(), kLaneNotRun), kLanes);
}

} // namespace
} // namespace vs::test
