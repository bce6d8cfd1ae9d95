// Throughput of a sweep of the paper preset through the ensemble kernel: lane-periods, contact events and flops per
// second for the scalar reference and the widest SIMD target, in double and float, on 1 and 2 threads; and the
// scaling curves in lanes, periods and modes.
#include "bench/flop_count.hpp"
#include "bench/paper_workload.hpp"
#include "sweep/sweep.hpp"

#include <benchmark/benchmark.h>

#include <atomic>
#include <cstdint>
#include <string>
#include <vector>

namespace vs::bench {
namespace {

// The sweep settings of a BM_Sweep-style case from its arguments (target, prec, threads, modes, lanes, periods).
SweepSpec spec_of(const benchmark::State& state) {
  SweepSpec spec;
  spec.target = static_cast<Target>(state.range(0));
  spec.precision = state.range(1) == 0 ? Precision::Double : Precision::Float;
  spec.threads = static_cast<int>(state.range(2));
  spec.kernel = sweep_config(static_cast<int>(state.range(5)));
  return spec;
}

// One sweep of `lanes` lanes over `periods` periods; args: target (vs::Target as int), prec (0 double, 1 float),
// threads, modes, lanes, periods. Counters: lane_periods, events (state switches, i.e. contact starts and ends),
// impacts (recorded contacts), gflops (flop count of the vector loop, flop_count.hpp) per second; batch_width.
void sweep_case(benchmark::State& state, bool drop_unexcited) {
  SweepSpec spec = spec_of(state);
  spec.kernel.drop_unexcited = drop_unexcited;
  const Target target = spec.target;
  const Precision precision = spec.precision;
  const int modes = static_cast<int>(state.range(3));
  const int lane_count = static_cast<int>(state.range(4)), periods = static_cast<int>(state.range(5));
  const ModalModel& model = paper_model(modes);
  const std::vector<LaneSpec> lanes = paper_lanes(model, lane_count);
  const std::atomic<bool> stop{false};
  SweepResult r;
  for (auto _ : state) {
    r = run_sweep(model, lanes, spec, stop, nullptr);
    benchmark::DoNotOptimize(r.lanes.impacts.data());
  }
  int64_t switches = 0, failed = 0;
  for (size_t l = 0; l < lanes.size(); ++l) {
    switches += r.lanes.switches[l];
    failed += r.lanes.status[l] != kLaneOk;
  }
  const double n = static_cast<double>(state.iterations());
  const double lane_periods = static_cast<double>(lane_count) * periods;
  const double lane_steps = lane_periods * spec.kernel.steps_per_period;
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(lane_periods));
  state.counters["lane_periods"] = benchmark::Counter(n * lane_periods, benchmark::Counter::kIsRate);
  state.counters["events"] = benchmark::Counter(n * static_cast<double>(switches), benchmark::Counter::kIsRate);
  state.counters["impacts"] =
      benchmark::Counter(n * static_cast<double>(r.lanes.impacts.size()), benchmark::Counter::kIsRate);
  state.counters["gflops"] = benchmark::Counter(n * lane_steps * flops_per_lane_step(r.lanes.modes_propagated) * 1e-9,
                                                benchmark::Counter::kIsRate);
  state.counters["batch_width"] = batch_width(target, precision);
  state.counters["lanes_failed"] = static_cast<double>(failed);
  state.counters["modes_propagated"] = r.lanes.modes_propagated;
  state.SetLabel(target_name(target) + (precision == Precision::Double ? " double" : " float"));
}

// The sweep on all N modes (the kernel's cost at N, as Odeint integrates them).
void BM_Sweep(benchmark::State& state) {
  sweep_case(state, false);
}

// The sweep as a user runs it: the modes nothing excites (the paper structure's antisymmetric half) are dropped;
// counters as BM_Sweep, the flop count that of the modes propagated.
void BM_SweepDropped(benchmark::State& state) {
  sweep_case(state, true);
}

// The propagate-and-detect loop alone: the BM_Sweep workload (args as there) with a clearance of 1 m, which no lane
// reaches, so the run is the vector loop and its per-period detector refresh (no event work). Counters as BM_Sweep;
// an error if any lane switched.
void BM_Loop(benchmark::State& state) {
  const SweepSpec spec = spec_of(state);
  const int modes = static_cast<int>(state.range(3));
  const int lane_count = static_cast<int>(state.range(4)), periods = static_cast<int>(state.range(5));
  const ModalModel& model = paper_model(modes);
  std::vector<LaneSpec> lanes = paper_lanes(model, lane_count);
  for (LaneSpec& l : lanes) l.c = 1.0;
  const std::atomic<bool> stop{false};
  SweepResult r;
  for (auto _ : state) {
    r = run_sweep(model, lanes, spec, stop, nullptr);
    benchmark::DoNotOptimize(r.lanes.switches.data());
  }
  for (size_t l = 0; l < lanes.size(); ++l)
    if (r.lanes.switches[l] != 0 || r.lanes.status[l] != kLaneOk) state.SkipWithError("a lane left the free loop");
  const double n = static_cast<double>(state.iterations());
  const double lane_periods = static_cast<double>(lane_count) * periods;
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(lane_periods));
  state.counters["lane_periods"] = benchmark::Counter(n * lane_periods, benchmark::Counter::kIsRate);
  state.counters["gflops"] = benchmark::Counter(
      n * lane_periods * spec.kernel.steps_per_period * flops_per_lane_step(modes) * 1e-9, benchmark::Counter::kIsRate);
  state.counters["batch_width"] = batch_width(spec.target, spec.precision);
  state.SetLabel(target_name(spec.target) + (spec.precision == Precision::Double ? " double" : " float"));
}

