// --modes auto and --precision auto in the library: the chosen mode count against a converged larger model on
// frequencies the pilot did not see, and the automatic precision against the all-double run.
#include "model/modes.hpp"
#include "model/params.hpp"
#include "sweep/analysis.hpp"
#include "sweep/mode_selection.hpp"
#include "sweep/precision_selection.hpp"
#include "sweep/sweep.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace vs::test {
namespace {

const std::atomic<bool> kNoStop{false};

// Fig. 6's structure (paper k* = 3e5, i.e. k = 3.99e7 N/m; xi 1% / 5%) with n modes per state.
Params fig6(int n) {
  Params p = paper2007();
  p.contact.k = 3.99e7;
  p.damping.xi1 = 0.05;
  p.modes = n;
  return p;
}

// Largest recorded impulse of each lane (written here, not taken from the library).
std::vector<double> peaks_of(const LaneResults& r) {
  std::vector<double> out;
  for (size_t l = 0; l + 1 < r.offsets.size(); ++l) {
    double m = 0;
    for (int64_t i = r.offsets[l]; i < r.offsets[l + 1]; ++i) m = std::max(m, r.impacts[i].impulse_star);
    out.push_back(m);
  }
  return out;
}

// max over the lanes with use[l] of |a - b| / max b.
double band_error(const std::vector<double>& a, const std::vector<double>& b, const std::vector<bool>& use) {
  double scale = 0, err = 0;
  for (size_t l = 0; l < b.size(); ++l)
    if (use[l]) scale = std::max(scale, b[l]);
  for (size_t l = 0; l < b.size(); ++l)
    if (use[l]) err = std::max(err, std::abs(a[l] - b[l]) / scale);
  return err;
}

// A run of the first n modes of `full` over the frequencies, from rest, in double, with the stroboscopic ring.
LaneResults run_modes(const ModalModel& full, int n, const Params& p, const std::vector<double>& omega, int transient,
                      int record) {
  KernelConfig cfg;
  cfg.transient = transient;
  cfg.record = record;
  cfg.strobe = 128;
  LaneResults r;
  run_lanes(truncate_modes(full, n), lanes_for(p, full.omega1, omega), cfg, Precision::Double, Target::Best, r);
  return r;
}

TEST(ModeSelection, TruncatedModelIsTheSmallerSolve) {
  const ModalModel big = solve_modes(fig6(12)).modal(), small = solve_modes(fig6(6)).modal();
  const ModalModel cut = truncate_modes(big, 6);
  ASSERT_EQ(cut.modes, 6);
  for (int s = 0; s < 2; ++s)
    for (int i = 0; i < 6; ++i) {
      EXPECT_NEAR(cut.state[s].omega[i], small.state[s].omega[i], 1e-12 * small.state[s].omega[i]);
      EXPECT_NEAR(cut.state[s].psi[i], small.state[s].psi[i], 1e-12);
      EXPECT_NEAR(cut.state[s].gamma[i], small.state[s].gamma[i], 1e-12);
    }
  EXPECT_LT((cut.T01 - small.T01).cwiseAbs().maxCoeff(), 1e-10);
}

TEST(ModeSelection, CandidatesAndPilot) {
  EXPECT_EQ(mode_candidates(24), (std::vector<int>{2, 3, 4, 6, 8, 12, 16, 24}));
  EXPECT_EQ(mode_candidates(10), (std::vector<int>{2, 3, 4, 6, 8, 10}));
  EXPECT_EQ(pilot_indices(10, 4), (std::vector<size_t>{1, 3, 6, 8}));
  EXPECT_EQ(pilot_indices(3, 4), (std::vector<size_t>{0, 1, 2}));
}

// Fig. 6's first peak pair (1.70, 1.84): N = 4 moves it, larger N agree. The chosen N, decided on 16 pilot
// frequencies, matches a 32-mode model within tol on the 48 other frequencies of the grid; the next smaller candidate
// does not match it on the pilot.
TEST(ModeSelection, ChosenCountMeetsTolOnHeldOutFrequencies) {
  const Params p = fig6(32);
  const ModalModel full = solve_modes(p).modal();
  const std::vector<double> grid = parse_omega_grid("1.5:2.1:64");
  const std::vector<size_t> picked = pilot_indices(grid.size(), 16);
  std::vector<double> pilot, held_out; // the sweep's other 48 frequencies are held out
  for (size_t i = 0; i < grid.size(); ++i)
    (std::find(picked.begin(), picked.end(), i) == picked.end() ? held_out : pilot).push_back(grid[i]);
  ASSERT_EQ(pilot.size(), 16u);
  SweepSpec spec;
  spec.kernel.transient = 600;
  spec.kernel.record = 32;
  ModeSelectionConfig cfg;
  cfg.max_modes = 24;
  const ModeSelection sel = select_modes(full, lanes_for(p, full.omega1, pilot), spec, cfg, kNoStop);
  ASSERT_GT(sel.chosen, 2);
  ASSERT_LT(sel.chosen, sel.reference);
  EXPECT_TRUE(sel.converged);
  // Evidence: the chosen and every larger candidate within tol, the next smaller one not, the reference 0.
  const auto at = std::find(sel.candidates.begin(), sel.candidates.end(), sel.chosen) - sel.candidates.begin();
  for (size_t k = at; k < sel.candidates.size(); ++k) EXPECT_LE(sel.error[k], cfg.tol) << sel.candidates[k];
  EXPECT_GT(sel.error[at - 1], cfg.tol);
  EXPECT_EQ(sel.error.back(), 0);
  EXPECT_EQ(sel.pilot_omega, pilot);
  // Held out: lanes periodic in the 32-mode model, chosen N against it.
  AnalysisConfig steady;
  const LaneResults ref = run_modes(full, 32, p, held_out, 600, 32);
  const LaneResults got = run_modes(full, sel.chosen, p, held_out, 600, 32);
  std::vector<bool> periodic;
  for (size_t l = 0; l < held_out.size(); ++l)
    periodic.push_back(ref.status[l] == kLaneOk &&
                       detect_period(truncate_modes(full, 32), ref, static_cast<int>(l), 128, steady) > 0);
  ASSERT_GT(std::count(periodic.begin(), periodic.end(), true), 30);
  EXPECT_LE(band_error(peaks_of(got), peaks_of(ref), periodic), cfg.tol);
  // Minimal: the next smaller candidate misses tol on the pilot against the 32-mode model.
  const int smaller = sel.candidates[at - 1];
  const LaneResults pref = run_modes(full, 32, p, pilot, 600, 32), psmall = run_modes(full, smaller, p, pilot, 600, 32);
  std::vector<bool> pilot_periodic;
  for (size_t l = 0; l < pilot.size(); ++l)
    pilot_periodic.push_back(detect_period(truncate_modes(full, 32), pref, static_cast<int>(l), 128, steady) > 0);
  EXPECT_GT(band_error(peaks_of(psmall), peaks_of(pref), pilot_periodic), cfg.tol) << "N = " << smaller;
}

TEST(PrecisionSelection, LaneImpulseError) {
  LaneResults a, b;
  a.offsets = b.offsets = {0, 2, 2, 3};
  a.status = b.status = {kLaneOk, kLaneOk, kLaneOk};
  a.impacts = {{1, 2.0, 0}, {2, 4.0, 0}, {3, 1.0, 0}};
  b.impacts = {{1, 2.0, 0}, {2, 4.004, 0}, {3, 1.0, 0}};
  EXPECT_NEAR(lane_impulse_error(a, 0, b, 0), 0.004 / 4.004, 1e-15);
  EXPECT_EQ(lane_impulse_error(a, 1, b, 1), 0);
  EXPECT_TRUE(std::isinf(lane_impulse_error(a, 0, b, 2))); // 2 impacts against 1
  b.status[2] = kLaneEventStorm;
  EXPECT_TRUE(std::isinf(lane_impulse_error(a, 2, b, 2)));
}

// The paper preset over 0.74 - 0.93 holds periodic bands and a chaotic window (0.82 - 0.845): with the analysis
// ingredients, chaotic lanes run in double and equal the all-double run bit for bit, as does every double block;
// float lanes have the double run's period, and periodic ones other than the samples meet the accuracy. Without
// the analysis ingredients the chaotic lanes still run in double.
TEST(PrecisionSelection, AutoAgainstTheAllDoubleRun) {
  const Params p = paper2007();
  const ModalModel mm = solve_modes(p).modal();
  // Lanes 160 - 287 of the grid 0.5:3.5:2000, in the same blocks of 16 as in the whole sweep, whose probes
  // (lanes 216 and 232) miss the chaotic window between them.
  const std::vector<double> all = parse_omega_grid("0.5:3.5:2000");
  const std::vector<double> omega(all.begin() + 160, all.begin() + 288);
  const std::vector<LaneSpec> lanes = lanes_for(p, mm.omega1, omega);
  AnalysisConfig ac;
  ac.period_tol = 1e-4; // float resolves repeats to about 1e-5 (at 1e-6 the analysis rule leaves no block in float)
  SweepSpec spec;
  spec.kernel.transient = 1000;
  spec.kernel.record = 50;
  spec.kernel = analysis_kernel(spec.kernel, ac);
  const SweepResult dbl = run_sweep(mm, lanes, spec, kNoStop, nullptr);
  PrecisionSelectionConfig cfg;
  cfg.analysis = ac;
  PrecisionSelection sel;
  const SweepResult got = run_sweep_auto_precision(mm, lanes, spec, cfg, kNoStop, nullptr, nullptr, sel);
  ASSERT_TRUE(got.complete);
  ASSERT_EQ(sel.lane_float.size(), lanes.size());
  const auto floats = std::count(sel.lane_float.begin(), sel.lane_float.end(), 1);
  EXPECT_GT(floats, 0);
  EXPECT_LT(floats, static_cast<long>(lanes.size()));
  int chaotic = 0, checked = 0;
  for (size_t l = 0; l < lanes.size(); ++l) {
    const bool is_chaotic =
        dbl.lanes.lyapunov[l] > ac.chaos_sigma * dbl.lanes.lyapunov_err[l] && dbl.lanes.lyapunov[l] > ac.chaos_floor;
    chaotic += is_chaotic;
    const int64_t n0 = got.lanes.offsets[l], n1 = got.lanes.offsets[l + 1];
    if (is_chaotic) {
      EXPECT_EQ(sel.lane_float[l], 0) << omega[l];
    }
    if (!sel.lane_float[l]) {
      ASSERT_EQ(n1 - n0, dbl.lanes.offsets[l + 1] - dbl.lanes.offsets[l]) << omega[l];
      for (int64_t i = 0; i < n1 - n0; ++i) {
        EXPECT_EQ(got.lanes.impacts[n0 + i].impulse_star, dbl.lanes.impacts[dbl.lanes.offsets[l] + i].impulse_star);
        EXPECT_EQ(got.lanes.impacts[n0 + i].time_star, dbl.lanes.impacts[dbl.lanes.offsets[l] + i].time_star);
      }
      continue;
    }
    const bool sample =
        std::find(sel.sample_lane.begin(), sel.sample_lane.end(), static_cast<int64_t>(l)) != sel.sample_lane.end();
    // The analysis sees the same period in the float lane as in the double one.
    const int period = detect_period(mm, dbl.lanes, static_cast<int>(l), spec.kernel.strobe, ac);
    EXPECT_EQ(detect_period(mm, got.lanes, static_cast<int>(l), spec.kernel.strobe, ac), period) << omega[l];
    if (sample || period == 0) continue;
    ++checked;
    ASSERT_EQ(n1 - n0, dbl.lanes.offsets[l + 1] - dbl.lanes.offsets[l]) << omega[l];
    double scale = 0, diff = 0;
    for (int64_t i = 0; i < n1 - n0; ++i) {
      const double a = got.lanes.impacts[n0 + i].impulse_star,
                   b = dbl.lanes.impacts[dbl.lanes.offsets[l] + i].impulse_star;
      scale = std::max(scale, b), diff = std::max(diff, std::abs(a - b));
    }
    EXPECT_LE(diff, cfg.accuracy * scale) << omega[l];
  }
  EXPECT_GT(chaotic, 3);
  EXPECT_GT(checked, 40);
  // Without the analysis ingredients the repeat rule alone keeps the chaotic lanes in double, bit for bit.
  SweepSpec plain = spec;
  plain.kernel.tangents = plain.kernel.strobe = 0;
  const SweepResult plain_dbl = run_sweep(mm, lanes, plain, kNoStop, nullptr);
  PrecisionSelection plain_sel;
  const SweepResult plain_got = run_sweep_auto_precision(mm, lanes, plain, cfg, kNoStop, nullptr, nullptr, plain_sel);
  EXPECT_GT(std::count(plain_sel.lane_float.begin(), plain_sel.lane_float.end(), 1), 0);
  for (size_t l = 0; l < lanes.size(); ++l) {
    if (!(dbl.lanes.lyapunov[l] > ac.chaos_sigma * dbl.lanes.lyapunov_err[l] && dbl.lanes.lyapunov[l] > ac.chaos_floor))
      continue;
    EXPECT_EQ(plain_sel.lane_float[l], 0) << omega[l];
    EXPECT_EQ(lane_impulse_error(plain_got.lanes, l, plain_dbl.lanes, l), 0) << omega[l];
  }
}

} // namespace
} // namespace vs::test
