#include "sweep/sweep.hpp"

#include <omp.h>

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <stdexcept>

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

// Lanes per kernel call: small enough for prompt progress and interruption, large enough for both threads.
constexpr int64_t kChunkLanes = 512;

} // namespace

std::vector<double> parse_omega_grid(const std::string& text) {
  const auto parts = split(text, ':');
  if (parts.size() != 3) throw std::invalid_argument("--omega = '" + text + "': expected MIN:MAX:COUNT");
  const double lo = parse_number(parts[0], "--omega MIN"), hi = parse_number(parts[1], "--omega MAX");
  const double count = parse_number(parts[2], "--omega COUNT");
  if (!(count >= 1) || count != std::floor(count) || count > 1e8)
    throw std::invalid_argument("--omega COUNT = " + parts[2] + ": must be an integer in [1, 1e8]");
  if (count > 1 && !(hi > lo))
    throw std::invalid_argument("--omega = '" + text + "': MAX must be greater than MIN when COUNT > 1");
  const auto n = static_cast<int64_t>(count);
  std::vector<double> w(n);
  for (int64_t i = 0; i < n; ++i) w[i] = n == 1 ? lo : lo + (hi - lo) * static_cast<double>(i) / (n - 1);
  return w;
}

std::vector<double> parse_omega_list(const std::string& text) {
  std::vector<double> w;
  for (const auto& part : split(text, ',')) w.push_back(parse_number(part, "--omega-list"));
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
                      const std::atomic<bool>& stop, const ProgressFn& progress) {
  if (spec.threads > 0) omp_set_num_threads(spec.threads);
  const auto t0 = std::chrono::steady_clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  const auto n = static_cast<int64_t>(lanes.size());
  SweepResult r;
  r.lanes.offsets.assign(1, 0);
  for (int64_t first = 0; first < n && !stop.load(); first += kChunkLanes) {
    const int64_t last = std::min(n, first + kChunkLanes);
    const std::vector<LaneSpec> chunk(lanes.begin() + first, lanes.begin() + last);
    LaneResults part;
    run_lanes(model, chunk, spec.kernel, spec.precision, spec.target, part);
    append_results(r.lanes, part);
    r.lanes_done = last;
    if (progress) progress(last, n, elapsed());
  }
  r.complete = r.lanes_done == n;
  r.lanes.offsets.resize(n + 1, r.lanes.offsets.back());
  r.lanes.status.resize(n, kLaneNotRun);
  r.lanes.switches.resize(n, 0);
  r.seconds = elapsed();
  return r;
}

} // namespace vs
