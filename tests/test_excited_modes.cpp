// Dropping the modes nothing excites (model/excited_modes.hpp, KernelConfig::drop_unexcited) against the mode
// solver's symmetry classes and against runs that propagate all N modes, on every target and precision.
#include "kernels/kernel_api.hpp"
#include "model/excited_modes.hpp"
#include "model/modes.hpp"
#include "model/params.hpp"

#include "support/lane_fixtures.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace vs::test {
namespace {

// 37 lanes: no batch width divides it, so every target also runs a scalar tail.
constexpr int kLanes = 37;

Params paper_with(int modes) {
  Params p = paper2007();
  p.modes = modes;
  return p;
}

// Lanes over omega* in [0.5, 3.5] cycling a touching stop, an open gap and a preload (a start in S1).
std::vector<LaneSpec> lanes_of(const ModalModel& m) {
  std::vector<LaneSpec> lanes;
  for (int l = 0; l < kLanes; ++l) {
    const double omega = 0.5 + 3.0 * l / (kLanes - 1);
    const double amp = free_gap_amplitude(m, omega, 9.81, 0.01);
    lanes.push_back(LaneSpec{.omega_star = omega, .c = (l % 3 == 0 ? 0.0 : l % 3 == 1 ? 0.2 : -0.2) * amp});
  }
  return lanes;
}

KernelConfig config(bool drop) {
  KernelConfig cfg;
  cfg.transient = 40;
  cfg.record = 10;
  cfg.strobe = 3;
  cfg.drop_unexcited = drop;
  return cfg;
}

// Indices of state s the solver classifies as antisymmetric.
std::vector<int> antisymmetric(const ModeSet& ms, int s) {
  std::vector<int> r;
  for (size_t i = 0; i < ms.state[s].symmetry.size(); ++i)
    if (ms.state[s].symmetry[i] == Symmetry::Antisymmetric) r.push_back(static_cast<int>(i));
  return r;
}

std::vector<int> complement(const std::vector<int>& keep, int n) {
  std::vector<int> r;
  for (int i = 0, j = 0; i < n; ++i)
    if (j < static_cast<int>(keep.size()) && keep[j] == i)
      ++j;
    else
      r.push_back(i);
  return r;
}

// The modes excited_modes drops are exactly those the solver finds antisymmetric (from the shapes: Y against
// Theta Lm / 2), for mode counts that put the antisymmetric modes at different positions.
TEST(ExcitedModes, DropsExactlyTheAntisymmetricModesOfThePaperStructure) {
  for (int n : {2, 5, 8, 11}) {
    const ModeSet ms = solve_modes(paper_with(n));
    const ModeSubset keep = excited_modes(ms.modal());
    for (int s = 0; s < 2; ++s) {
      EXPECT_EQ(complement(keep.keep[s], n), antisymmetric(ms, s)) << "N = " << n << ", state " << s;
      EXPECT_FALSE(antisymmetric(ms, s).empty()) << "N = " << n;
    }
  }
}

// Off the axis of symmetry (the stop moved along the body) or without the symmetry (a longer beam 2) every mode
// feels the contact, and none is dropped.
TEST(ExcitedModes, KeepsEveryModeWithoutTheSymmetry) {
  Params off = paper_with(8);
  off.contact.a = 0.6 * off.body.Lm;
  Params longer = paper_with(8);
  longer.beam2.L *= 1.25;
  for (const Params& p : {off, longer}) {
    const ModeSubset keep = excited_modes(solve_modes(p).modal());
    EXPECT_EQ(keep.keep[0].size(), 8u);
    EXPECT_EQ(keep.keep[1].size(), 8u);
  }
}

// The dropped modes stay at rest, so the contacts of the run on the kept modes are those of the run on all N: the
// same counts and switches, times and impulses within rounding, the dropped coordinates of the final and
// stroboscopic states 0 and the kept ones equal. Every target, double and float.
TEST(DroppedRun, MatchesTheAllModesRunOnEveryTarget) {
  const ModalModel model = solve_modes(paper_with(8)).modal();
  const std::vector<LaneSpec> lanes = lanes_of(model);
  const ModeSubset keep = excited_modes(model);
  ASSERT_EQ(keep.keep[0].size(), 4u);
  for (Precision prec : {Precision::Double, Precision::Float})
    for (Target t : available_targets()) {
      SCOPED_TRACE(target_name(t) + (prec == Precision::Double ? " double" : " float"));
      LaneResults dropped, all;
      run_lanes(model, lanes, config(true), prec, t, dropped);
      run_lanes(model, lanes, config(false), prec, t, all);
      EXPECT_EQ(dropped.modes_propagated, 4);
      EXPECT_EQ(all.modes_propagated, 8);
      ASSERT_EQ(dropped.offsets, all.offsets);
      EXPECT_EQ(dropped.switches, all.switches);
      EXPECT_EQ(dropped.status, all.status);
      EXPECT_EQ(dropped.final_state, all.final_state);
      const double tol = prec == Precision::Double ? 1e-12 : 1e-5;
      for (int l = 0; l < kLanes; ++l) {
        double scale = 0;
        for (const ImpactRecord& r : lane_impacts(all, l)) scale = std::max(scale, std::abs(r.impulse_star));
        const auto a = lane_impacts(dropped, l), b = lane_impacts(all, l);
        for (size_t k = 0; k < a.size(); ++k) {
          EXPECT_NEAR(a[k].time_star, b[k].time_star, tol * b[k].time_star) << "lane " << l << " impact " << k;
          EXPECT_NEAR(a[k].impulse_star, b[k].impulse_star, tol * scale) << "lane " << l << " impact " << k;
        }
      }
      ASSERT_EQ(dropped.final_eta.size(), all.final_eta.size());
      ASSERT_EQ(dropped.strobe.size(), all.strobe.size());
      double eta_scale = 0;
      for (double v : all.final_eta) eta_scale = std::max(eta_scale, std::abs(v));
      for (int l = 0; l < kLanes; ++l) {
        const int s = all.final_state[l];
        for (int i : complement(keep.keep[s], 8)) EXPECT_EQ(dropped.final_eta[l * 8 + i], 0.0);
        for (int i = 0; i < 8; ++i)
          EXPECT_NEAR(dropped.final_eta[l * 8 + i], all.final_eta[l * 8 + i], tol * eta_scale);
        for (int k = 0; k < 3; ++k) {
          const int ks = all.strobe_state[l * 3 + k];
          EXPECT_EQ(dropped.strobe_state[l * 3 + k], ks);
          for (int i : complement(keep.keep[ks], 8)) EXPECT_EQ(dropped.strobe[(l * 3 + k) * 16 + i], 0.0);
          for (int i = 0; i < 16; ++i)
            EXPECT_NEAR(dropped.strobe[(l * 3 + k) * 16 + i], all.strobe[(l * 3 + k) * 16 + i],
                        tol * std::max(1.0, std::abs(all.strobe[(l * 3 + k) * 16 + i])));
        }
      }
    }
}

// A start that is not at rest in a dropped mode, or a tangent matrix, keeps every mode: the run is the all-modes
// run. A start at rest in the dropped modes only still drops them, and matches the all-modes run from that start; so
// does one Benettin vector (it starts in the excited modes).
TEST(DroppedRun, KeepsEveryModeWhenAStartOrATangentReachesIt) {
  const ModalModel model = solve_modes(paper_with(8)).modal();
  const std::vector<LaneSpec> lanes = lanes_of(model);
  const ModeSubset keep = excited_modes(model);
  const int dropped_mode = complement(keep.keep[0], 8).front(), kept_mode = keep.keep[0].front();
  std::vector<LaneStart> in_dropped(kLanes), in_kept(kLanes);
  for (int l = 0; l < kLanes; ++l) {
    in_dropped[l] = in_kept[l] =
        LaneStart{.state = 0, .eta = std::vector<double>(8, 0.0), .eta_dot = std::vector<double>(8, 0.0)};
    in_dropped[l].eta[dropped_mode] = 1e-7;
    in_kept[l].eta_dot[kept_mode] = 1e-4;
  }
  const Target t = best_target();
  LaneResults a, b;
  run_lanes(model, lanes, config(true), Precision::Double, t, a, &in_dropped);
  run_lanes(model, lanes, config(false), Precision::Double, t, b, &in_dropped);
  EXPECT_EQ(a.modes_propagated, 8);
  expect_results_identical(a, b);
  double moved = 0;
  for (int l = 0; l < kLanes; ++l) moved = std::max(moved, std::abs(a.final_eta[l * 8 + dropped_mode]));
  EXPECT_GT(moved, 0.0) << "the started mode should carry its free decay";

  LaneResults c, d;
  run_lanes(model, lanes, config(true), Precision::Double, t, c, &in_kept);
  run_lanes(model, lanes, config(false), Precision::Double, t, d, &in_kept);
  EXPECT_EQ(c.modes_propagated, 4);
  ASSERT_EQ(c.offsets, d.offsets);
  for (size_t k = 0; k < c.impacts.size(); ++k)
    EXPECT_NEAR(c.impacts[k].impulse_star, d.impacts[k].impulse_star, 1e-12 * std::abs(d.impacts[k].impulse_star));

  KernelConfig benettin = config(true), matrix = config(true);
  benettin.tangents = 1;
  matrix.tangents = 2;
  LaneResults e, f;
  run_lanes(model, lanes, benettin, Precision::Double, t, e);
  run_lanes(model, lanes, matrix, Precision::Double, t, f);
  EXPECT_EQ(e.modes_propagated, 4);
  EXPECT_EQ(f.modes_propagated, 8);
}

} // namespace
} // namespace vs::test
