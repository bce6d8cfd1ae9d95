// The event code's exp and sincos on one evaluation's arguments: N = 8 modes plus the excitation phase for one
// block's lanes ([mode][lane] rows, as the batch handler passes them): the scalar path's SSE2 reference, xsimd's
// functions on the target and the target's exp_sincos_poly.
#include "bench/xsimd_exp_sincos.hpp"
#include "kernels/exp_sincos_host.hpp"
#include "kernels/kernel_api.hpp"

#include <benchmark/benchmark.h>

#include <random>
#include <string>
#include <vector>

namespace vs::bench {
namespace {

template <class T> using ExpSincos = void (*)(T*, T*, int, T*, T*, T*);

// Rows of one evaluation: modes N = 8 and the phase, W lanes each (W of the target's batch).
constexpr int kRows = 9;

// impl: 0 the SSE2 reference (kernels/exp_sincos_host.hpp), 1 xsimd's exp and sincos in the target's batches (the
// SSE2 reference on SSE2), 2 the target's exp_sincos_poly; target as Target;
// prec 0 double, 1 float. Arguments as the paper preset's evaluations take them: decay in [-0.2, 0], angle in
// [0, 18] rad. Counter: entries per second.
template <class T> void run(benchmark::State& state) {
  const auto target = static_cast<Target>(state.range(1));
  const int impl = static_cast<int>(state.range(0));
  ExpSincos<T> f = &kernel::exp_sincos_host<T>;
  if (impl == 1 && target == Target::AVX2) f = &xsimd_exp_sincos_avx2<T>;
  if (impl == 1 && target == Target::AVX512) f = &xsimd_exp_sincos_avx512<T>;
  if (impl == 2 && target == Target::SSE2) f = &kernel::exp_sincos_sse2<T>;
  if (impl == 2 && target == Target::AVX2) f = &kernel::exp_sincos_avx2<T>;
  if (impl == 2 && target == Target::AVX512) f = &kernel::exp_sincos_avx512<T>;
  const char* names[] = {" reference", " xsimd", " poly"};
  const int n = kRows * batch_width(target, sizeof(T) == 4 ? Precision::Float : Precision::Double);
  alignas(64) T decay[kernel::kModeSlots * 2], angle[kernel::kModeSlots * 2], e[kernel::kModeSlots * 2],
      s[kernel::kModeSlots * 2], c[kernel::kModeSlots * 2];
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> d(-0.2, 0), a(0, 18);
  for (int i = 0; i < n; ++i) decay[i] = static_cast<T>(d(rng)), angle[i] = static_cast<T>(a(rng));
  for (auto _ : state) {
    f(decay, angle, n, e, s, c);
    benchmark::DoNotOptimize(e);
    benchmark::DoNotOptimize(s);
    benchmark::DoNotOptimize(c);
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()) * n);
  state.SetLabel(target_name(target) + (sizeof(T) == 4 ? " float" : " double") + names[impl]);
}

void BM_ExpSincos(benchmark::State& state) {
  if (state.range(2) == 0)
    run<double>(state);
  else
    run<float>(state);
}

// Registers both implementations on every SIMD target this CPU runs.
const bool registered = [] {
  for (Target t : available_targets()) {
    if (t == Target::Scalar) continue;
    for (int prec : {0, 1})
      for (int impl : {0, 1, 2})
        benchmark::RegisterBenchmark("BM_ExpSincos", BM_ExpSincos)
            ->ArgNames({"impl", "target", "prec"})
            ->Args({impl, static_cast<int>(t), prec});
  }
  return true;
}();

} // namespace
} // namespace vs::bench
