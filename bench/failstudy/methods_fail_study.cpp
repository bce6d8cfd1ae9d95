// "Where methods fail": the five studies behind docs/performance.md's section of that name, each written as a CSV
// into the output directory (argument 1, default "."): grazing misses of a step-end sign check, cost against
// contact stiffness, orthonormality of naive and stable mode shapes, float-double divergence, and the period
// detector at low damping. tools/methods-fail runs it and draws the figures.
#include "kernels/kernel_api.hpp"
#include "model/modes.hpp"
#include "model/params.hpp"
#include "support/naive_shapes.hpp"
#include "support/odeint_oracle.hpp"
#include "sweep/analysis.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <omp.h>
#include <string>
#include <vector>

namespace vs::study {
namespace {

constexpr double kPi = std::numbers::pi;

// Seconds since an arbitrary origin.
double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// The paper set with n modes per state, contact stiffness k and S1 damping xi1, solved.
ModalModel model_of(int n, double k = 1.33e6, double xi1 = 0.01) {
  Params p = paper2007();
  p.modes = n;
  p.contact.k = k;
  p.damping.xi1 = xi1;
  return solve_modes(p).modal();
}

// Runs lanes on all N modes (as Odeint integrates them) and returns the results.
LaneResults run(const ModalModel& m, const std::vector<LaneSpec>& lanes, KernelConfig cfg, Precision prec,
                Target target) {
  LaneResults out;
  cfg.drop_unexcited = false;
  run_lanes(m, lanes, cfg, prec, target, out);
  return out;
}

// Lane l's impacts.
std::vector<ImpactRecord> impacts_of(const LaneResults& r, size_t l) {
  return {r.impacts.begin() + r.offsets[l], r.impacts.begin() + r.offsets[l + 1]};
}

// Number of contacts of `want` (in time order) before the first one `got` lacks within tol in time; -1 if none lacks.
int first_miss(const std::vector<ImpactRecord>& got, const std::vector<ImpactRecord>& want, double tol) {
  for (size_t k = 0; k < want.size(); ++k)
    if (k >= got.size() || std::abs(got[k].time_star - want[k].time_star) > tol) return static_cast<int>(k);
  return -1;
}

// Contacts of one lane in the last `record` of transient + record periods on the reference path (long double,
// scalar, 64 steps per period, safety 2).
int64_t reference_contacts(const ModalModel& m, double omega, int transient, int record) {
  KernelConfig cfg;
  cfg.transient = transient;
  cfg.record = record;
  cfg.steps_per_period = 64;
  cfg.safety = 2;
  return run(m, {LaneSpec{.omega_star = omega}}, cfg, Precision::LongDouble, Target::Scalar).impacts.size();
}

// 1. Grazing: in the paper set the P-2 orbit's two contacts per cycle merge into one at omega* ~ 2.39127, where the
// short separation between them (g > 0 for a moment) shrinks to nothing. The grazing frequency is bisected on the
// reference path; 37 lanes approach it from below, d = 1e-2 .. 1e-9, omega* = omega_g - d. Reference contacts: the
// long double scalar path at 512 steps per period with safety 2.
void grazing(const std::string& dir) {
  const ModalModel m = model_of(8);
  const int transient = 400, record = 100;
  double lo = 2.3912, hi = 2.3914; // two contacts per cycle at lo, one at hi
  while (hi - lo > 1e-11) {
    const double mid = 0.5 * (lo + hi);
    (reference_contacts(m, mid, transient, record) > record * 3 / 4 ? lo : hi) = mid;
  }
  std::printf("grazing frequency omega_g = %.10f\n", lo);
  std::vector<LaneSpec> lanes;
  for (int l = 0; l < 37; ++l) lanes.push_back(LaneSpec{.omega_star = lo - std::pow(10.0, -2.0 - 7.0 * l / 36)});
  KernelConfig cfg;
  cfg.transient = transient;
  cfg.record = record;
  KernelConfig ref_cfg = cfg;
  ref_cfg.steps_per_period = 512;
  ref_cfg.safety = 2;
  const LaneResults ref = run(m, lanes, ref_cfg, Precision::LongDouble, Target::Scalar);
  FILE* f = std::fopen((dir + "/methods-fail-grazing.csv").c_str(), "w");
  std::fprintf(f,
               "detector,steps_per_period,lanes,lanes_missed,contacts_ref,contacts_found,count_equal_lanes,omega_g\n");
  for (const double safety : {0.0, 1.0})
    for (const int steps : {8, 16, 32, 64, 128, 256}) {
      KernelConfig c = cfg;
      c.steps_per_period = steps;
      c.safety = safety;
      const LaneResults got = run(m, lanes, c, Precision::Double, Target::Best);
      int missed = 0, equal = 0;
      int64_t total_ref = 0, total_got = 0;
      for (size_t l = 0; l < lanes.size(); ++l) {
        const auto a = impacts_of(got, l), b = impacts_of(ref, l);
        missed += first_miss(a, b, 1e-6 * 2 * kPi / lanes[l].omega_star) >= 0;
        equal += a.size() == b.size();
        total_ref += b.size();
        total_got += a.size();
      }
      std::fprintf(f, "%s,%d,%zu,%d,%lld,%lld,%d,%.10f\n", safety == 0 ? "sign_check" : "vibrosweep", steps,
                   lanes.size(), missed, static_cast<long long>(total_ref), static_cast<long long>(total_got), equal,
                   lo);
      std::printf("grazing %-10s %3d steps/period: %d of %zu lanes miss a contact; contacts %lld of %lld\n",
                  safety == 0 ? "sign_check" : "vibrosweep", steps, missed, lanes.size(),
                  static_cast<long long>(total_got), static_cast<long long>(total_ref));
    }
  std::fclose(f);
}

// 2. Stiff contact: per lane-period, odeint's (tol 1e-10) steps and seconds against the kernel's as k grows (3 lanes;
// 40 periods from rest), and the contacts of the first 40 periods of each beside the
// long double reference (512 steps per period, safety 2). The kernel's time is the mean of 10 repeats of the same
// 40 periods on one thread (a 400-period run of omega* 1.3 at k = 1e10 does not end: see the section in
// docs/performance.md).
void stiff(const std::string& dir) {
  FILE* f = std::fopen((dir + "/methods-fail-stiff.csv").c_str(), "w");
  std::fprintf(f, "k,odeint_steps_per_lp,odeint_rhs_per_lp,odeint_s_per_lp,kernel_steps_per_lp,kernel_s_per_lp,"
                  "contacts_odeint,contacts_kernel,contacts_reference\n");
  const int transient = 20, record = 20, repeats = 10;
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1); // 3 lanes are one block: a second thread only waits
  for (const double k : {1e5, 1e6, 1e7, 1e8, 1e9, 1e10}) {
    const ModalModel m = model_of(8, k);
    std::vector<LaneSpec> lanes;
    for (const double w : {1.3, 1.9, 2.7}) lanes.push_back(LaneSpec{.omega_star = w});
    const double lane_periods = static_cast<double>(lanes.size()) * (transient + record);
    test::OdeintWork work;
    int64_t n_ode = 0;
    double t0 = now_s();
    for (const LaneSpec& lane : lanes) n_ode += test::odeint_impacts(m, lane, transient, record, 1e-10, &work).size();
    const double t_ode = (now_s() - t0) / lane_periods;
    KernelConfig cfg;
    cfg.transient = transient;
    cfg.record = record;
    const LaneResults got = run(m, lanes, cfg, Precision::Double, Target::Scalar);
    KernelConfig ref_cfg = cfg;
    ref_cfg.steps_per_period = 512;
    ref_cfg.safety = 2;
    const LaneResults ref = run(m, lanes, ref_cfg, Precision::LongDouble, Target::Scalar);
    t0 = now_s();
    for (int r = 0; r < repeats; ++r) run(m, lanes, cfg, Precision::Double, Target::Scalar);
    const double t_k = (now_s() - t0) / (repeats * lane_periods);
    std::fprintf(f, "%g,%.6g,%.6g,%.6g,%d,%.6g,%lld,%zu,%zu\n", k, work.steps / lane_periods,
                 work.rhs_evals / lane_periods, t_ode, cfg.steps_per_period, t_k, static_cast<long long>(n_ode),
                 got.impacts.size(), ref.impacts.size());
    std::printf("stiff k %.0e: per lane-period odeint %.0f steps %.2e s, kernel %d steps %.2e s; contacts odeint %lld "
                "kernel %zu reference %zu\n",
                k, work.steps / lane_periods, t_ode, cfg.steps_per_period, t_k, static_cast<long long>(n_ode),
                got.impacts.size(), ref.impacts.size());
  }
  omp_set_num_threads(threads);
  std::fclose(f);
}

// 3. Many modes: orthonormality error of the first N modes, naive and stable shapes, both states.
void modes(const std::string& dir) {
  Params p = paper2007();
  p.modes = 60;
  const ModeSet ms = solve_modes(p);
  FILE* f = std::fopen((dir + "/methods-fail-modes.csv").c_str(), "w");
  std::fprintf(f, "state,N,beta_L1,naive_err,stable_err\n");
  for (int s = 0; s < 2; ++s) {
    const Eigen::MatrixXd naive = test::naive_gram(ms, s, 60), stable = test::stable_gram(ms, s, 60);
    for (int n = 1; n <= 60; ++n) {
      const double bl = ms.state[s].shape[n - 1].w1.beta * p.beam1.L;
      const double en = test::orthonormality_error(naive, n), es = test::orthonormality_error(stable, n);
      std::fprintf(f, "%d,%d,%.6g,%.6g,%.6g\n", s, n, bl, en, es);
      if (n % 10 == 0 || n == 1)
        std::printf("modes S%d N %2d beta L1 %6.2f: naive %.3e stable %.3e\n", s, n, bl, en, es);
    }
  }
  std::fclose(f);
}

// Energy-norm distance of two strobe states (same contact state s) relative to `scale`.
double strobe_distance(const ModalModel& m, int s, const double* a, const double* b) {
  double sum = 0;
  for (int i = 0; i < m.modes; ++i) {
    const double w = m.state[s].omega[i] / m.omega1;
    sum +=
        w * w * (a[i] - b[i]) * (a[i] - b[i]) + (a[m.modes + i] - b[m.modes + i]) * (a[m.modes + i] - b[m.modes + i]);
  }
  return std::sqrt(sum);
}

// Energy norm of a strobe state.
double strobe_norm(const ModalModel& m, int s, const double* a) {
  std::vector<double> zero(2 * m.modes, 0.0);
  return strobe_distance(m, s, a, zero.data());
}

// 4. Float against double: both from the double run's state after 500 settling periods, per period the energy-norm
// distance of the stroboscopic states relative to the double run's largest norm, in a periodic (omega* 2.50, P-1) and
// the chaotic (2.70) lane of k = 3.99e7, xi 1%/5%.
void float_double(const std::string& dir) {
  const ModalModel m = model_of(8, 3.99e7, 0.05);
  const int periods = 1000, n2 = 2 * m.modes;
  FILE* f = std::fopen((dir + "/methods-fail-float.csv").c_str(), "w");
  std::fprintf(f, "omega_star,period,rel_diff\n");
  for (const double w : {2.50, 2.70}) {
    const std::vector<LaneSpec> lanes(1, LaneSpec{.omega_star = w, .xi1 = 0.05});
    KernelConfig settle;
    settle.transient = 500;
    settle.record = 0;
    const LaneResults r0 = run(m, lanes, settle, Precision::Double, Target::Best);
    const std::vector<LaneStart> start{LaneStart{r0.final_state[0], r0.final_eta, r0.final_eta_dot}};
    KernelConfig cfg;
    cfg.transient = 0;
    cfg.record = periods;
    cfg.strobe = periods;
    LaneResults d, s;
    run_lanes(m, lanes, cfg, Precision::Double, Target::Best, d, &start);
    run_lanes(m, lanes, cfg, Precision::Float, Target::Best, s, &start);
    double scale = 0;
    for (int k = 0; k < periods; ++k)
      scale = std::max(scale, strobe_norm(m, d.strobe_state[k], d.strobe.data() + k * n2));
    double first = 0, worst = 0;
    for (int k = 0; k < periods; ++k) {
      const double diff =
          d.strobe_state[k] != s.strobe_state[k]
              ? 1.0
              : strobe_distance(m, d.strobe_state[k], d.strobe.data() + k * n2, s.strobe.data() + k * n2) / scale;
      std::fprintf(f, "%g,%d,%.6g\n", w, k + 1, diff);
      if (k == 0) first = diff;
      worst = std::max(worst, diff);
    }
    std::printf("float omega* %.2f: relative state difference after 1 period %.3e, max over %d periods %.3e\n", w,
                first, periods, worst);
  }
  std::fclose(f);
}

// 5. Low damping: the period the detector reports after a transient of P periods, for xi = 1e-2, 1e-3, 1e-4 on
// a few lanes of the paper set; the reference period is the one reported after the longest transient.
void low_damping(const std::string& dir) {
  const ModalModel m = model_of(8);
  const AnalysisConfig ac;
  FILE* f = std::fopen((dir + "/methods-fail-damping.csv").c_str(), "w");
  std::fprintf(f, "xi,omega_star,transient,period\n");
  const std::vector<double> omegas = {0.8, 1.36, 1.7, 2.04, 2.3, 2.5, 3.0};
  for (const double xi : {1e-2, 1e-3, 1e-4}) {
    std::vector<LaneSpec> lanes;
    for (const double w : omegas) lanes.push_back(LaneSpec{.omega_star = w, .xi0 = xi, .xi1 = xi});
    for (const int transient : {100, 300, 1000, 3000, 10000, 30000, 100000}) {
      KernelConfig cfg;
      cfg.transient = transient;
      cfg.record = 2 * ac.pmax;
      cfg = analysis_kernel(cfg, ac);
      cfg.tangents = 0;
      const LaneResults r = run(m, lanes, cfg, Precision::Double, Target::Best);
      std::printf("damping xi %.0e transient %5d:", xi, transient);
      for (size_t l = 0; l < lanes.size(); ++l) {
        const int p = detect_period(m, r, static_cast<int>(l), cfg.strobe, ac);
        std::fprintf(f, "%g,%g,%d,%d\n", xi, lanes[l].omega_star, transient, p);
        std::printf(" %d", p);
      }
      std::printf("\n");
    }
  }
  std::fclose(f);
}

} // namespace
} // namespace vs::study

int main(int argc, char** argv) {
  const std::string dir = argc > 1 ? argv[1] : ".";
  const std::string only = argc > 2 ? argv[2] : "";
  if (only.empty() || only == "grazing") vs::study::grazing(dir);
  if (only.empty() || only == "stiff") vs::study::stiff(dir);
  if (only.empty() || only == "modes") vs::study::modes(dir);
  if (only.empty() || only == "float") vs::study::float_double(dir);
  if (only.empty() || only == "damping") vs::study::low_damping(dir);
  return 0;
}