// Registers every (target, precision) x threads x modes x lanes case up to 4096 lanes (one family per target,
// precision and thread count, all named BM_Sweep), and the SIMD sweeps of 16384 and 65536 lanes at N = 2 on 2 threads
// over 2 periods: at that size even 2 periods from rest take a second or more, and they measure mostly the start.
const bool registered = [] {
  const auto best = static_cast<int64_t>(best_target());
  const int64_t kinds[3][2] = {{static_cast<int64_t>(Target::Scalar), 0}, {best, 0}, {best, 1}};
  for (const auto& kind : kinds)
    for (int64_t threads : {1, 2}) {
      auto* b = benchmark::RegisterBenchmark("BM_Sweep", BM_Sweep);
      b->ArgNames({"target", "prec", "threads", "modes", "lanes", "periods"});
      for (int64_t modes : {2, 4, 8, 16, 32})
        for (int64_t lanes = 64; lanes <= 4096; lanes *= 4) {
          const int64_t periods = periods_for(static_cast<int>(lanes), static_cast<int>(modes));
          b->Args({kind[0], kind[1], threads, modes, lanes, periods});
        }
      if (threads == 2 && kind[0] != static_cast<int64_t>(Target::Scalar))
        for (int64_t lanes : {16384, 65536}) b->Args({kind[0], kind[1], threads, 2, lanes, 2});
      b->UseRealTime()->Unit(benchmark::kMillisecond);
    }
  auto* dropped = benchmark::RegisterBenchmark("BM_SweepDropped", BM_SweepDropped);
  dropped->ArgNames({"target", "prec", "threads", "modes", "lanes", "periods"});
  for (const auto& kind : kinds)
    for (int64_t threads : {1, 2}) dropped->Args({kind[0], kind[1], threads, 8, 4096, 40});
  dropped->UseRealTime()->Unit(benchmark::kMillisecond);
  // The loop alone: 4096 lanes, N = 8, 200 periods (about as long as one BM_Sweep case), every kind on 1 and 2 threads.
  auto* loop = benchmark::RegisterBenchmark("BM_Loop", BM_Loop);
  loop->ArgNames({"target", "prec", "threads", "modes", "lanes", "periods"});
  for (const auto& kind : kinds)
    for (int64_t threads : {1, 2}) loop->Args({kind[0], kind[1], threads, 8, 4096, 200});
  loop->UseRealTime()->Unit(benchmark::kMillisecond);
  return true;
}();

// The scaling curves of tools/perf-report (docs/perf/scaling-*.png): the SIMD double sweep on 1 thread with one knob
// varied and the others fixed, so that the mix of start-from-rest and steady periods is the same along a curve.
// BM_ScaleLanes: 64 .. 65536 lanes at N = 8, 10 periods; BM_ScalePeriods: 10 .. 160 periods of 1024 lanes at N = 8;
// BM_ScaleModes: N = 2 .. 32 at 512 lanes, 80 periods (the first periods from rest cost more the more modes are
// excited; over 80 periods they weigh little). Arguments and counters as BM_Sweep.
const bool registered_scaling = [] {
  const auto best = static_cast<int64_t>(best_target());
  const std::vector<std::string> names = {"target", "prec", "threads", "modes", "lanes", "periods"};
  auto* lanes = benchmark::RegisterBenchmark("BM_ScaleLanes", BM_Sweep)->ArgNames(names);
  for (int64_t n = 64; n <= 65536; n *= 4) lanes->Args({best, 0, 1, 8, n, 10});
  auto* periods = benchmark::RegisterBenchmark("BM_ScalePeriods", BM_Sweep)->ArgNames(names);
  for (int64_t p = 10; p <= 160; p *= 2) periods->Args({best, 0, 1, 8, 1024, p});
  auto* modes = benchmark::RegisterBenchmark("BM_ScaleModes", BM_Sweep)->ArgNames(names);
  for (int64_t n : {2, 4, 8, 12, 16, 24, 32}) modes->Args({best, 0, 1, n, 512, 80});
  for (auto* b : {lanes, periods, modes}) b->UseRealTime()->Unit(benchmark::kMillisecond);
  return true;
}();

} // namespace
} // namespace vs::bench
