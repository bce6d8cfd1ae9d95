#include "sweep/sweep.hpp"

#include "kernels/cuda_backend.hpp"

#include <omp.h>

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <utility>

namespace vs {

namespace {

double parse_number(const std::string& s, const std::string& what) {
  double v = 0;
  const char* end = s.data() + s.size();
  const auto [ptr, ec] = std::from_chars(s.data(), end, v);
  if (ec != std::errc() || ptr != end || s.empty()) throw std::invalid_argument(what + ": '" + s + "' is not a number");
  return v;
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  size_t start = 0;
  for (size_t i = 0; i <= s.size(); ++i)
    if (i == s.size() || s[i] == sep) {
      out.push_back(s.substr(start, i - start));
      start = i + 1;
    }
  return out;
}

// Lanes per kernel call. The CPU kernel reports progress and stops within a call (RunControl), so a call is bounded
// only by the memory of its per-lane buffers; the GPU reports after each call, and a call should fill the GPU.
constexpr int64_t kChunkLanes = 65536, kGpuChunkLanes = int64_t{1} << 20;

// One kernel call on the spec's backend; returns the lanes run (a prefix when interrupted).
int64_t run_kernel(const ModalModel& model, const std::vector<LaneSpec>& lanes, const SweepSpec& spec, LaneResults& out,
                   const std::vector<LaneStart>* starts, const RunControl* control = nullptr) {
  if (spec.backend != Backend::Cuda)
    return run_lanes(model, lanes, spec.kernel, spec.precision, spec.target, out, starts, control);
  run_lanes_cuda(model, lanes, spec.kernel, spec.precision, out, starts);
  return static_cast<int64_t>(lanes.size());
}

} // namespace

void pad_not_run(SweepResult& r, int64_t n, int N, const KernelConfig& cfg) {
  const auto done = static_cast<int64_t>(r.lanes.status.size());
  r.complete = done == n;
  r.lanes.offsets.resize(n + 1, r.lanes.offsets.back());
  r.lanes.status.resize(n, kLaneNotRun);
  r.lanes.switches.resize(n, 0);
  r.lanes.final_state.resize(n, 0);
  r.lanes.approach.resize(n, 0);
  r.lanes.gap_scale.resize(n, 0);
  r.lanes.final_eta.resize(n * N, 0);
  r.lanes.final_eta_dot.resize(n * N, 0);
  if (cfg.tangents == 1) r.lanes.lyapunov.resize(n, 0), r.lanes.lyapunov_err.resize(n, 0);
  r.lanes.strobe.resize(static_cast<size_t>(n) * cfg.strobe * 2 * N, 0);
  r.lanes.strobe_state.resize(static_cast<size_t>(n) * cfg.strobe, 0);
}

LaneResults lane_of(const LaneResults& r, int64_t c, int N, const KernelConfig& cfg) {
  LaneResults o;
  o.offsets = {0, r.offsets[c + 1] - r.offsets[c]};
  o.impacts.assign(r.impacts.begin() + r.offsets[c], r.impacts.begin() + r.offsets[c + 1]);
  o.status = {r.status[c]};
  o.switches = {r.switches[c]};
  o.final_state = {r.final_state[c]};
  o.approach = {r.approach[c]};
  o.gap_scale = {r.gap_scale[c]};
  o.final_eta.assign(r.final_eta.begin() + c * N, r.final_eta.begin() + (c + 1) * N);
  o.final_eta_dot.assign(r.final_eta_dot.begin() + c * N, r.final_eta_dot.begin() + (c + 1) * N);
  if (cfg.tangents == 1) o.lyapunov = {r.lyapunov[c]}, o.lyapunov_err = {r.lyapunov_err[c]};
  const size_t sn = static_cast<size_t>(cfg.strobe) * 2 * N;
  o.strobe.assign(r.strobe.begin() + c * sn, r.strobe.begin() + (c + 1) * sn);
  o.strobe_state.assign(r.strobe_state.begin() + c * cfg.strobe, r.strobe_state.begin() + (c + 1) * cfg.strobe);
  o.modes_propagated = r.modes_propagated;
  return o;
}

std::string count_text(double n) {
  const double e = std::round(std::log10(n));
  if (e >= 1 && n == std::pow(10.0, e)) return "1e" + std::to_string(static_cast<int>(e));
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.0f", n);
  return buf;
}

std::vector<double> parse_omega_grid(const std::string& text, const std::string& option, double max_count) {
  const auto parts = split(text, ':');
  if (parts.size() != 3) throw std::invalid_argument(option + " = '" + text + "': expected MIN:MAX:COUNT");
  const double lo = parse_number(parts[0], option + " MIN"), hi = parse_number(parts[1], option + " MAX");
  if (!std::isfinite(lo) || !std::isfinite(hi))
    throw std::invalid_argument(option + " = '" + text + "': MIN and MAX must be finite numbers");
  const double count = parse_number(parts[2], option + " COUNT");
  if (!(count >= 1) || count != std::floor(count) || count > max_count)
    throw std::invalid_argument(option + " COUNT = " + parts[2] + ": must be an integer in [1, " +
                                count_text(max_count) + "]");
  if (count > 1 && !(hi > lo))
    throw std::invalid_argument(option + " = '" + text + "': MAX must be greater than MIN when COUNT > 1");
  const auto n = static_cast<int64_t>(count);
  std::vector<double> w(n);
  for (int64_t i = 0; i < n; ++i) w[i] = n == 1 ? lo : lo + (hi - lo) * static_cast<double>(i) / (n - 1);
  return w;
}

std::vector<double> parse_number_list(const std::string& text, const std::string& option) {
  std::vector<double> w;
  for (const auto& part : split(text, ',')) w.push_back(parse_number(part, option));
  return w;
}

std::vector<LaneSpec> lanes_for(const Params& p, double omega1, const std::vector<double>& omega_star) {
  std::vector<LaneSpec> lanes(omega_star.size());
  for (size_t i = 0; i < lanes.size(); ++i) {
    LaneSpec& l = lanes[i];
    l.omega_star = omega_star[i];
    const double w = omega_star[i] * omega1;
    l.accel = p.excitation.kind == AmplitudeKind::Acceleration ? p.excitation.value : p.excitation.value * w * w;
    l.xi0 = p.damping.xi0;
    l.xi1 = p.damping.xi1;
    l.c = p.contact.c;
  }
  return lanes;
}

SweepResult run_sweep(const ModalModel& model, const std::vector<LaneSpec>& lanes, const SweepSpec& spec,
                      const std::atomic<bool>& stop, const ProgressFn& progress, const std::vector<LaneStart>* starts) {
  if (spec.threads > 0) omp_set_num_threads(spec.threads);
  const auto t0 = std::chrono::steady_clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  const auto n = static_cast<int64_t>(lanes.size());
  SweepResult r;
  r.lanes.offsets.assign(1, 0);
  const int64_t chunk = spec.backend == Backend::Cuda ? kGpuChunkLanes : kChunkLanes;
  for (int64_t first = 0; first < n && !stop.load(); first += chunk) {
    const int64_t last = std::min(n, first + chunk);
    const std::vector<LaneSpec> chunk_lanes(lanes.begin() + first, lanes.begin() + last);
    std::vector<LaneStart> chunk_starts;
    if (starts) chunk_starts.assign(starts->begin() + first, starts->begin() + last);
    LaneResults part;
    RunControl control{&stop, nullptr};
    if (progress) control.progress = [&](int64_t done) { progress(first + done, n, elapsed()); };
    const int64_t ran = run_kernel(model, chunk_lanes, spec, part, starts ? &chunk_starts : nullptr, &control);
    append_results(r.lanes, std::move(part));
    r.lanes_done = first + ran;
    if (progress) progress(r.lanes_done, n, elapsed());
    if (ran < last - first) break;
  }
  pad_not_run(r, n, model.modes, spec.kernel);
  r.complete = r.lanes_done == n;
  r.seconds = elapsed();
  return r;
}

SweepResult run_continuation(const ModalModel& model, const std::vector<LaneSpec>& lanes, int chains, bool up,
                             const SweepSpec& spec, const std::atomic<bool>& stop, const ProgressFn& progress,
                             const std::vector<LaneStart>* first) {
  if (spec.threads > 0) omp_set_num_threads(spec.threads);
  const auto t0 = std::chrono::steady_clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  const int64_t n = static_cast<int64_t>(lanes.size()), steps = n / chains;
  const int N = model.modes;
  std::vector<int64_t> order(steps);
  for (int64_t i = 0; i < steps; ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](int64_t a, int64_t b) {
    return up ? lanes[a].omega_star < lanes[b].omega_star : lanes[a].omega_star > lanes[b].omega_star;
  });
  std::vector<LaneResults> per_step(steps);
  std::vector<LaneStart> carry;
  if (first)
    for (int c = 0; c < chains; ++c) carry.push_back((*first)[c * steps + order[0]]);
  int64_t done = 0;
  for (int64_t s = 0; s < steps && !stop.load(); ++s) {
    const int64_t i = order[s];
    std::vector<LaneSpec> step_lanes;
    for (int c = 0; c < chains; ++c) step_lanes.push_back(lanes[c * steps + i]);
    LaneResults& r = per_step[i];
    run_kernel(model, step_lanes, spec, r, carry.empty() ? nullptr : &carry);
    carry.assign(chains, LaneStart{});
    for (int c = 0; c < chains; ++c) {
      carry[c].state = r.final_state[c];
      carry[c].eta.assign(r.final_eta.begin() + c * N, r.final_eta.begin() + (c + 1) * N);
      carry[c].eta_dot.assign(r.final_eta_dot.begin() + c * N, r.final_eta_dot.begin() + (c + 1) * N);
    }
    done += chains;
    if (progress) progress(done, n, elapsed());
  }
  // Back to lane order (chain-major), one lane at a time; the lanes of steps never reached are "not run".
  SweepResult out;
  out.lanes.offsets.assign(1, 0);
  out.lanes_done = done;
  SweepResult not_run;
  not_run.lanes.offsets.assign(1, 0);
  pad_not_run(not_run, 1, N, spec.kernel);
  for (int c = 0; c < chains; ++c)
    for (int64_t i = 0; i < steps; ++i)
      append_results(out.lanes, per_step[i].status.empty() ? not_run.lanes : lane_of(per_step[i], c, N, spec.kernel));
  pad_not_run(out, n, N, spec.kernel);
  out.complete = done == n;
  out.seconds = elapsed();
  return out;
}

} // namespace vs
