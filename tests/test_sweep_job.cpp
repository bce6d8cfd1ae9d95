// The sweep job: parts of whole frequency columns put together equal one run of every lane (run_sweep, analyze_lanes,
// group_attractors and run_continuation over the whole lane list, the in-memory path), whatever the part size.
#include "model/modes.hpp"
#include "model/params.hpp"
#include "sweep/sweep_job.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>

namespace vs::test {
namespace {

const std::atomic<bool> kNoStop{false};

// Keeps parts in memory.
class MemoryStore : public PartStore {
public:
  std::vector<ColumnRange> finished() const override {
    std::vector<ColumnRange> c;
    for (const auto& [first, p] : parts) c.push_back(p.columns);
    return c;
  }
  void put(const PartResult& p) override { parts[p.columns.first] = p; }
  std::vector<LaneStart> carry(int64_t boundary, bool ascending) const override {
    for (const auto& [first, p] : parts)
      if ((ascending ? p.columns.last : p.columns.first) == boundary) return p.carry;
    ADD_FAILURE() << "no part at " << boundary;
    return {};
  }
  std::map<int64_t, PartResult> parts;
};

SweepJob small_job(int starts, int chains, bool analyze) {
  SweepJob job;
  Params p = paper2007();
  job.model = solve_modes(p).modal();
  for (int c = 0; c < chains; ++c) {
    p.damping.xi1 = 0.01 + 0.01 * c;
    job.chain_params.push_back(p);
  }
  for (int i = 0; i < 23; ++i) job.grid.push_back(0.8 + 0.11 * i); // 23: no multiple of any SIMD width
  job.starts = starts;
  job.seed = 5;
  job.spec.kernel.transient = 25;
  job.spec.kernel.record = 12;
  job.analyze = analyze;
  if (analyze) job.spec.kernel = analysis_kernel(job.spec.kernel, job.analysis);
  job.slice = {0, job.columns()};
  return job;
}

// Every lane of the job in lane order (row-major), with its start: the in-memory path's input.
void all_lanes(const SweepJob& job, std::vector<LaneSpec>& lanes, std::vector<LaneStart>& starts) {
  lanes_of(job, {0, job.columns()}, lanes, starts);
}

// Lane (r, i) of the parts, as one results set in lane order.
LaneResults joined(const SweepJob& job, const MemoryStore& s) {
  LaneResults out;
  out.offsets.assign(1, 0);
  KernelConfig kept = job.spec.kernel; // a part keeps no strobe ring (it served the analysis)
  kept.strobe = 0;
  for (int64_t r = 0; r < job.rows(); ++r)
    for (const auto& [first, p] : s.parts)
      for (int64_t j = 0; j < p.columns.width(); ++j)
        append_results(out, lane_of(p.lanes, r * p.columns.width() + j, job.model.modes, kept));
  return out;
}

void expect_same_lanes(const LaneResults& a, const LaneResults& b) {
  ASSERT_EQ(a.status, b.status);
  ASSERT_EQ(a.offsets, b.offsets);
  EXPECT_EQ(a.switches, b.switches);
  for (size_t i = 0; i < a.impacts.size(); ++i) {
    EXPECT_EQ(a.impacts[i].time_star, b.impacts[i].time_star) << i;
    EXPECT_EQ(a.impacts[i].impulse_star, b.impacts[i].impulse_star) << i;
    EXPECT_EQ(a.impacts[i].duration_star, b.impacts[i].duration_star) << i;
  }
}

TEST(SweepJob, MissingColumnsAreTheGapsBetweenFinishedRanges) {
  const std::vector<ColumnRange> gaps = missing_columns({2, 20}, {{15, 18}, {0, 4}, {4, 6}, {9, 12}});
  const std::vector<ColumnRange> want = {{6, 9}, {12, 15}, {18, 20}};
  EXPECT_EQ(gaps, want);
  EXPECT_TRUE(missing_columns({0, 5}, {{0, 5}}).empty());
  EXPECT_EQ(missing_columns({0, 5}, {}), (std::vector<ColumnRange>{{0, 5}}));
}

TEST(SweepJob, PartsOfAnySizeEqualOneRunOfAllLanes) {
  SweepJob job = small_job(1, 1, false);
  std::vector<LaneSpec> lanes;
  std::vector<LaneStart> starts;
  all_lanes(job, lanes, starts);
  const SweepResult whole = run_sweep(job.model, lanes, job.spec, kNoStop, nullptr);
  for (int64_t part : {1, 5, 7, 23, 64}) {
    job.part_lanes = part;
    MemoryStore store;
    const JobOutcome out = run_job(job, store, kNoStop, nullptr);
    EXPECT_TRUE(out.complete);
    EXPECT_EQ(out.lanes_done, 23);
    EXPECT_EQ(static_cast<int64_t>(store.parts.size()), (23 + part - 1) / part);
    expect_same_lanes(joined(job, store), whole.lanes);
  }
}

TEST(SweepJob, AutoPrecisionInPartsDecidesEveryBlockAsOneRun) {
  SweepJob job = small_job(1, 1, false);
  job.grid.clear();
  for (int i = 0; i < 203; ++i) job.grid.push_back(0.6 + 0.013 * i);
  job.slice = {0, job.columns()};
  job.auto_precision = true;
  job.spec.kernel.transient = 400; // settled P-1 lanes repeat, so their blocks stay float
  job.precision_cfg.accuracy = 1e-3;
  std::vector<LaneSpec> lanes;
  std::vector<LaneStart> starts;
  all_lanes(job, lanes, starts);
  PrecisionSelection sel;
  const SweepResult whole =
      run_sweep_auto_precision(job.model, lanes, job.spec, job.precision_cfg, kNoStop, nullptr, nullptr, sel);
  job.part_lanes = 64;
  MemoryStore store;
  ASSERT_TRUE(run_job(job, store, kNoStop, nullptr).complete);
  EXPECT_EQ(store.parts.size(), 4u);
  expect_same_lanes(joined(job, store), whole.lanes);
  std::vector<int32_t> lane_float, block_float;
  int64_t forced = 0;
  for (const auto& [first, p] : store.parts) {
    lane_float.insert(lane_float.end(), p.precision.lane_float.begin(), p.precision.lane_float.end());
    block_float.insert(block_float.end(), p.precision.block_float.begin(), p.precision.block_float.end());
    forced += p.precision.blocks_forced;
  }
  EXPECT_EQ(lane_float, sel.lane_float);
  EXPECT_EQ(block_float, sel.block_float);
  EXPECT_EQ(forced, sel.blocks_forced);
  EXPECT_GT(std::count(block_float.begin(), block_float.end(), 1), 0);
  EXPECT_GT(std::count(block_float.begin(), block_float.end(), 0), 0);
}

TEST(SweepJob, StartsChainsAndAnalysisEqualTheWholeRun) {
  SweepJob job = small_job(3, 2, true);
  std::vector<LaneSpec> lanes;
  std::vector<LaneStart> starts;
  all_lanes(job, lanes, starts);
  const SweepResult whole = run_sweep(job.model, lanes, job.spec, kNoStop, nullptr, &starts);
  const std::vector<LaneAnalysis> a = analyze_lanes(job.model, lanes, job.spec, whole, job.analysis);
  const int64_t n = job.columns(), R = job.rows();
  std::vector<std::vector<int>> groups;
  for (int c = 0; c < 2; ++c)
    for (int64_t i = 0; i < n; ++i) {
      groups.emplace_back();
      for (int k = 0; k < 3; ++k) groups.back().push_back(static_cast<int>((c * 3 + k) * n + i));
    }
  const MultiStart ms = group_attractors(job.model, whole.lanes, a, groups, job.spec.kernel.strobe, job.analysis);
  job.part_lanes = 6 * 4; // four columns of six rows per part
  MemoryStore store;
  ASSERT_TRUE(run_job(job, store, kNoStop, nullptr).complete);
  EXPECT_EQ(store.parts.size(), 6u);
  expect_same_lanes(joined(job, store), whole.lanes);
  for (int64_t r = 0; r < R; ++r)
    for (const auto& [first, p] : store.parts)
      for (int64_t j = 0; j < p.columns.width(); ++j) {
        const int64_t l = r * n + first + j, at = r * p.columns.width() + j;
        EXPECT_EQ(p.analysis[at].label_code, a[l].label_code) << l;
        EXPECT_EQ(p.analysis[at].period, a[l].period) << l;
        EXPECT_EQ(p.analysis[at].lyapunov, a[l].lyapunov) << l;
        EXPECT_EQ(p.analysis[at].floquet_max, a[l].floquet_max) << l;
        EXPECT_EQ(p.multistart.attractor[at], ms.attractor[l]) << l;
        EXPECT_EQ(p.multistart.basin_fraction[at], ms.basin_fraction[l]) << l;
        if (r < 2) {
          EXPECT_EQ(p.multistart.attractor_count[r * p.columns.width() + j], ms.attractor_count[r * n + first + j]);
        }
      }
}

TEST(SweepJob, AStoppedRunKeepsWholeColumnsAndResumesToTheSameResult) {
  SweepJob job = small_job(2, 1, false);
  job.spec.threads = 1;
  job.part_lanes = 2 * 8;
  std::vector<LaneSpec> lanes;
  std::vector<LaneStart> starts;
  all_lanes(job, lanes, starts);
  const SweepResult whole = run_sweep(job.model, lanes, job.spec, kNoStop, nullptr, &starts);
  std::atomic<bool> stop{false};
  MemoryStore store;
  int calls = 0;
  const JobOutcome first = run_job(job, store, stop, [&](int64_t done, int64_t, double) {
    if (++calls == 4 || done > 20) stop = true;
  });
  EXPECT_FALSE(first.complete);
  EXPECT_GT(first.lanes_done, 0);
  EXPECT_EQ(first.lanes_done % 2, 0); // whole columns of two rows
  stop = false;
  const JobOutcome second = run_job(job, store, stop, nullptr);
  EXPECT_TRUE(second.complete);
  EXPECT_EQ(second.lanes_run, 46 - first.lanes_done);
  expect_same_lanes(joined(job, store), whole.lanes);
}

TEST(SweepJob, ContinuationInPartsEqualsOneChainUpAndDown) {
  for (const char* dir : {"up", "down"}) {
    SweepJob job = small_job(1, 2, true);
    job.continuation = dir;
    std::vector<LaneSpec> lanes;
    std::vector<LaneStart> starts;
    all_lanes(job, lanes, starts);
    const SweepResult whole =
        run_continuation(job.model, lanes, 2, job.continuation == "up", job.spec, kNoStop, nullptr);
    job.part_lanes = 2 * 5;
    MemoryStore store;
    ASSERT_TRUE(run_job(job, store, kNoStop, nullptr).complete) << dir;
    EXPECT_EQ(store.parts.size(), 5u);
    expect_same_lanes(joined(job, store), whole.lanes);
  }
}

TEST(SweepJob, AStoppedContinuationKeepsItsFinishedSteps) {
  SweepJob job = small_job(1, 1, false);
  job.continuation = "down";
  std::vector<LaneSpec> lanes;
  std::vector<LaneStart> starts;
  all_lanes(job, lanes, starts);
  const SweepResult whole = run_continuation(job.model, lanes, 1, false, job.spec, kNoStop, nullptr);
  std::atomic<bool> stop{false};
  MemoryStore store;
  const JobOutcome first = run_job(job, store, stop, [&](int64_t done, int64_t, double) {
    if (done >= 9) stop = true;
  });
  ASSERT_FALSE(first.complete);
  EXPECT_GE(first.lanes_done, 9);
  ASSERT_EQ(store.parts.size(), 1u);
  EXPECT_EQ(store.parts.begin()->second.columns.last, 23); // down: the finished steps are the highest columns
  stop = false;
  ASSERT_TRUE(run_job(job, store, stop, nullptr).complete);
  expect_same_lanes(joined(job, store), whole.lanes);
}

} // namespace
} // namespace vs::test
