#include "sweep/mode_selection.hpp"

#include "sweep/analysis.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

namespace vs {

std::vector<int> mode_candidates(int max_modes) {
  std::vector<int> c;
  for (int n : {2, 3, 4, 6, 8, 12, 16, 24, 32, 48, 64, 96})
    if (n < max_modes) c.push_back(n);
  c.push_back(max_modes);
  return c;
}

std::vector<size_t> pilot_indices(size_t n, int pilot) {
  std::vector<size_t> idx;
  const auto p = static_cast<size_t>(std::max(pilot, 1));
  if (n <= p) {
    for (size_t i = 0; i < n; ++i) idx.push_back(i);
    return idx;
  }
  for (size_t i = 0; i < p; ++i) idx.push_back((2 * i + 1) * n / (2 * p));
  return idx;
}

ModalModel truncate_modes(const ModalModel& model, int N) {
  ModalModel m = model;
  m.modes = N;
  for (StateModal& s : m.state)
    for (std::vector<double>* v : {&s.omega, &s.gamma, &s.psi, &s.Y, &s.Theta}) v->resize(N);
  m.T01 = model.T01.topLeftCorner(N, N);
  return m;
}

std::vector<double> peak_impulses(const LaneResults& r) {
  std::vector<double> peak(r.status.size(), 0);
  for (size_t l = 0; l < peak.size(); ++l)
    for (int64_t i = r.offsets[l]; i < r.offsets[l + 1]; ++i) peak[l] = std::max(peak[l], r.impacts[i].impulse_star);
  return peak;
}

double spectrum_error(const std::vector<double>& peak, const std::vector<int32_t>& status,
                      const std::vector<double>& reference, const std::vector<int32_t>& used, size_t* worst) {
  double scale = 0;
  for (size_t l = 0; l < reference.size(); ++l)
    if (used[l]) scale = std::max(scale, reference[l]);
  double err = 0;
  if (worst) *worst = 0;
  if (!(scale > 0)) return 0;
  for (size_t l = 0; l < reference.size(); ++l) {
    if (!used[l]) continue;
    const double e = status[l] == kLaneOk ? std::abs(peak[l] - reference[l]) / scale : 1.0;
    if (e > err) {
      err = e;
      if (worst) *worst = l;
    }
  }
  return err;
}

ModeSelection select_modes(const ModalModel& full, const std::vector<LaneSpec>& pilot_lanes, const SweepSpec& spec,
                           const ModeSelectionConfig& cfg, const std::atomic<bool>& stop) {
  const auto t0 = std::chrono::steady_clock::now();
  ModeSelection sel;
  sel.tol = cfg.tol;
  sel.candidates = mode_candidates(std::min(cfg.max_modes, full.modes));
  sel.reference = sel.candidates.back();
  for (const LaneSpec& l : pilot_lanes) sel.pilot_omega.push_back(l.omega_star);
  SweepSpec pilot = spec;
  pilot.precision = Precision::Double;
  pilot.omega_star = sel.pilot_omega;
  // The reference's stroboscopic ring tells which pilot lanes repeat (to a tenth of tol): only their peak impulse
  // is a steady quantity that converges pointwise in N.
  AnalysisConfig steady;
  steady.period_tol = cfg.tol / 10;
  pilot.kernel.tangents = 0;
  pilot.kernel.strobe = std::min(2 * steady.pmax, pilot.kernel.transient + pilot.kernel.record);
  const ModalModel reference = truncate_modes(full, sel.reference);
  const SweepResult ref = run_sweep(reference, pilot_lanes, pilot, stop, nullptr);
  if (!ref.complete) return sel;
  sel.pilot_peak = peak_impulses(ref.lanes);
  for (size_t l = 0; l < pilot_lanes.size(); ++l)
    sel.pilot_used.push_back(ref.lanes.status[l] == kLaneOk &&
                             detect_period(reference, ref.lanes, static_cast<int>(l), pilot.kernel.strobe, steady) > 0);
  pilot.kernel.strobe = 0;
  // Downward from the reference: the first candidate that misses tol ends the search (smaller ones stay NaN).
  const size_t k = sel.candidates.size();
  sel.error.assign(k, std::numeric_limits<double>::quiet_NaN());
  sel.worst_omega.assign(k, 0);
  sel.error[k - 1] = 0;
  size_t pick = k - 1;
  for (size_t c = k - 1; c-- > 0;) {
    const SweepResult r = run_sweep(truncate_modes(full, sel.candidates[c]), pilot_lanes, pilot, stop, nullptr);
    if (!r.complete) return sel;
    size_t worst = 0;
    sel.error[c] = spectrum_error(peak_impulses(r.lanes), r.lanes.status, sel.pilot_peak, sel.pilot_used, &worst);
    sel.worst_omega[c] = sel.pilot_omega[worst];
    if (!(sel.error[c] <= cfg.tol)) break;
    pick = c;
  }
  for (int N : sel.candidates) {
    sel.top_omega0.push_back(full.state[0].omega[N - 1] / full.omega1);
    sel.top_omega1.push_back(full.state[1].omega[N - 1] / full.omega1);
  }
  sel.chosen = sel.candidates[pick];
  sel.converged = k < 2 || sel.error[k - 2] <= cfg.tol;
  sel.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return sel;
}

} // namespace vs
