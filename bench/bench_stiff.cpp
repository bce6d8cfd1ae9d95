// Cost against contact stiffness ("Where methods fail", docs/performance.md): the same 3 lanes (omega* 1.3, 1.9,
// 2.7, N = 8, 40 periods from rest) through Boost.Odeint at tolerance 1e-10 and through the kernel (scalar double),
// for k = 1e5 .. 1e10 N/m. odeint's steps grow with k; the kernel's 32 steps per period do not.
#include "kernels/kernel_api.hpp"
#include "model/modes.hpp"
#include "model/params.hpp"
#include "support/odeint_oracle.hpp"

#include <benchmark/benchmark.h>

#include <cmath>
#include <map>
#include <vector>

namespace vs::bench {
namespace {

constexpr int kPeriods = 40;

// The paper set's modal model at N = 8 and k = 10^e N/m (solved on first use, then cached).
const ModalModel& stiff_model(int e) {
  static std::map<int, ModalModel> cache;
  auto it = cache.find(e);
  if (it == cache.end()) {
    Params p = paper2007();
    p.modes = 8;
    p.contact.k = std::pow(10.0, e);
    it = cache.emplace(e, solve_modes(p).modal()).first;
  }
  return it->second;
}

// The benchmarked lanes.
std::vector<LaneSpec> stiff_lanes() {
  return {LaneSpec{.omega_star = 1.3}, LaneSpec{.omega_star = 1.9}, LaneSpec{.omega_star = 2.7}};
}

// odeint (tol 1e-10) over the lanes at k = 10^range(0); counters: lane-periods/s, steps per lane-period.
void BM_StiffOdeint(benchmark::State& state) {
  const ModalModel& m = stiff_model(static_cast<int>(state.range(0)));
  const std::vector<LaneSpec> lanes = stiff_lanes();
  test::OdeintWork work;
  for (auto _ : state)
    for (const LaneSpec& lane : lanes)
      benchmark::DoNotOptimize(test::odeint_impacts(m, lane, kPeriods / 2, kPeriods / 2, 1e-10, &work));
  const double lane_periods = static_cast<double>(state.iterations()) * lanes.size() * kPeriods;
  state.counters["lane_periods"] = benchmark::Counter(lane_periods, benchmark::Counter::kIsRate);
  state.counters["steps_per_lane_period"] = static_cast<double>(work.steps) / lane_periods;
}
BENCHMARK(BM_StiffOdeint)->ArgName("log10k")->DenseRange(5, 10)->Unit(benchmark::kMillisecond);

// The kernel (scalar, double, 32 steps per period) over the same lanes and periods.
void BM_StiffKernel(benchmark::State& state) {
  const ModalModel& m = stiff_model(static_cast<int>(state.range(0)));
  const std::vector<LaneSpec> lanes = stiff_lanes();
  KernelConfig cfg;
  cfg.transient = kPeriods / 2;
  cfg.record = kPeriods / 2;
  cfg.drop_unexcited = false; // all N modes, as Odeint integrates them
  LaneResults out;
  for (auto _ : state) {
    run_lanes(m, lanes, cfg, Precision::Double, Target::Scalar, out);
    benchmark::DoNotOptimize(out.impacts.data());
  }
  const double lane_periods = static_cast<double>(state.iterations()) * lanes.size() * kPeriods;
  state.counters["lane_periods"] = benchmark::Counter(lane_periods, benchmark::Counter::kIsRate);
  state.counters["steps_per_lane_period"] = cfg.steps_per_period;
}
BENCHMARK(BM_StiffKernel)->ArgName("log10k")->DenseRange(5, 10)->Unit(benchmark::kMillisecond);

} // namespace
} // namespace vs::bench
