// The baseline a user would write instead of the kernel: the same sweep through Boost.Odeint's dense-output
// Dormand-Prince with bisection event location (tests/support/odeint_oracle.cpp), at tolerances 1e-6 .. 1e-13, with
// its impulse error and the kernel's against one high-precision reference so that the two can be compared at equal
// accuracy.
//
// Error measure. A lane's impulse error is max_k |I_k - I_k^ref| / max_k |I_k^ref| over its recorded contacts (relative
// to the lane's largest impulse: near-grazing contacts with impulses 1e-3 of the largest would otherwise turn an
// absolute error into a large relative one); `impulse_rel_err` is the max over lanes, `impulse_rel_err_each` the plain
// max over impacts of |I_k - I_k^ref| / |I_k^ref|. Lanes whose contact count differs from the reference's (a graze seen
// by one and not the other) cannot be compared impact by impact: `lanes_mismatched` counts them; they are left out.
//
// Reference: the scalar path in long double (x87, 64-bit mantissa) with the root tolerance of its own precision: the
// closed-form propagation leaves rounding and root location as the only errors, both about 2000 times smaller there
// than in double. Both the kernel's error (`kernel_impulse_rel_err`, widest SIMD target, double) and odeint's
// (`impulse_rel_err` at each tol) are measured against it. Equal accuracy: the loosest tol whose impulse_rel_err <=
// kernel_impulse_rel_err; where no tested tol gets there, odeint's own accuracy floor stands in: the loosest tol
// within twice the smallest impulse_rel_err of all tested tols (which favours odeint: it is then less accurate than
// the kernel, and tighter tolerances would only cost it more). tools/perf-report applies this rule.
#include "bench/odeint_sweep.hpp"
#include "bench/paper_workload.hpp"

#include <benchmark/benchmark.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <tuple>
#include <utility>
#include <vector>

namespace vs::bench {
namespace {

// Impulse differences of a run from a reference (see the file comment).
struct ImpulseError {
  double lane_rel = 0; ///< max over lanes of max |dI| / max |I_ref|
  double each_rel = 0; ///< max over impacts of |dI| / |I_ref|
  int mismatched = 0;  ///< lanes with a different contact count
};

// The impulse error of `got` against `want`, lane by lane.
ImpulseError impulse_error(const Impacts& got, const Impacts& want) {
  ImpulseError e;
  for (size_t l = 0; l < want.size(); ++l) {
    if (got[l].size() != want[l].size()) {
      ++e.mismatched;
      continue;
    }
    double diff = 0, scale = 0;
    for (size_t k = 0; k < want[l].size(); ++k) {
      const double ref = std::abs(want[l][k].impulse_star);
      const double d = std::abs(got[l][k].impulse_star - want[l][k].impulse_star);
      diff = std::max(diff, d);
      scale = std::max(scale, ref);
      if (ref > 0) e.each_rel = std::max(e.each_rel, d / ref);
    }
    if (scale > 0) e.lane_rel = std::max(e.lane_rel, diff / scale);
  }
  return e;
}

// Impacts of every lane of a kernel run.
Impacts impacts_of(const LaneResults& out) {
  Impacts r;
  for (size_t l = 0; l + 1 < out.offsets.size(); ++l)
    r.emplace_back(out.impacts.begin() + out.offsets[l], out.impacts.begin() + out.offsets[l + 1]);
  return r;
}

// The long double reference's impacts and the kernel's error (widest SIMD target, double) against them.
struct Reference {
  Impacts exact;
  ImpulseError kernel_error;
};

// The reference of (modes, lanes, periods), computed on first use and kept.
const Reference& reference(int modes, int lane_count, int periods) {
  static std::map<std::tuple<int, int, int>, Reference> cache; // benchmarks run one at a time
  const auto key = std::make_tuple(modes, lane_count, periods);
  if (auto it = cache.find(key); it != cache.end()) return it->second;
  const ModalModel& model = paper_model(modes);
  const std::vector<LaneSpec> lanes = paper_lanes(model, lane_count);
  const KernelConfig cfg = sweep_config(periods);
  Reference r;
  LaneResults exact, kernel;
  omp_set_num_threads(2);
  run_lanes(model, lanes, cfg, Precision::LongDouble, Target::Scalar, exact);
  run_lanes(model, lanes, cfg, Precision::Double, Target::Best, kernel);
  r.exact = impacts_of(exact);
  r.kernel_error = impulse_error(impacts_of(kernel), r.exact);
  return cache.emplace(key, std::move(r)).first->second;
}

// The sweep through odeint; args: tol (as -log10 tol), threads, modes, lanes, periods. Counters: lane_periods and
// impacts per second, impulse_rel_err, impulse_rel_err_each, lanes_mismatched against the long double reference, and
// the kernel's kernel_impulse_rel_err, kernel_impulse_rel_err_each, kernel_lanes_mismatched against the same.
void BM_Odeint(benchmark::State& state) {
  const double tol = std::pow(10.0, -static_cast<double>(state.range(0)));
  const int threads = static_cast<int>(state.range(1)), modes = static_cast<int>(state.range(2));
  const int lane_count = static_cast<int>(state.range(3)), periods = static_cast<int>(state.range(4));
  const ModalModel& model = paper_model(modes);
  const std::vector<LaneSpec> lanes = paper_lanes(model, lane_count);
  const KernelConfig cfg = sweep_config(periods);
  const Reference& ref = reference(modes, lane_count, periods);
  omp_set_num_threads(threads);
  Impacts got;
  for (auto _ : state) {
    got = odeint_sweep(model, lanes, cfg, tol);
    benchmark::DoNotOptimize(got.data());
  }
  const ImpulseError err = impulse_error(got, ref.exact);
  size_t impacts = 0;
  for (const auto& v : got) impacts += v.size();
  const double n = static_cast<double>(state.iterations()), lane_periods = static_cast<double>(lane_count) * periods;
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(lane_periods));
  state.counters["lane_periods"] = benchmark::Counter(n * lane_periods, benchmark::Counter::kIsRate);
  state.counters["impacts"] = benchmark::Counter(n * static_cast<double>(impacts), benchmark::Counter::kIsRate);
  state.counters["impulse_rel_err"] = err.lane_rel;
  state.counters["impulse_rel_err_each"] = err.each_rel;
  state.counters["lanes_mismatched"] = err.mismatched;
  state.counters["kernel_impulse_rel_err"] = ref.kernel_error.lane_rel;
  state.counters["kernel_impulse_rel_err_each"] = ref.kernel_error.each_rel;
  state.counters["kernel_lanes_mismatched"] = ref.kernel_error.mismatched;
}

BENCHMARK(BM_Odeint)
    ->ArgNames({"tol", "threads", "modes", "lanes", "periods"})
    ->ArgsProduct({{6, 8, 10, 11, 12, 13}, {1, 2}, {kOdeintModes}, {kOdeintLanes}, {kOdeintPeriods}})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

} // namespace
} // namespace vs::bench
