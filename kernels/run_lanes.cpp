// The one dispatch point: picks the instruction set, splits lanes into blocks and runs them with OpenMP.
#include "kernels/arch_kernels.hpp"
#include "kernels/kernel_api.hpp"

#include <xsimd/xsimd.hpp>

#include <stdexcept>

namespace vs {

namespace {

bool cpu_has(Target t) {
  const auto a = xsimd::available_architectures();
  switch (t) {
  case Target::Scalar: return true;
  case Target::SSE2: return a.sse2;
  case Target::AVX2: return a.avx2 && a.fma3_avx2;
  case Target::AVX512: return a.avx512f;
  case Target::Best: return true;
  }
  return false;
}

template <class T> using BlockFn = void (*)(const kernel::KernelModel<T>&, kernel::LaneBlock<T>&,
                                             const KernelConfig&, const kernel::PhaseTable<T>&);

template <class T> BlockFn<T> block_function(Target t) {
  switch (t) {
  case Target::SSE2: return &kernel::run_block_sse2<T>;
  case Target::AVX2: return &kernel::run_block_avx2<T>;
  case Target::AVX512: return &kernel::run_block_avx512<T>;
  default: return &kernel::run_block_scalar<T>;
  }
}

template <class T>
void run_typed(const ModalModel& model, const std::vector<LaneSpec>& lanes, const KernelConfig& cfg, Target target,
               LaneResults& out) {
  const kernel::KernelModel<T> km = kernel::make_kernel_model<T>(model);
  const kernel::PhaseTable<T> ph(cfg.steps_per_period);
  const int n = static_cast<int>(lanes.size());
  const int W = batch_width(target, std::is_same_v<T, float> ? Precision::Float : Precision::Double);
  const int full = n / W, blocks = full + (n % W);
  std::vector<std::vector<ImpactRecord>> per_lane(n);
  out.status.assign(n, kLaneOk);
  out.switches.assign(n, 0);
  const BlockFn<T> batch = block_function<T>(target), scalar = block_function<T>(Target::Scalar);
  // Full batches first, then the tail one lane at a time on the scalar path.
#pragma omp parallel
  {
    kernel::LaneBlock<T> b;
#pragma omp for schedule(dynamic, 1)
    for (int blk = 0; blk < blocks; ++blk) {
      const bool tail = blk >= full;
      const int first = tail ? full * W + (blk - full) : blk * W, width = tail ? 1 : W;
      b.init(km, lanes.data() + first, width, width, cfg);
      (tail ? scalar : batch)(km, b, cfg, ph);
      for (int l = 0; l < width; ++l) {
        const auto* begin = b.impacts.data() + static_cast<size_t>(l) * b.capacity;
        per_lane[first + l].assign(begin, begin + b.count[l]);
        out.status[first + l] = b.status[l];
        out.switches[first + l] = b.switches[l];
      }
    }
  }
  out.offsets.assign(n + 1, 0);
  for (int l = 0; l < n; ++l) out.offsets[l + 1] = out.offsets[l] + static_cast<int64_t>(per_lane[l].size());
  out.impacts.clear();
  out.impacts.reserve(out.offsets[n]);
  for (const auto& v : per_lane) out.impacts.insert(out.impacts.end(), v.begin(), v.end());
}

} // namespace

std::vector<Target> available_targets() {
  std::vector<Target> t;
  for (Target c : {Target::Scalar, Target::SSE2, Target::AVX2, Target::AVX512})
    if (cpu_has(c)) t.push_back(c);
  return t;
}

Target best_target() { return available_targets().back(); }

int batch_width(Target target, Precision precision) {
  const int per_128 = precision == Precision::Double ? 2 : 4;
  switch (target == Target::Best ? best_target() : target) {
  case Target::SSE2: return per_128;
  case Target::AVX2: return 2 * per_128;
  case Target::AVX512: return 4 * per_128;
  default: return 1;
  }
}

std::string target_name(Target target) {
  switch (target == Target::Best ? best_target() : target) {
  case Target::SSE2: return "sse2";
  case Target::AVX2: return "avx2";
  case Target::AVX512: return "avx512";
  default: return "scalar";
  }
}

void run_lanes(const ModalModel& model, const std::vector<LaneSpec>& lanes, const KernelConfig& cfg,
               Precision precision, Target target, LaneResults& out) {
  if (target == Target::Best) target = best_target();
  if (!cpu_has(target)) throw std::runtime_error("instruction set " + target_name(target) + " is not available");
  if (precision == Precision::Double)
    run_typed<double>(model, lanes, cfg, target, out);
  else
    run_typed<float>(model, lanes, cfg, target, out);
}

} // namespace vs
