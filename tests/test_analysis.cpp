// Response analysis against independent references: the paper's classes, the recurrence of the recorded
// impacts, central finite differences of the full nonlinear stroboscopic map across contacts, the separation
// of twin trajectories, and the same classes on every instruction set and thread count.
#include "kernels/kernel_api.hpp"
#include "model/excited_modes.hpp"
#include "model/modes.hpp"
#include "model/params.hpp"
#include "sweep/analysis.hpp"
#include "sweep/sweep.hpp"

#include "support/lane_fixtures.hpp"

#include <gtest/gtest.h>
#include <omp.h>

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <complex>
#include <cstdio>
#include <numbers>
#include <random>
#include <string>
#include <utility>
#include <vector>

namespace vs::test {
namespace {

constexpr double kPi = std::numbers::pi;
// The paper set (k = 1.33e6 N/m, xi = 1%/1%) settles in 800 periods; the stiff set (k = 3.99e7, xi = 1%/5%)
// in 500.
constexpr int kPaperTransient = 800, kPaperRecord = 130;
constexpr int kStiffTransient = 500, kStiffRecord = 400;

struct System {
  Params params;
  ModalModel model;
};

// The paper set with n modes per state, contact stiffness k and S1 damping xi1.
System make_setup(int n, double k = 1.33e6, double xi1 = 0.01) {
  Params p = paper2007();
  p.modes = n;
  p.contact.k = k;
  p.damping.xi1 = xi1;
  return {p, solve_modes(p).modal()};
}

// Paper k* = 3e5 with xi1 = 5%: the apparently chaotic band of Fig. 11-12.
System stiff_setup(int n) {
  return make_setup(n, 3.99e7, 0.05);
}

struct Analyzed {
  std::vector<LaneSpec> lanes;
  SweepSpec spec;
  SweepResult run;
  std::vector<LaneAnalysis> a;
};

// An analyzed sweep, as `vibrosweep sweep --analyze` runs it; every lane must run to the end.
Analyzed analyze(const System& s, const std::vector<double>& omega, int transient, int record,
                 Target target = Target::Best, int threads = 0, bool drop_unexcited = true) {
  Analyzed r;
  const AnalysisConfig ac;
  r.spec.omega_star = omega;
  r.spec.kernel.transient = transient;
  r.spec.kernel.record = record;
  r.spec.kernel.drop_unexcited = drop_unexcited;
  r.spec.kernel = analysis_kernel(r.spec.kernel, ac);
  r.spec.target = target;
  r.spec.threads = threads;
  r.lanes = lanes_for(s.params, s.model.omega1, omega);
  const std::atomic<bool> stop{false};
  r.run = run_sweep(s.model, r.lanes, r.spec, stop, nullptr);
  EXPECT_TRUE(r.run.complete);
  for (size_t l = 0; l < omega.size(); ++l) EXPECT_EQ(r.run.lanes.status[l], kLaneOk) << "omega* = " << omega[l];
  r.a = analyze_lanes(s.model, r.lanes, r.spec, r.run, ac);
  return r;
}

std::vector<double> linspace(double lo, double hi, int n) {
  std::vector<double> w(n);
  for (int i = 0; i < n; ++i) w[i] = n == 1 ? lo : lo + (hi - lo) * i / (n - 1);
  return w;
}

double period_star(double omega_star) {
  return 2 * kPi / omega_star;
}

// The final state (a period boundary) of lane l as a start.
LaneStart final_start(const LaneResults& r, size_t l, int n) {
  LaneStart s;
  s.state = r.final_state[l];
  s.eta.assign(r.final_eta.begin() + static_cast<int64_t>(l) * n,
               r.final_eta.begin() + static_cast<int64_t>(l + 1) * n);
  s.eta_dot.assign(r.final_eta_dot.begin() + static_cast<int64_t>(l) * n,
                   r.final_eta_dot.begin() + static_cast<int64_t>(l + 1) * n);
  return s;
}

// Stroboscopic state k (oldest first) of lane l as a start.
LaneStart strobe_start(const LaneResults& r, size_t l, int strobe, int k, int n) {
  const double* z = r.strobe.data() + (l * strobe + k) * 2 * n;
  LaneStart s;
  s.state = r.strobe_state[l * strobe + k];
  s.eta.assign(z, z + n);
  s.eta_dot.assign(z + n, z + 2 * n);
  return s;
}

// Weights of the energy norm sum w_i^2 d eta_i^2 + d eta'_i^2 in state s: w_i on eta, 1 on eta'.
Eigen::VectorXd energy_weights(const ModalModel& m, int s) {
  const int n = m.modes;
  Eigen::VectorXd w = Eigen::VectorXd::Ones(2 * n);
  for (int i = 0; i < n; ++i) w(i) = m.state[s].omega[i] / m.omega1;
  return w;
}

// Energy norm of (eta, eta') - (ref eta, ref eta') in state s.
double energy_distance(const ModalModel& m, int s, const double* z, const double* ref) {
  const Eigen::VectorXd w = energy_weights(m, s);
  double sum = 0;
  for (int i = 0; i < 2 * m.modes; ++i) {
    const double d = w(i) * (z[i] - (ref ? ref[i] : 0));
    sum += d * d;
  }
  return std::sqrt(sum);
}

double energy_norm(const ModalModel& m, const LaneStart& s) {
  std::vector<double> z(s.eta);
  z.insert(z.end(), s.eta_dot.begin(), s.eta_dot.end());
  return energy_distance(m, s.state, z.data(), nullptr);
}

// Central differences of the nonlinear map "start -> state after `periods` periods" (2N x 2N on (eta, eta')):
// column j from +-h_j on component j, h_j = rel |start| / w_j (energy norm), on the scalar reference path.
// Every perturbed run must end in contact state end_state: the difference is taken in one modal basis.
Eigen::MatrixXd finite_difference_map(const ModalModel& m, const LaneSpec& lane, const LaneStart& start, int periods,
                                      double rel, int end_state) {
  const int n = m.modes;
  const Eigen::VectorXd w = energy_weights(m, start.state);
  const double size = energy_norm(m, start);
  std::vector<LaneStart> starts;
  std::vector<double> h(2 * n);
  for (int j = 0; j < 2 * n; ++j) {
    h[j] = rel * size / w(j);
    for (int sign : {1, -1}) {
      LaneStart s = start;
      (j < n ? s.eta[j] : s.eta_dot[j - n]) += sign * h[j];
      starts.push_back(std::move(s));
    }
  }
  KernelConfig cfg;
  cfg.transient = 0;
  cfg.record = periods;
  LaneResults r;
  run_lanes(m, std::vector<LaneSpec>(starts.size(), lane), cfg, Precision::Double, Target::Scalar, r, &starts);
  Eigen::MatrixXd F(2 * n, 2 * n);
  for (int j = 0; j < 2 * n; ++j) {
    const size_t a = 2 * j, b = 2 * j + 1;
    EXPECT_EQ(r.status[a], kLaneOk);
    EXPECT_EQ(r.status[b], kLaneOk);
    EXPECT_EQ(r.final_state[a], end_state) << "column " << j;
    EXPECT_EQ(r.final_state[b], end_state) << "column " << j;
    for (int i = 0; i < n; ++i) {
      F(i, j) = (r.final_eta[a * n + i] - r.final_eta[b * n + i]) / (2 * h[j]);
      F(n + i, j) = (r.final_eta_dot[a * n + i] - r.final_eta_dot[b * n + i]) / (2 * h[j]);
    }
  }
  return F;
}

// Lane l's tangent matrix of a run made with tangents = 2N.
Eigen::MatrixXd tangent_matrix(const LaneResults& r, size_t l, int n) {
  Eigen::MatrixXd M(2 * n, 2 * n);
  for (int j = 0; j < 2 * n; ++j)
    for (int i = 0; i < 2 * n; ++i) M(i, j) = r.tangent[(l * 2 * n + j) * 2 * n + i];
  return M;
}

// The eigenvalue of largest modulus.
std::complex<double> top_eigenvalue(const Eigen::MatrixXd& M) {
  const Eigen::VectorXcd mu = Eigen::EigenSolver<Eigen::MatrixXd>(M, false).eigenvalues();
  int top = 0;
  for (int i = 1; i < mu.size(); ++i)
    if (std::abs(mu(i)) > std::abs(mu(top))) top = i;
  return mu(top);
}

double relative_error(const Eigen::MatrixXd& got, const Eigen::MatrixXd& want) {
  return (got - want).norm() / want.norm();
}

// Largest mismatch, over the recorded impacts, of "impact k + shift is impact k, `periods` periods later"
// (times and durations in units of T*, impulses relative to the largest); 1 with too few impacts.
double recurrence_mismatch(const std::vector<ImpactRecord>& imp, int shift, int periods, double T) {
  if (static_cast<int>(imp.size()) <= shift) return 1;
  double scale = 0, worst = 0;
  for (const auto& r : imp) scale = std::max(scale, std::abs(r.impulse_star));
  for (size_t k = 0; k + shift < imp.size(); ++k) {
    worst = std::max(worst, std::abs(imp[k + shift].time_star - imp[k].time_star - periods * T) / T);
    worst = std::max(worst, std::abs(imp[k + shift].impulse_star - imp[k].impulse_star) / scale);
    worst = std::max(worst, std::abs(imp[k + shift].duration_star - imp[k].duration_star) / T);
  }
  return worst;
}

// Index of the one lane where the period changes, after checking the periods are p_lo then p_hi with exactly
// one change; -1 if not.
int single_change(const std::vector<LaneAnalysis>& a, int p_lo, int p_hi) {
  int change = -1;
  for (size_t l = 0; l < a.size(); ++l) {
    if (a[l].period != p_lo && a[l].period != p_hi) return -1;
    if (l > 0 && a[l].period != a[l - 1].period) {
      if (change >= 0 || a[l - 1].period != p_lo) return -1;
      change = static_cast<int>(l);
    }
  }
  return change;
}

// Restores the OpenMP thread count a test changed through SweepSpec::threads.
struct ThreadGuard {
  int saved = omp_get_max_threads();
  ~ThreadGuard() { omp_set_num_threads(saved); }
};

// --- 1. The paper's classes (MODEL.md, Fig. 7)
// ---------------------------------------------------------------------

TEST(AnalysisPaper, ClassesAtThePaperFrequencies) {
  const System s = make_setup(8);
  struct Want {
    double omega;
    int period, impacts;
    int32_t code;
    std::string text;
  };
  const std::vector<Want> want = {{1.36, 1, 1, kLabelHarmonic, "n = 1 harmonic"},
                                  {2.04, 3, 2, kLabelFractional, "3/2 fractional harmonic"},
                                  {2.30, 2, 2, kLabelPeriodic, "P-2, 2 impacts"},
                                  {2.40, 2, 1, kLabelHarmonic, "n = 2 harmonic"}};
  std::vector<double> omega;
  for (const auto& w : want) omega.push_back(w.omega);
  const Analyzed r = analyze(s, omega, kPaperTransient, kPaperRecord);
  for (size_t l = 0; l < want.size(); ++l) {
    const LaneAnalysis& a = r.a[l];
    SCOPED_TRACE(testing::Message() << "omega* = " << want[l].omega << ": " << a.label);
    EXPECT_EQ(a.period, want[l].period);
    EXPECT_EQ(a.impacts_per_cycle, want[l].impacts);
    EXPECT_EQ(a.label_code, want[l].code);
    EXPECT_NE(a.label.find(want[l].text), std::string::npos);
    // The recorded impacts alone say the same: impact k + q is impact k p periods later, and no shorter
    // period reproduces them (a divisor d of p would need q d / p impacts per d periods).
    const auto imp = lane_impacts(r.run.lanes, l);
    const double T = period_star(want[l].omega);
    const int p = want[l].period, q = want[l].impacts;
    EXPECT_GE(static_cast<int>(imp.size()), kPaperRecord * q / p - 1);
    EXPECT_LT(recurrence_mismatch(imp, q, p, T), 1e-6);
    for (int d = 1; d < p; ++d)
      if (p % d == 0 && (q * d) % p == 0) {
        EXPECT_GT(recurrence_mismatch(imp, q * d / p, d, T), 1e-3) << "d = " << d;
      }
  }
}

// The P-1 -> P-2 flip (paper: near 2.30) sits between 2.2 and 2.35: one change of period on a scan, and the
// P-1 orbit's leading Floquet multiplier heads for -1 there. Two refinements bracket it; its location from
// the multipliers alone (extrapolated to -1) agrees with the location of the change of period.
TEST(AnalysisPaper, FlipFromPeriodOneToTwo) {
  const System s = make_setup(8);
  const Analyzed coarse = analyze(s, linspace(2.2, 2.35, 16), kPaperTransient, kPaperRecord);
  const int c0 = single_change(coarse.a, 1, 2);
  ASSERT_GT(c0, 0) << "periods on [2.2, 2.35] are not 1...1 2...2";
  for (int l = 0; l < c0; ++l) {
    EXPECT_EQ(coarse.a[l].label_code, kLabelHarmonic);
    EXPECT_LT(coarse.a[l].floquet_max, 1);
    if (l > 0) { // |mu| grows and the leading (complex) multiplier turns toward the negative real axis
      SCOPED_TRACE(testing::Message() << "omega* = " << coarse.spec.omega_star[l]);
      EXPECT_GE(coarse.a[l].floquet_max, coarse.a[l - 1].floquet_max);
      EXPECT_GT(std::abs(coarse.a[l].floquet_arg), std::abs(coarse.a[l - 1].floquet_arg));
    }
  }
  EXPECT_LT(std::cos(coarse.a[c0 - 1].floquet_arg), 0) << "real part of the last P-1 multiplier";
  for (size_t l = c0; l < coarse.a.size(); ++l) EXPECT_EQ(coarse.a[l].impacts_per_cycle, 2);
  const double lo1 = coarse.spec.omega_star[c0 - 1], hi1 = coarse.spec.omega_star[c0];

  const Analyzed fine = analyze(s, linspace(lo1, hi1, 21), kPaperTransient, kPaperRecord);
  const int c1 = single_change(fine.a, 1, 2);
  ASSERT_GT(c1, 0) << "on [" << lo1 << ", " << hi1 << "]";
  const double lo2 = fine.spec.omega_star[c1 - 1], hi2 = fine.spec.omega_star[c1];
  const Analyzed finest = analyze(s, linspace(lo2, hi2, 11), kPaperTransient, kPaperRecord);
  const int c2 = single_change(finest.a, 1, 2);
  ASSERT_GT(c2, 1) << "on [" << lo2 << ", " << hi2 << "]";

  const LaneAnalysis& last = finest.a[c2 - 1];
  const LaneAnalysis& prev = finest.a[c2 - 2];
  const LaneAnalysis& far = coarse.a[0];
  std::printf("[flip] omega* 2.2: |mu| %.6f arg %.4f; last P-1 at %.6f: |mu| %.6f arg %.6f flag %d; first "
              "P-2 at %.6f: "
              "|mu| %.6f arg %.4f flag %d\n",
              far.floquet_max, far.floquet_arg, finest.spec.omega_star[c2 - 1], last.floquet_max, last.floquet_arg,
              last.bifurcation, finest.spec.omega_star[c2], finest.a[c2].floquet_max, finest.a[c2].floquet_arg,
              finest.a[c2].bifurcation);
  // Near the flip the P-1 multiplier is real, negative, and much closer to -1 than far from it.
  EXPECT_NEAR(std::abs(last.floquet_arg), kPi, 1e-9);
  EXPECT_NEAR(std::abs(prev.floquet_arg), kPi, 1e-9);
  EXPECT_LT(1 - last.floquet_max, 0.5 * (1 - far.floquet_max));
  EXPECT_GT(last.floquet_max, prev.floquet_max);
  EXPECT_EQ(last.bifurcation, kFlip);
  // Just past the change the two-period map has a real multiplier near +1. With 800 periods of transient
  // these first "P-2" lanes are still P-1 orbits converging like |mu|^n (|mu| ~ 0.99): the period test sees
  // the alternation repeat after two periods first, and the multiplier is the square of the P-1 one (with
  // 6000 periods they are P-1).
  EXPECT_NEAR(finest.a[c2].floquet_arg, 0, 1e-9);
  EXPECT_GT(finest.a[c2].floquet_max, 0.95);
  EXPECT_EQ(finest.a[c2].bifurcation, kFold);
  // mu(omega*) of the P-1 orbit, extrapolated linearly from the last two P-1 lanes to mu = -1: the flip
  // itself, a few 1e-4 above where the period changes at this transient (see above).
  const double w1 = finest.spec.omega_star[c2 - 2], w2 = finest.spec.omega_star[c2 - 1];
  const double predicted = w2 + (1 - last.floquet_max) * (w2 - w1) / (last.floquet_max - prev.floquet_max);
  const double detected = 0.5 * (finest.spec.omega_star[c2 - 1] + finest.spec.omega_star[c2]);
  std::printf("[flip] period changes at omega* = %.6f; multiplier reaches -1 at %.6f (linear extrapolation)\n",
              detected, predicted);
  EXPECT_GT(detected, 2.2);
  EXPECT_LT(detected, 2.35);
  EXPECT_NEAR(predicted, detected, 1e-3);

  const auto bands = band_summary(coarse.spec.omega_star, coarse.a);
  ASSERT_EQ(bands.size(), 2u);
  EXPECT_EQ(bands[0].period, 1);
  EXPECT_EQ(bands[0].lanes, c0);
  EXPECT_DOUBLE_EQ(bands[0].omega_hi, lo1);
  EXPECT_EQ(bands[1].period, 2);
  EXPECT_DOUBLE_EQ(bands[1].omega_lo, hi1);
  EXPECT_DOUBLE_EQ(bands[1].omega_hi, 2.35);
}

// --- 2. Periodic lanes: Floquet against finite differences of the stroboscopic map
// ---------------------------------

void expect_floquet_matches_finite_differences(const System& s, const std::vector<double>& omega, int transient,
                                               int record) {
  const int n = s.model.modes;
  const Analyzed r = analyze(s, omega, transient, record);
  const Analyzed all = analyze(s, omega, transient, record, Target::Best, 0, false); // --all-modes
  for (size_t l = 0; l < omega.size(); ++l) {
    const LaneAnalysis& a = r.a[l];
    SCOPED_TRACE(testing::Message() << "omega* = " << omega[l] << ": " << a.label);
    ASSERT_GT(a.period, 0);
    const int p = a.period;
    EXPECT_LT(a.lyapunov, 0);
    // The monodromy over p periods against central differences of the p-period stroboscopic map.
    const LaneStart start = final_start(r.run.lanes, l, n);
    const Eigen::MatrixXd M = monodromy(s.model, r.lanes[l], start, p, r.spec.kernel);
    const Eigen::MatrixXd F = finite_difference_map(s.model, r.lanes[l], start, p, 1e-5, start.state);
    const double err = relative_error(M, F);
    EXPECT_LT(err, 1e-6);
    // The map splits into the excited modes and the others, which neither reach nor feel them. The analysis reports
    // the excited block (docs/analysis.md): its multipliers and Benettin's finite-time estimate (one vector in the
    // excited modes) against that block of the finite-difference map.
    const std::vector<int>& kept = excited_modes(s.model).keep[start.state];
    std::vector<int> rows;
    for (int i : kept) rows.push_back(i);
    for (int i : kept) rows.push_back(n + i);
    Eigen::MatrixXd Fk(rows.size(), rows.size());
    double cross = 0;
    for (int i = 0; i < 2 * n; ++i)
      for (int j = 0; j < 2 * n; ++j) {
        const bool ri = std::find(rows.begin(), rows.end(), i) != rows.end();
        const bool rj = std::find(rows.begin(), rows.end(), j) != rows.end();
        if (ri != rj) cross = std::max(cross, std::abs(F(i, j)));
      }
    for (size_t i = 0; i < rows.size(); ++i)
      for (size_t j = 0; j < rows.size(); ++j) Fk(i, j) = F(rows[i], rows[j]);
    EXPECT_LT(cross, 1e-8 * F.cwiseAbs().maxCoeff()) << "excited and unexcited modes coupled";
    const std::complex<double> mu_k = top_eigenvalue(Fk);
    const double lambda_k = std::log(std::abs(mu_k)) / (p * period_star(omega[l]));
    const double ben_err = r.run.lanes.lyapunov_err[l];
    const double tol = std::max(4 * ben_err, 1e-3);
    EXPECT_NEAR(a.lyapunov_benettin, lambda_k, tol) << "Benettin error estimate " << ben_err;
    EXPECT_NEAR(a.floquet_max, std::abs(mu_k), 1e-6);
    EXPECT_NEAR(std::abs(a.floquet_arg), std::abs(std::arg(mu_k)), 1e-3);
    EXPECT_NEAR(a.lyapunov, lambda_k, 1e-6);
    // The full monodromy (all N modes, library function) against the full map, and so the analysis of all N.
    const std::complex<double> mu_m = top_eigenvalue(M), mu_f = top_eigenvalue(F);
    EXPECT_NEAR(std::abs(mu_m), std::abs(mu_f), 1e-6);
    EXPECT_NEAR(mu_m.real(), mu_f.real(), 1e-4);
    EXPECT_EQ(all.a[l].period, p);
    EXPECT_NEAR(all.a[l].floquet_max, std::abs(mu_f), 1e-6);
    EXPECT_NEAR(all.a[l].lyapunov, std::log(std::abs(mu_f)) / (p * period_star(omega[l])), 1e-6);
    std::printf("[floquet] omega* %.4f P-%d: |mu| excited %.10f (fd %.10f), all modes %.10f (fd %.10f), arg %.4f, "
                "lyapunov %.6f, Benettin %.6f +- %.2g, |M - FD| / |M| %.1e\n",
                omega[l], p, a.floquet_max, std::abs(mu_k), std::abs(mu_m), std::abs(mu_f), a.floquet_arg, a.lyapunov,
                a.lyapunov_benettin, ben_err, err);
  }
}

TEST(AnalysisFloquet, PaperPeriodicLanesMatchFiniteDifferences) {
  // P-1, P-3, P-2 (2 impacts), P-2 (1 impact), and a P-1 lane just before the flip (real multiplier near -1).
  expect_floquet_matches_finite_differences(make_setup(8), {1.36, 2.04, 2.30, 2.40, 2.2448}, kPaperTransient,
                                            kPaperRecord);
}

TEST(AnalysisFloquet, StiffPeriodicLanesMatchFiniteDifferences) {
  // Paper k* = 3e5 around its chaotic band: P-1, P-2, P-4 (4 impacts) and P-8 (7 impacts).
  expect_floquet_matches_finite_differences(stiff_setup(8), {2.50, 2.60, 2.775, 2.80}, kStiffTransient, kStiffRecord);
}

// --- 3. The tangent map through impacts and releases against finite differences of the nonlinear map
// ----------------

void expect_tangent_matches_finite_differences(const System& s, const std::vector<double>& omega, int transient,
                                               int horizon) {
  const int n = s.model.modes;
  const std::vector<LaneSpec> lanes = lanes_for(s.params, s.model.omega1, omega);
  KernelConfig settle;
  settle.transient = transient;
  settle.record = 1;
  LaneResults settled;
  run_lanes(s.model, lanes, settle, Precision::Double, Target::Scalar, settled);
  std::vector<LaneStart> starts;
  for (size_t l = 0; l < lanes.size(); ++l) starts.push_back(final_start(settled, l, n));
  // All lanes in one call on the best target: full SIMD batches and the scalar tail.
  KernelConfig cfg;
  cfg.transient = 0;
  cfg.record = horizon;
  cfg.tangents = 2 * n;
  LaneResults r;
  run_lanes(s.model, lanes, cfg, Precision::Double, best_target(), r, &starts);
  double worst = 0;
  int64_t fewest = -1, in_contact = 0;
  for (size_t l = 0; l < lanes.size(); ++l) {
    SCOPED_TRACE(testing::Message() << "N = " << n << ", omega* = " << omega[l] << ", " << horizon << " period(s)");
    ASSERT_EQ(r.status[l], kLaneOk);
    // The horizon must hold at least one impact and one release.
    EXPECT_GE(r.switches[l], 2);
    fewest = fewest < 0 ? r.switches[l] : std::min(fewest, r.switches[l]);
    in_contact += starts[l].state;
    const Eigen::MatrixXd M = tangent_matrix(r, l, n);
    const Eigen::MatrixXd F = finite_difference_map(s.model, lanes[l], starts[l], horizon, 1e-5, r.final_state[l]);
    const double err = relative_error(M, F);
    EXPECT_LT(err, 1e-6);
    worst = std::max(worst, err);
  }
  std::printf("[tangent] N = %d, %zu lanes (%ld starting in contact), %d period(s), >= %ld switches: largest "
              "|M - FD| / |M| %.1e\n",
              n, lanes.size(), static_cast<long>(in_contact), horizon, static_cast<long>(fewest), worst);
}

TEST(AnalysisTangent, MatchesFiniteDifferencesAcrossContactsN2) {
  const std::vector<double> paper = {1.36, 1.45, 1.5, 1.65, 1.8, 1.95, 2.1, 2.22, 2.25, 2.30};
  expect_tangent_matches_finite_differences(make_setup(2), paper, kPaperTransient, 1);
  expect_tangent_matches_finite_differences(make_setup(2), paper, kPaperTransient, 3);
  // Two periods: 2.62 is P-2 with both impacts in one of its two periods, so one period may hold none.
  expect_tangent_matches_finite_differences(stiff_setup(2), {2.62, 2.66, 2.70}, kStiffTransient, 2);
}

TEST(AnalysisTangent, MatchesFiniteDifferencesAcrossContactsN8) {
  const std::vector<double> paper = {1.36, 1.45, 1.5, 1.65, 1.8, 1.95, 2.1, 2.22, 2.25, 2.30};
  expect_tangent_matches_finite_differences(make_setup(8), paper, kPaperTransient, 1);
  expect_tangent_matches_finite_differences(make_setup(8), paper, kPaperTransient, 3);
  expect_tangent_matches_finite_differences(stiff_setup(8), {2.62, 2.66, 2.70, 2.76}, kStiffTransient, 3);
}

// --- 4. A chaotic lane: the Benettin exponent against the separation of twin trajectories
// ----------------------------

TEST(AnalysisChaos, PositiveExponentMatchesTwinSeparation) {
  const System s = stiff_setup(8);
  const int n = s.model.modes;
  const double omega = 2.70, T = period_star(omega);
  const Analyzed r = analyze(s, {omega}, kStiffTransient, kStiffRecord);
  const LaneAnalysis& a = r.a[0];
  EXPECT_EQ(a.period, 0);
  EXPECT_EQ(a.label_code, kLabelChaotic);
  EXPECT_GT(a.lyapunov, 0);
  EXPECT_LT(a.lyapunov_err, 0.2 * a.lyapunov);
  // Twins: 32 states on the attractor 32 periods (some 10 e-folds) apart, each with two perturbations of
  // relative size 1e-10 in random directions (energy norm). The ensemble mean of log(separation / amplitude)
  // grows at the largest exponent while the separation is in the linear range.
  const int refs = 32, spacing = 32, dirs = 2, horizon = 150;
  KernelConfig walk;
  walk.transient = 0;
  walk.record = refs * spacing;
  walk.strobe = refs * spacing;
  const std::vector<LaneStart> settled{final_start(r.run.lanes, 0, n)};
  LaneResults path;
  run_lanes(s.model, r.lanes, walk, Precision::Double, Target::Scalar, path, &settled);
  ASSERT_EQ(path.status[0], kLaneOk);
  double amplitude = 0;
  for (int k = 0; k < walk.strobe; ++k)
    amplitude = std::max(amplitude, energy_norm(s.model, strobe_start(path, 0, walk.strobe, k, n)));
  std::mt19937_64 rng(20070);
  std::normal_distribution<double> normal;
  std::vector<LaneStart> starts;
  for (int q = 0; q < refs; ++q) {
    const LaneStart ref = strobe_start(path, 0, walk.strobe, q * spacing, n);
    const Eigen::VectorXd w = energy_weights(s.model, ref.state);
    starts.push_back(ref);
    for (int d = 0; d < dirs; ++d) {
      Eigen::VectorXd v(2 * n);
      for (int i = 0; i < 2 * n; ++i) v(i) = normal(rng);
      v *= 1e-10 * energy_norm(s.model, ref) / v.norm();
      LaneStart twin = ref;
      for (int i = 0; i < n; ++i) twin.eta[i] += v(i) / w(i), twin.eta_dot[i] += v(n + i);
      starts.push_back(twin);
    }
  }
  KernelConfig cfg;
  cfg.transient = 0;
  cfg.record = horizon;
  cfg.strobe = horizon; // every period boundary
  LaneResults out;
  run_lanes(s.model, std::vector<LaneSpec>(starts.size(), r.lanes[0]), cfg, Precision::Double, best_target(), out,
            &starts);
  std::vector<double> t, mean_log;
  bool started = false;
  for (int k = 0; k < horizon; ++k) {
    double sum = 0;
    int count = 0;
    for (int q = 0; q < refs; ++q)
      for (int d = 1; d <= dirs; ++d) {
        const size_t ref = q * (dirs + 1), twin = ref + d;
        const int st = out.strobe_state[ref * horizon + k];
        if (out.strobe_state[twin * horizon + k] != st) continue; // one in contact, one not: different bases
        const double sep = energy_distance(s.model, st, out.strobe.data() + (twin * horizon + k) * 2 * n,
                                           out.strobe.data() + (ref * horizon + k) * 2 * n);
        sum += std::log(sep / amplitude);
        ++count;
      }
    ASSERT_GT(count, refs * dirs / 2) << "period " << k + 1;
    const double m = sum / count;
    if (m > std::log(1e-3)) break;
    if (m > std::log(1e-8)) started = true;
    if (started) t.push_back((k + 1) * T), mean_log.push_back(m);
  }
  ASSERT_GE(t.size(), 20u) << "too few periods in the linear range";
  double mt = 0, ml = 0;
  for (size_t i = 0; i < t.size(); ++i) mt += t[i] / t.size(), ml += mean_log[i] / t.size();
  double sxy = 0, sxx = 0;
  for (size_t i = 0; i < t.size(); ++i) sxy += (t[i] - mt) * (mean_log[i] - ml), sxx += (t[i] - mt) * (t[i] - mt);
  const double slope = sxy / sxx;
  std::printf("[chaos] omega* %.2f: Benettin %.4f +- %.4f; twin separation slope %.4f over t* %.1f..%.1f "
              "(%zu periods)\n",
              omega, a.lyapunov, a.lyapunov_err, slope, t.front(), t.back(), t.size());
  EXPECT_NEAR(slope, a.lyapunov, 0.3 * a.lyapunov);
}

// --- 5. Independence of the instruction set and of the thread count
// --------------------------------------------------

// 13 lanes: no batch width (2, 4, 8) divides it, so every target runs full batches and a scalar tail.
void expect_independent(const System& s, double lo, double hi, int transient, int record) {
  const ThreadGuard guard;
  const std::vector<double> omega = linspace(lo, hi, 13);
  const Analyzed scalar = analyze(s, omega, transient, record, Target::Scalar, 2);
  const Analyzed best1 = analyze(s, omega, transient, record, best_target(), 1);
  const Analyzed best2 = analyze(s, omega, transient, record, best_target(), 2);
  const Analyzed scalar1 = analyze(s, omega, transient, record, Target::Scalar, 1);
  int periodic = 0, chaotic = 0;
  for (size_t l = 0; l < omega.size(); ++l) {
    const LaneAnalysis &x = scalar.a[l], &y = best2.a[l];
    SCOPED_TRACE(testing::Message() << "omega* = " << omega[l] << ": " << x.label << " (" << target_name(best_target())
                                    << " vs scalar)");
    EXPECT_EQ(y.period, x.period);
    EXPECT_EQ(y.impacts_per_cycle, x.impacts_per_cycle);
    EXPECT_EQ(y.label_code, x.label_code);
    EXPECT_EQ(y.label, x.label);
    EXPECT_EQ(y.bifurcation, x.bifurcation);
    if (x.period > 0) { // deterministic: the settled orbit and its exact monodromy
      ++periodic;
      EXPECT_NEAR(y.lyapunov, x.lyapunov, 1e-10);
      EXPECT_NEAR(y.floquet_max, x.floquet_max, 1e-10);
    } else if (x.label_code == kLabelChaotic) { // rounding differences grow: the estimates agree statistically
      ++chaotic;
      EXPECT_NEAR(y.lyapunov, x.lyapunov, 4 * std::hypot(x.lyapunov_err, y.lyapunov_err));
    }
    // The thread count changes nothing: bit-identical.
    const std::pair<const Analyzed*, const Analyzed*> same[] = {{&best1, &best2}, {&scalar1, &scalar}};
    for (const auto& [one, two] : same) {
      const LaneAnalysis &u = one->a[l], &v = two->a[l];
      EXPECT_EQ(u.period, v.period);
      EXPECT_EQ(u.impacts_per_cycle, v.impacts_per_cycle);
      EXPECT_EQ(u.label, v.label);
      EXPECT_EQ(u.lyapunov, v.lyapunov);
      EXPECT_EQ(u.lyapunov_err, v.lyapunov_err);
      EXPECT_EQ(u.lyapunov_benettin, v.lyapunov_benettin);
      EXPECT_EQ(u.floquet_max, v.floquet_max);
      EXPECT_EQ(u.floquet_arg, v.floquet_arg);
    }
  }
  std::printf("[independence] omega* %.3f..%.3f: %d periodic, %d chaotic of 13 lanes (%s, batch %d)\n", lo, hi,
              periodic, chaotic, target_name(best_target()).c_str(), batch_width(best_target(), Precision::Double));
}

TEST(AnalysisIndependence, PaperBandOnEveryTargetAndThreadCount) {
  expect_independent(make_setup(8), 1.3, 2.6, kPaperTransient, kPaperRecord);
}

TEST(AnalysisIndependence, ChaoticBandOnEveryTargetAndThreadCount) {
  // 2 x kStiffTransient: the P-2 lane at 2.575 leaves a long chaotic transient after 500 periods on some targets and
  // not on others (rounding decides when), and only a settled lane has one label on every target.
  expect_independent(stiff_setup(8), 2.5, 2.8, 2 * kStiffTransient, kStiffRecord);
}

} // namespace
} // namespace vs::test
