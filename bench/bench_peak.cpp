// Machine peak: FP64 and FP32 fused multiply-add throughput with the widest vector unit this CPU runs, on 1 and 2
// threads, in GFLOP/s (2 flops per FMA per lane); the denominator of the kernel's fraction of peak.
#include "bench/peak_arch.hpp"

#include <benchmark/benchmark.h>
#include <omp.h>
#include <xsimd/xsimd.hpp>

#include <cstdint>
#include <string>

namespace vs::bench {
namespace {

// Rounds of kPeakChains FMAs per thread and iteration (about 10 ms at 2 FMAs per cycle and 3 GHz).
constexpr int64_t kRounds = int64_t{1} << 21;

// The widest instruction set this CPU runs, its name and its vector width in bytes.
struct PeakIsa {
  std::string name;
  int bytes;
};

// The instruction set the peak is measured with (checked at run time).
PeakIsa peak_isa() {
  const auto a = xsimd::available_architectures();
  if (a.avx512f) return {"avx512", 64};
  if (a.avx2 && a.fma3_avx2) return {"avx2", 32};
  return {"sse2", 16};
}

// kPeakChains x rounds FMAs of T on the widest instruction set.
template <class T> double run_peak(const PeakIsa& isa, int64_t rounds) {
  if (isa.bytes == 64) return peak_fma_avx512<T>(rounds);
  if (isa.bytes == 32) return peak_fma_avx2<T>(rounds);
  return peak_fma_sse2<T>(rounds);
}

// FMA throughput; args: prec (0 double, 1 float), threads. Counters: gflops (per second), width (lanes per vector).
void BM_PeakFma(benchmark::State& state) {
  const bool dbl = state.range(0) == 0;
  const int threads = static_cast<int>(state.range(1));
  const PeakIsa isa = peak_isa();
  const int width = isa.bytes / (dbl ? 8 : 4);
  double sink = 0;
  for (auto _ : state) {
#pragma omp parallel num_threads(threads) reduction(+ : sink)
    sink += dbl ? run_peak<double>(isa, kRounds) : run_peak<float>(isa, kRounds);
    benchmark::DoNotOptimize(sink);
  }
  const double flops = 2.0 * static_cast<double>(kRounds) * kPeakChains * width * threads;
  state.counters["gflops"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * flops * 1e-9, benchmark::Counter::kIsRate);
  state.counters["width"] = width;
  state.SetLabel(isa.name + (dbl ? " double" : " float"));
}

BENCHMARK(BM_PeakFma)->ArgNames({"prec", "threads"})->ArgsProduct({{0, 1}, {1, 2}})->UseRealTime();

} // namespace
} // namespace vs::bench
