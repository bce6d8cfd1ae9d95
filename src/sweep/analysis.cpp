#include "sweep/analysis.hpp"

#include "kernels/mode_restriction.hpp"
#include "model/excited_modes.hpp"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>

namespace vs {

namespace {

// Energy-like norm of a stroboscopic state (eta, eta') in the basis of state s.
double state_norm(const ModalModel& m, int s, const double* z, const double* ref) {
  const int n = m.modes;
  double sum = 0;
  for (int i = 0; i < n; ++i) {
    const double w = m.state[s].omega[i] / m.omega1;
    const double a = z[i] - (ref ? ref[i] : 0), b = z[n + i] - (ref ? ref[n + i] : 0);
    sum += w * w * a * a + b * b;
  }
  return std::sqrt(sum);
}

// Impacts that begin in the second-to-last cycle of p periods (the last one may end with a contact still open).
int impacts_per_cycle(const LaneResults& r, int l, int p, double period_star, int periods) {
  const double t_end = (periods - p) * period_star - 1e-9 * period_star;
  const double t_from = (periods - 2 * p) * period_star - 1e-9 * period_star;
  int q = 0;
  for (int64_t i = r.offsets[l]; i < r.offsets[l + 1]; ++i)
    q += r.impacts[i].time_star >= t_from && r.impacts[i].time_star < t_end;
  return q;
}

} // namespace

KernelConfig analysis_kernel(KernelConfig cfg, const AnalysisConfig& a) {
  cfg.tangents = 1;
  cfg.strobe = std::min(2 * a.pmax, cfg.transient + cfg.record);
  return cfg;
}

int detect_period(const ModalModel& model, const LaneResults& r, int l, int strobe, const AnalysisConfig& a) {
  const int n2 = 2 * model.modes;
  const double* z = r.strobe.data() + static_cast<size_t>(l) * strobe * n2;
  const int32_t* st = r.strobe_state.data() + static_cast<size_t>(l) * strobe;
  double scale = 0;
  for (int k = 0; k < strobe; ++k) scale = std::max(scale, state_norm(model, st[k], z + k * n2, nullptr));
  if (!(scale > 0) || !std::isfinite(scale)) return 0;
  for (int p = 1; p <= a.pmax; ++p) {
    const int checks = std::min(p, 4);
    if (p + checks > strobe) break;
    bool repeats = true;
    for (int j = 0; j < checks && repeats; ++j) {
      const int now = strobe - 1 - j, before = now - p;
      repeats =
          st[now] == st[before] && state_norm(model, st[now], z + now * n2, z + before * n2) <= a.period_tol * scale;
    }
    if (repeats) return p;
  }
  return 0;
}

std::string label_text(int32_t code, int period, int impacts) {
  const std::string p = "P-" + std::to_string(period);
  const std::string q = impacts < 0 ? "" : ", " + std::to_string(impacts) + (impacts == 1 ? " impact" : " impacts");
  switch (code) {
  case kLabelNoContact: return p + ", no contact";
  case kLabelHarmonic: return p + q + " (n = " + std::to_string(period) + " harmonic)";
  case kLabelFractional:
    return p + q + " (" + std::to_string(period) + "/" + std::to_string(period - 1) + " fractional harmonic)";
  case kLabelPeriodic: return p + q;
  case kLabelQuasiPeriodic: return "quasi-periodic";
  case kLabelChaotic: return "chaotic";
  case kLabelFailed: return "failed";
  default: return "unresolved";
  }
}

Eigen::MatrixXd monodromy(const ModalModel& model, const LaneSpec& lane, const LaneStart& start, int p,
                          const KernelConfig& base) {
  KernelConfig cfg = base;
  const int n = model.modes;
  cfg.transient = 0;
  cfg.record = p;
  cfg.tangents = 2 * n;
  cfg.strobe = 0;
  LaneResults r;
  const std::vector<LaneStart> starts{start};
  run_lanes(model, {lane}, cfg, Precision::Double, Target::Scalar, r, &starts);
  Eigen::MatrixXd M(2 * n, 2 * n);
  for (int j = 0; j < 2 * n; ++j)
    for (int i = 0; i < 2 * n; ++i) M(i, j) = r.tangent[static_cast<size_t>(j) * 2 * n + i];
  return M;
}

std::vector<LaneAnalysis> analyze_lanes(const ModalModel& model, const std::vector<LaneSpec>& lanes,
                                        const SweepSpec& spec, const SweepResult& run, const AnalysisConfig& a) {
  const int n = static_cast<int>(lanes.size()), N = model.modes;
  const int periods = spec.kernel.transient + spec.kernel.record;
  std::vector<LaneAnalysis> out(n);
  std::map<int, std::vector<int>> by_period; // periodic lanes grouped for the Floquet pass
  for (int l = 0; l < n; ++l) {
    LaneAnalysis& la = out[l];
    const double Tstar = 2 * std::numbers::pi / lanes[l].omega_star;
    if (run.lanes.status[l] != kLaneOk) {
      la.label_code = kLabelFailed;
      la.label = label_text(kLabelFailed, 0, 0);
      continue;
    }
    la.graze_approach = run.lanes.approach[l] / run.lanes.gap_scale[l];
    la.grazing = la.graze_approach < a.graze_tol;
    la.lyapunov = la.lyapunov_benettin = run.lanes.lyapunov[l];
    la.lyapunov_err = run.lanes.lyapunov_err[l];
    la.period = detect_period(model, run.lanes, l, spec.kernel.strobe, a);
    if (la.period > 0) {
      la.impacts_per_cycle =
          2 * la.period <= spec.kernel.record ? impacts_per_cycle(run.lanes, l, la.period, Tstar, periods) : -1;
      const int q = la.impacts_per_cycle;
      la.label_code = q == 0                                   ? kLabelNoContact
                      : q == 1                                 ? kLabelHarmonic
                      : (la.period >= 3 && q == la.period - 1) ? kLabelFractional
                                                               : kLabelPeriodic;
      by_period[la.period].push_back(l);
    } else if (la.lyapunov > a.chaos_sigma * la.lyapunov_err && la.lyapunov > a.chaos_floor) {
      la.label_code = kLabelChaotic;
    } else if (std::abs(la.lyapunov) <= std::max(a.chaos_sigma * la.lyapunov_err, a.chaos_floor)) {
      la.label_code = kLabelQuasiPeriodic;
    } else {
      la.label_code = kLabelUnresolved;
    }
    la.label = label_text(la.label_code, la.period, la.impacts_per_cycle);
  }
  // Floquet pass: the exact monodromy over p periods from each periodic lane's final state; of the excited modes
  // where the main pass left the others out (docs/analysis.md), of all N otherwise.
  const ModeSubset keep = excited_modes(model);
  const int kept = static_cast<int>(keep.keep[0].size());
  const ModalModel excited = restrict_modes(model, keep);
  for (const auto& [p, ids] : by_period) {
    std::vector<LaneSpec> sub;
    std::vector<LaneStart> starts;
    for (int l : ids) {
      sub.push_back(lanes[l]);
      LaneStart s;
      s.state = run.lanes.final_state[l];
      s.eta.assign(run.lanes.final_eta.begin() + static_cast<int64_t>(l) * N,
                   run.lanes.final_eta.begin() + static_cast<int64_t>(l + 1) * N);
      s.eta_dot.assign(run.lanes.final_eta_dot.begin() + static_cast<int64_t>(l) * N,
                       run.lanes.final_eta_dot.begin() + static_cast<int64_t>(l + 1) * N);
      starts.push_back(std::move(s));
    }
    const bool drop = spec.kernel.drop_unexcited && kept > 0 && kept < N && starts_rest_outside(&starts, keep, N);
    const int m = drop ? kept : N;
    KernelConfig cfg = spec.kernel;
    cfg.transient = 0;
    cfg.record = p;
    cfg.tangents = 2 * m;
    cfg.strobe = 0;
    LaneResults r;
    if (drop) {
      const std::vector<LaneStart> rs = restrict_starts(starts, keep);
      run_lanes(excited, sub, cfg, Precision::Double, spec.target, r, &rs);
    } else {
      run_lanes(model, sub, cfg, Precision::Double, spec.target, r, &starts);
    }
    for (size_t k = 0; k < ids.size(); ++k) {
      Eigen::MatrixXd M(2 * m, 2 * m);
      for (int j = 0; j < 2 * m; ++j)
        for (int i = 0; i < 2 * m; ++i) M(i, j) = r.tangent[(k * 2 * m + j) * 2 * m + i];
      LaneAnalysis& la = out[ids[k]];
      if (!M.allFinite() || r.status[k] != kLaneOk) continue;
      const Eigen::VectorXcd mu = Eigen::EigenSolver<Eigen::MatrixXd>(M, false).eigenvalues();
      int top = 0;
      for (int i = 1; i < mu.size(); ++i)
        if (std::abs(mu(i)) > std::abs(mu(top))) top = i;
      la.floquet_max = std::abs(mu(top));
      la.floquet_arg = std::arg(mu(top));
      // On a periodic orbit the largest exponent is exactly log|mu_max| / (p T*).
      la.lyapunov = std::log(la.floquet_max) * lanes[ids[k]].omega_star / (2 * std::numbers::pi * p);
      la.lyapunov_err = 0;
      if (std::abs(mu(top) + 1.0) < a.bifurcation_tol) la.bifurcation = kFlip;
      if (std::abs(mu(top) - 1.0) < a.bifurcation_tol) la.bifurcation = kFold;
    }
  }
  return out;
}

void add_to_bands(std::vector<Band>& bands, double omega_star, const LaneAnalysis& a) {
  const bool same = !bands.empty() && bands.back().label_code == a.label_code && bands.back().period == a.period &&
                    bands.back().impacts == a.impacts_per_cycle;
  if (same) {
    bands.back().omega_hi = omega_star;
    ++bands.back().lanes;
  } else {
    bands.push_back({omega_star, omega_star, a.label_code, a.period, a.impacts_per_cycle, 1, a.label});
  }
}

std::vector<Band> band_summary(const std::vector<double>& omega_star, const std::vector<LaneAnalysis>& a) {
  std::vector<Band> bands;
  for (size_t l = 0; l < a.size(); ++l) add_to_bands(bands, omega_star[l], a[l]);
  return bands;
}

} // namespace vs
