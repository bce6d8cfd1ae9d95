// The one dispatch point: picks the instruction set, splits lanes into blocks and runs them with OpenMP.
#include "kernels/arch_kernels.hpp"
#include "kernels/collect_lane.hpp"
#include "kernels/exp_sincos_host.hpp"
#include "kernels/kernel_api.hpp"
#include "kernels/mode_restriction.hpp"
#include "model/excited_modes.hpp"
#include "model/modal_model.hpp"
#include "model/params.hpp"

#include <omp.h>
#include <xsimd/xsimd.hpp>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <numbers>
#include <stdexcept>
#include <type_traits>
#include <utility>

namespace vs {

namespace {

// Calls of the batch event handler in this process (summed per block, so no contention in the lane loop).
std::atomic<int64_t> g_batch_calls{0};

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

template <class T>
using BlockFn = void (*)(const kernel::KernelModel<T>&, kernel::LaneBlock<T>&, const KernelConfig&,
                         const kernel::PhaseTable<T>&);

template <class T> BlockFn<T> block_function(Target t) {
  if constexpr (std::is_same_v<T, long double>) {
    return &kernel::run_block_scalar<T>;
  } else {
    switch (t) {
    case Target::SSE2: return &kernel::run_block_sse2<T>;
    case Target::AVX2: return &kernel::run_block_avx2<T>;
    case Target::AVX512: return &kernel::run_block_avx512<T>;
    default: return &kernel::run_block_scalar<T>;
    }
  }
}

// The event code's exp/sincos for lanes in full batches of target t (the scalar path and long double keep SSE2 or
// libm: they are the reference).
template <class T> kernel::ExpSincosFn<T> exp_sincos_function(Target t) {
  if constexpr (std::is_same_v<T, long double>) {
    return nullptr;
  } else {
    switch (t) {
    case Target::SSE2: return &kernel::exp_sincos_sse2<T>;
    case Target::AVX2: return &kernel::exp_sincos_avx2<T>;
    case Target::AVX512: return &kernel::exp_sincos_avx512<T>;
    default: return nullptr;
    }
  }
}

template <class T>
int64_t run_typed(const ModalModel& model, const std::vector<LaneSpec>& lanes, const KernelConfig& cfg, Target target,
                  LaneResults& out, const std::vector<LaneStart>* starts, const RunControl* control) {
  const kernel::KernelModel<T> km = kernel::make_kernel_model<T>(model);
  const kernel::PhaseTable<T> ph(cfg.steps_per_period);
  const int n = static_cast<int>(lanes.size());
  const int W = std::is_same_v<T, long double>
                    ? 1
                    : batch_width(target, std::is_same_v<T, float> ? Precision::Float : Precision::Double);
  const int blocks = (n + W - 1) / W;
  std::vector<std::vector<ImpactRecord>> per_block(blocks); // each block's impacts, lane after lane
  std::vector<int64_t> counts(n, 0);                        // each lane's number of impacts
  const int N = model.modes;
  kernel::size_results(out, n, N, cfg);
  const BlockFn<T> batch = block_function<T>(target);
  const kernel::ExpSincosFn<T> batch_math = exp_sincos_function<T>(target);
  const std::atomic<bool>* stop = control ? control->stop : nullptr;
  const bool report = control && control->progress;
  std::vector<char> ran(blocks, 0);
  std::atomic<int64_t> done{0};
  auto first_lane = [&](int blk) { return std::min(n, blk * W); };
  std::exception_ptr failure; // the first exception of any thread: rethrown after the region, never across it
  std::atomic<bool> failed{false};
  // Full batches, the tail as one batch padded with copies of its last lane: a lane's arithmetic is then the same
  // wherever it stands in the call, so results do not depend on how a run is cut into calls.
#pragma omp parallel
  {
    kernel::LaneBlock<T> b;
    const bool reporter = report && omp_get_thread_num() == 0;
#pragma omp for schedule(monotonic : dynamic, 1) // in block order: libomp's plain dynamic is nonmonotonic
    for (int blk = 0; blk < blocks; ++blk) {
      if ((stop && stop->load(std::memory_order_relaxed)) || failed.load(std::memory_order_relaxed)) continue;
      try {
        const int first = first_lane(blk), width = std::min(W, n - first);
        b.init(km, lanes.data() + first, starts ? starts->data() + first : nullptr, width, W, cfg);
        b.exp_sincos = batch_math;
        batch(km, b, cfg, ph);
        g_batch_calls.fetch_add(b.batch_calls, std::memory_order_relaxed);
        std::vector<ImpactRecord>& mine = per_block[blk];
        size_t total = 0;
        for (int l = 0; l < width; ++l) total += static_cast<size_t>(b.count[l]);
        mine.reserve(total);
        for (int l = 0; l < width; ++l) {
          const auto* begin = b.impacts.data() + static_cast<size_t>(l) * b.capacity;
          mine.insert(mine.end(), begin, begin + b.count[l]);
          counts[first + l] = b.count[l];
          kernel::collect_lane(b, l, first + l, N, cfg, out);
        }
        ran[blk] = 1;
        const int64_t d = done.fetch_add(width, std::memory_order_relaxed) + width;
        if (reporter) control->progress(d);
      } catch (...) {
#pragma omp critical(vs_run_lanes_failure)
        if (!failure) failure = std::current_exception();
        failed.store(true);
      }
    }
  }
  if (failure) std::rethrow_exception(failure);
  // The lanes run: the blocks before the first one not run (all that ran, as blocks are handed out in order).
  int prefix = 0;
  while (prefix < blocks && ran[prefix]) ++prefix;
  const int lanes_run = prefix == blocks ? n : first_lane(prefix);
  kernel::mark_not_run(out, lanes_run, N, cfg);
  out.offsets.assign(n + 1, 0);
  for (int l = 0; l < n; ++l) out.offsets[l + 1] = out.offsets[l] + (l < lanes_run ? counts[l] : 0);
  out.impacts.clear();
  out.impacts.reserve(out.offsets[n]);
  for (int blk = 0; blk < prefix; ++blk)
    out.impacts.insert(out.impacts.end(), per_block[blk].begin(), per_block[blk].end());
  return lanes_run;
}

int64_t dispatch(const ModalModel& model, const std::vector<LaneSpec>& lanes, const KernelConfig& cfg,
                 Precision precision, Target target, LaneResults& out, const std::vector<LaneStart>* starts,
                 const RunControl* control) {
  if (precision == Precision::Double) return run_typed<double>(model, lanes, cfg, target, out, starts, control);
  if (precision == Precision::Float) return run_typed<float>(model, lanes, cfg, target, out, starts, control);
  return run_typed<long double>(model, lanes, cfg, target, out, starts, control);
}

} // namespace

int64_t batch_handler_calls() {
  return g_batch_calls.load(std::memory_order_relaxed);
}

std::vector<Target> available_targets() {
  std::vector<Target> t;
  for (Target c : {Target::Scalar, Target::SSE2, Target::AVX2, Target::AVX512})
    if (cpu_has(c)) t.push_back(c);
  return t;
}

Target best_target() {
  return available_targets().back();
}

int batch_width(Target target, Precision precision) {
  if (precision == Precision::LongDouble) return 1;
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

void append_results(LaneResults& all, const LaneResults& part) {
  if (all.offsets.empty()) all.offsets.push_back(0);
  const int64_t base = all.offsets.back();
  for (size_t l = 1; l < part.offsets.size(); ++l) all.offsets.push_back(base + part.offsets[l]);
  auto cat = [](auto& a, const auto& b) { a.insert(a.end(), b.begin(), b.end()); };
  cat(all.impacts, part.impacts);
  cat(all.status, part.status);
  cat(all.switches, part.switches);
  cat(all.final_state, part.final_state);
  cat(all.approach, part.approach);
  cat(all.gap_scale, part.gap_scale);
  cat(all.final_eta, part.final_eta);
  cat(all.final_eta_dot, part.final_eta_dot);
  cat(all.lyapunov, part.lyapunov);
  cat(all.lyapunov_err, part.lyapunov_err);
  cat(all.tangent, part.tangent);
  cat(all.strobe, part.strobe);
  cat(all.strobe_state, part.strobe_state);
  all.modes_propagated = std::max(all.modes_propagated, part.modes_propagated);
}

void append_results(LaneResults& all, LaneResults&& part) {
  if (all.offsets.size() > 1 || !all.status.empty()) return append_results(all, std::as_const(part));
  all = std::move(part);
  if (all.offsets.empty()) all.offsets.push_back(0);
}

int64_t run_lanes(const ModalModel& model, const std::vector<LaneSpec>& lanes, const KernelConfig& cfg,
                  Precision precision, Target target, LaneResults& out, const std::vector<LaneStart>* starts,
                  const RunControl* control) {
  if (starts && starts->size() != lanes.size()) throw std::invalid_argument("run_lanes: one start per lane");
  if (cfg.tangents < 0 || cfg.tangents > 2 * model.modes)
    throw std::invalid_argument("run_lanes: tangents must be in [0, 2N]");
  if (cfg.strobe < 0 || cfg.strobe > cfg.transient + cfg.record)
    throw std::invalid_argument("run_lanes: strobe must be in [0, transient + record]");
  if (!(cfg.root_tolerance >= 0 && cfg.root_tolerance < 0.5))
    throw std::invalid_argument("run_lanes: root_tolerance must be in [0, 0.5) of a step");
  if (target == Target::Best) target = best_target();
  if (!cpu_has(target)) throw std::runtime_error("instruction set " + target_name(target) + " is not available");
  if (precision == Precision::LongDouble && target != Target::Scalar)
    throw std::invalid_argument("run_lanes: long double runs on the scalar target only");
  if (cfg.drop_unexcited && cfg.tangents <= 1) {
    const ModeSubset keep = excited_modes(model);
    const int m = static_cast<int>(keep.keep[0].size());
    if (m > 0 && m < model.modes && starts_rest_outside(starts, keep, model.modes)) {
      const std::vector<LaneStart> rs = starts ? restrict_starts(*starts, keep) : std::vector<LaneStart>{};
      const int64_t run =
          dispatch(restrict_modes(model, keep), lanes, cfg, precision, target, out, starts ? &rs : nullptr, control);
      expand_results(out, keep, model.modes, cfg);
      return run;
    }
  }
  return dispatch(model, lanes, cfg, precision, target, out, starts, control);
}

} // namespace vs
