#include "sweep/precision_selection.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

namespace vs {

namespace {

// The entries of v at the given indices.
template <class T> std::vector<T> subset(const std::vector<T>& v, const std::vector<int64_t>& idx) {
  std::vector<T> out;
  out.reserve(idx.size());
  for (int64_t i : idx) out.push_back(v[i]);
  return out;
}

// Whether the recorded impulses of lane l repeat, to tol of the lane's largest, with a cycle of at most 32
// impacts seen at least twice (a lane without impacts repeats trivially).
bool impulses_repeat(const LaneResults& r, int64_t l, double tol) {
  const ImpactRecord* imp = r.impacts.data() + r.offsets[l];
  const int64_t count = r.offsets[l + 1] - r.offsets[l];
  if (count == 0) return true;
  double scale = 0;
  for (int64_t k = 0; k < count; ++k) scale = std::max(scale, std::abs(imp[k].impulse_star));
  for (int64_t q = 1; q <= std::min<int64_t>(32, count / 2); ++q) {
    bool repeats = true;
    for (int64_t k = 0; k + q < count && repeats; ++k)
      repeats = std::abs(imp[k + q].impulse_star - imp[k].impulse_star) <= tol * scale;
    if (repeats) return true;
  }
  return false;
}

// A float lane whose recorded impulses do not repeat to 10 x accuracy (chaotic, quasi-periodic or still drifting:
// float rounding is then not bounded by a stable orbit), or that the analysis ingredients of the run (if any)
// show to be chaotic or not periodic, or whose
// period at the repeat tolerance differs from the one at 100 times it: float rounding of the stroboscopic states
// (~1e-7) then decides the period test, and the analysis would label a P-1 lane P-3 or P-4.
bool unsafe_in_float(const ModalModel& model, const LaneResults& r, int64_t l, const KernelConfig& k,
                     const PrecisionSelectionConfig& cfg) {
  if (r.status[l] != kLaneOk || !impulses_repeat(r, l, 10 * cfg.accuracy)) return true;
  if (k.tangents != 1 || k.strobe == 0) return false;
  const AnalysisConfig& a = cfg.analysis;
  const double lam = r.lyapunov[l], err = r.lyapunov_err[l];
  if (lam > a.chaos_sigma * err && lam > a.chaos_floor) return true;
  AnalysisConfig loose = a;
  loose.period_tol = std::min(100 * a.period_tol, 0.1);
  const int p = detect_period(model, r, static_cast<int>(l), k.strobe, a);
  return p == 0 || p != detect_period(model, r, static_cast<int>(l), k.strobe, loose);
}

} // namespace

double lane_impulse_error(const LaneResults& a, size_t la, const LaneResults& b, size_t lb) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  const int64_t na = a.offsets[la + 1] - a.offsets[la], nb = b.offsets[lb + 1] - b.offsets[lb];
  if (a.status[la] != kLaneOk || b.status[lb] != kLaneOk || na != nb) return inf;
  double scale = 0, diff = 0;
  for (int64_t k = 0; k < nb; ++k) {
    const double ia = a.impacts[a.offsets[la] + k].impulse_star, ib = b.impacts[b.offsets[lb] + k].impulse_star;
    scale = std::max(scale, std::abs(ib));
    diff = std::max(diff, std::abs(ia - ib));
  }
  if (diff == 0) return 0;
  return scale > 0 ? diff / scale : inf;
}

