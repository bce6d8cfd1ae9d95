// The goal ratios of issue 6 measured in pairs: every iteration runs case A, then B, B and A back to back (ABBA), each
// timed on its own, so that a change of the machine's speed while the benchmarks run (other jobs on the host move
// single cases by 10 to 30 %) slows both cases of a ratio alike and cancels from it to first order. The independent
// cases (BM_Sweep, BM_Odeint) give the same ratios from their separate medians; tools/perf-report prints both.
#include "bench/odeint_sweep.hpp"
#include "bench/paper_workload.hpp"
#include "sweep/sweep.hpp"

#include <benchmark/benchmark.h>
#include <omp.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <functional>

namespace vs::bench {
namespace {

// The headline sweep: N = 8, 4096 lanes, its periods as in BM_Sweep.
constexpr int kModes = 8, kLanes = 4096;

// One timed run of a case: its lane-periods.
using Leg = std::function<double()>;

// A leg running the headline sweep on `target` in `precision` with `threads` threads (set up here, not in the leg).
Leg sweep_leg(Target target, Precision precision, int threads) {
  const ModalModel& model = paper_model(kModes);
  SweepSpec spec;
  spec.target = target;
  spec.precision = precision;
  spec.threads = threads;
  spec.kernel = sweep_config(periods_for(kLanes, kModes));
  const double work = static_cast<double>(kLanes) * (spec.kernel.transient + spec.kernel.record);
  return [&model, spec, work, lanes = paper_lanes(model, kLanes)] {
    const std::atomic<bool> stop{false};
    const SweepResult r = run_sweep(model, lanes, spec, stop, nullptr);
    benchmark::DoNotOptimize(r.lanes.impacts.data());
    return work;
  };
}

// A leg running the odeint baseline (BM_Odeint's workload) at tolerance 10^-e with `threads` threads.
Leg odeint_leg(int e, int threads) {
  const ModalModel& model = paper_model(kOdeintModes);
  return [&model, e, threads, lanes = paper_lanes(model, kOdeintLanes)] {
    omp_set_num_threads(threads);
    const Impacts got = odeint_sweep(model, lanes, sweep_config(kOdeintPeriods), std::pow(10.0, -e));
    benchmark::DoNotOptimize(got.data());
    return static_cast<double>(kOdeintLanes) * kOdeintPeriods;
  };
}

// The ABBA loop of legs a and b. Counters: a_lane_periods, b_lane_periods (per second, over all iterations) and
// speedup, b's rate over a's; the manual time is the whole ABBA round.
void paired(benchmark::State& state, const Leg& a, const Leg& b) {
  using Clock = std::chrono::steady_clock;
  double work_a = 0, work_b = 0, time_a = 0, time_b = 0;
  auto timed = [](const Leg& leg, double& work, double& time) {
    const auto t0 = Clock::now();
    work += leg();
    time += std::chrono::duration<double>(Clock::now() - t0).count();
  };
  for (auto _ : state) {
    const double before = time_a + time_b;
    timed(a, work_a, time_a);
    timed(b, work_b, time_b);
    timed(b, work_b, time_b);
    timed(a, work_a, time_a);
    state.SetIterationTime(time_a + time_b - before);
  }
  state.counters["a_lane_periods"] = work_a / time_a;
  state.counters["b_lane_periods"] = work_b / time_b;
  state.counters["speedup"] = (work_b / time_b) / (work_a / time_a);
}

// args: a_target, a_prec, a_threads, b_target, b_prec, b_threads (targets as vs::Target, prec 0 double, 1 float).
void BM_PairedSweep(benchmark::State& state) {
  auto prec = [](int64_t p) { return p == 0 ? Precision::Double : Precision::Float; };
  paired(state, sweep_leg(static_cast<Target>(state.range(0)), prec(state.range(1)), static_cast<int>(state.range(2))),
         sweep_leg(static_cast<Target>(state.range(3)), prec(state.range(4)), static_cast<int>(state.range(5))));
}

// args: tol (as -log10 tol) and threads of the odeint leg (a); b is the headline sweep (widest target, double, same
// threads).
void BM_PairedOdeint(benchmark::State& state) {
  const int threads = static_cast<int>(state.range(1));
  paired(state, odeint_leg(static_cast<int>(state.range(0)), threads),
         sweep_leg(best_target(), Precision::Double, threads));
}

// The three kernel ratios of the goals (SIMD double over scalar and float over double on 2 threads, 2 threads over 1
// in SIMD double), and the kernel over odeint at the tolerances the equal-accuracy rule can pick (BM_Odeint).
const bool registered = [] {
  const auto best = static_cast<int64_t>(best_target()), scalar = static_cast<int64_t>(Target::Scalar);
  auto* s = benchmark::RegisterBenchmark("BM_PairedSweep", BM_PairedSweep);
  s->ArgNames({"a_target", "a_prec", "a_threads", "b_target", "b_prec", "b_threads"});
  s->Args({scalar, 0, 2, best, 0, 2});
  s->Args({best, 0, 2, best, 1, 2});
  s->Args({best, 0, 1, best, 0, 2});
  auto* o = benchmark::RegisterBenchmark("BM_PairedOdeint", BM_PairedOdeint);
  o->ArgNames({"tol", "threads"})->ArgsProduct({{11, 12, 13}, {2}});
  for (auto* b : {s, o}) b->UseManualTime()->Unit(benchmark::kMillisecond);
  return true;
}();

} // namespace
} // namespace vs::bench
