// GPU throughput of the paper preset's sweep for 2^14 .. 2^22 lanes (lane-periods/s, events/s), printed beside the
// CPU's figure (best SIMD target, all threads) measured in the same run. Used by tools/gpu-check.
//   vibrosweep_gpu_bench [--periods P] [--min-log2 A] [--max-log2 B] [--cpu-lanes L] [--budget S]
#include "kernels/cuda_backend.hpp"
#include "kernels/kernel_api.hpp"
#include "model/modes.hpp"
#include "model/params.hpp"
#include "sweep/sweep.hpp"

#include <omp.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

namespace {

struct Figures {
  double seconds = 0, kernel_seconds = 0;
  int64_t switches = 0, impacts = 0;
};

std::vector<vs::LaneSpec> lanes(const vs::ModalModel& m, int64_t n) {
  std::vector<double> grid(n);
  for (int64_t l = 0; l < n; ++l) grid[l] = 0.5 + 3.0 * static_cast<double>(l) / static_cast<double>(n - 1);
  return vs::lanes_for(vs::paper2007(), m.omega1, grid);
}

Figures tally(const vs::LaneResults& r, double seconds, double kernel_seconds) {
  Figures f{seconds, kernel_seconds, 0, static_cast<int64_t>(r.impacts.size())};
  for (int64_t s : r.switches) f.switches += s;
  return f;
}

} // namespace

int main(int argc, char** argv) {
  int periods = 20, min_log2 = 14, max_log2 = 22;
  int64_t cpu_lanes = 1 << 16;
  double budget = 240; // seconds of GPU runs before larger sizes are skipped
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    const double v = std::atof(argv[i + 1]);
    if (a == "--periods")
      periods = static_cast<int>(v);
    else if (a == "--min-log2")
      min_log2 = static_cast<int>(v);
    else if (a == "--max-log2")
      max_log2 = static_cast<int>(v);
    else if (a == "--cpu-lanes")
      cpu_lanes = static_cast<int64_t>(v);
    else if (a == "--budget")
      budget = v;
    else {
      std::fprintf(stderr, "vibrosweep_gpu_bench: unknown option %s\n", a.c_str());
      return 2;
    }
  }
  const std::string why = vs::cuda_unavailable();
  if (!why.empty()) {
    std::fprintf(stderr, "vibrosweep_gpu_bench: %s\n", why.c_str());
    return 2;
  }
  const vs::ModalModel m = vs::solve_modes(vs::paper2007()).modal();
  vs::KernelConfig cfg;
  cfg.transient = periods / 2;
  cfg.record = periods - periods / 2;
  using clock = std::chrono::steady_clock;

  // CPU: best SIMD target, every thread, double.
  const std::vector<vs::LaneSpec> cl = lanes(m, cpu_lanes);
  vs::LaneResults cr;
  const auto t0 = clock::now();
  vs::run_lanes(m, cl, cfg, vs::Precision::Double, vs::Target::Best, cr);
  const double cs = std::chrono::duration<double>(clock::now() - t0).count();
  const Figures cpu = tally(cr, cs, cs);
  const double cpu_lp = static_cast<double>(cpu_lanes) * periods / cpu.seconds;
  std::printf("device: %s; paper2007 (N = %d), %d periods (%d transient), double\n", vs::cuda_device_name().c_str(),
              m.modes, periods, cfg.transient);
  std::printf("CPU: %s, %d threads, %lld lanes: %.4g lane-periods/s, %.4g events/s\n",
              vs::target_name(vs::Target::Best).c_str(), omp_get_max_threads(), static_cast<long long>(cpu_lanes),
              cpu_lp, static_cast<double>(cpu.switches) / cpu.seconds);
  std::printf("%10s %9s %16s %16s %16s %16s %9s\n", "lanes", "prec", "GPU lane-per/s", "GPU events/s",
              "kernel lane-p/s", "CPU lane-per/s", "GPU/CPU");
  double spent = 0;
  for (int e = min_log2; e <= max_log2; ++e)
    for (vs::Precision p : {vs::Precision::Double, vs::Precision::Float}) {
      if (spent > budget) {
        std::printf("%10lld %9s   skipped: the %.0f s budget is spent\n", 1LL << e,
                    p == vs::Precision::Double ? "double" : "float", budget);
        continue;
      }
      const int64_t n = int64_t{1} << e;
      const std::vector<vs::LaneSpec> gl = lanes(m, n);
      vs::LaneResults gr;
      vs::GpuRunStats st;
      vs::run_lanes_cuda(m, gl, cfg, p, gr, nullptr, &st);
      spent += st.total_seconds;
      const Figures g = tally(gr, st.total_seconds, st.kernel_seconds);
      const double lp = static_cast<double>(n) * periods / g.seconds;
      std::printf("%10lld %9s %16.4g %16.4g %16.4g %16.4g %9.2f\n", static_cast<long long>(n),
                  p == vs::Precision::Double ? "double" : "float", lp, static_cast<double>(g.switches) / g.seconds,
                  static_cast<double>(n) * periods / g.kernel_seconds, cpu_lp, lp / cpu_lp);
      std::fflush(stdout);
    }
  return 0;
}