SweepResult run_sweep_auto_precision(const ModalModel& model, const std::vector<LaneSpec>& lanes, const SweepSpec& spec,
                                     const PrecisionSelectionConfig& cfg, const std::atomic<bool>& stop,
                                     const ProgressFn& progress, const std::vector<LaneStart>* starts,
                                     PrecisionSelection& sel) {
  const auto t0 = std::chrono::steady_clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  const auto n = static_cast<int64_t>(lanes.size());
  const int W = batch_width(spec.target, Precision::Float);
  const int64_t blocks = (n + W - 1) / W;
  sel = PrecisionSelection{};
  sel.block = W, sel.accuracy = cfg.accuracy, sel.margin = cfg.margin;
  for (int64_t b = 0; b < blocks; ++b) sel.sample_lane.push_back(b * W + std::min<int64_t>(W, n - b * W) / 2);
  SweepSpec in_double = spec, in_float = spec;
  in_double.precision = Precision::Double;
  in_float.precision = Precision::Float;
  int64_t done = 0;
  auto run = [&](const std::vector<int64_t>& idx, const SweepSpec& s) {
    const std::vector<LaneStart> sub_starts = starts ? subset(*starts, idx) : std::vector<LaneStart>{};
    const int64_t base = done;
    const ProgressFn report = [&](int64_t d, int64_t, double) {
      if (progress) progress(base + d, n + 2 * blocks, elapsed());
    };
    SweepResult r = run_sweep(model, subset(lanes, idx), s, stop, report, starts ? &sub_starts : nullptr);
    done += r.lanes_done;
    return r;
  };
  // Phase 1: the samples in both precisions, and the decision per block.
  const SweepResult sample_d = run(sel.sample_lane, in_double), sample_f = run(sel.sample_lane, in_float);
  std::vector<int32_t> ok(blocks, 0);
  for (int64_t b = 0; b < blocks; ++b) {
    sel.sample_error.push_back(sample_f.complete && sample_d.complete
                                   ? lane_impulse_error(sample_f.lanes, b, sample_d.lanes, b)
                                   : std::numeric_limits<double>::infinity());
    ok[b] = sel.sample_error[b] <= cfg.margin * cfg.accuracy;
  }
  for (int64_t b = 0; b < blocks; ++b)
    sel.block_float.push_back(ok[b] && (b == 0 || ok[b - 1]) && (b + 1 == blocks || ok[b + 1]));
  // Phase 2: every lane of a float block in float (whole blocks, so lanes keep their place in a SIMD batch); the
  // analysis rule may send a float block to double.
  std::vector<int64_t> float_lanes, double_lanes;
  for (int64_t l = 0; l < n; ++l)
    if (sel.block_float[l / W]) float_lanes.push_back(l);
  const SweepResult rest_f = run(float_lanes, in_float);
  std::vector<int64_t> at(n, -1);
  for (size_t i = 0; i < float_lanes.size(); ++i) at[float_lanes[i]] = static_cast<int64_t>(i);
  for (int64_t b = 0; b < blocks; ++b) {
    if (!sel.block_float[b] || !rest_f.complete) continue;
    bool unsafe = false;
    for (int64_t l = b * W; l < std::min(n, (b + 1) * W) && !unsafe; ++l)
      unsafe = unsafe_in_float(model, rest_f.lanes, at[l], spec.kernel, cfg);
    if (unsafe) sel.block_float[b] = 0, ++sel.blocks_forced;
  }
  // Phase 3: every lane of a double block in double, bit for bit its results in an all-double run (a lane's result does
  // not depend on its place in a kernel call).
  for (int64_t l = 0; l < n; ++l)
    if (!sel.block_float[l / W]) double_lanes.push_back(l);
  const SweepResult rest_d = run(double_lanes, in_double);
  for (size_t i = 0; i < double_lanes.size(); ++i) at[double_lanes[i]] = static_cast<int64_t>(i);
  // Lanes back in order, up to the first that was not run.
  SweepResult out;
  out.lanes.offsets.assign(1, 0);
  const int N = model.modes;
  for (int64_t l = 0; l < n; ++l) {
    const LaneResults& from = (sel.block_float[l / W] ? rest_f : rest_d).lanes;
    if (from.status[at[l]] == kLaneNotRun) break;
    append_results(out.lanes, lane_of(from, at[l], N, spec.kernel));
    out.lanes_done = l + 1;
  }
  pad_not_run(out, n, N, spec.kernel);
  for (int64_t l = 0; l < n; ++l) sel.lane_float.push_back(sel.block_float[l / W]);
  out.seconds = elapsed();
  return out;
}

} // namespace vs
