// Coexisting attractors, stepped-sine continuation and the map command.
#include "io/h5file.hpp"
#include "model/modes.hpp"
#include "model/params.hpp"
#include "support/cli_runner.hpp"
#include "sweep/analysis.hpp"
#include "sweep/multistart.hpp"
#include "sweep/sweep.hpp"

#include <gtest/gtest.h>

#include <set>

namespace vs::test {
namespace {

// A clearance of about 3.3 static gap deflections makes the hardening branch overlap the linear response:
// at omega* = 1.2 an impacting and a non-impacting P-1 coexist. Found by multi-start, checked by label.
TEST(AnalysisMultiStart, FindsTheConstructedBistableCase) {
  Params p = paper2007();
  p.contact.c = 4e-6;
  const ModalModel mm = solve_modes(p).modal();
  AnalysisConfig ac;
  SweepSpec spec;
  spec.kernel.transient = 400;
  spec.kernel.record = 140;
  spec.kernel = analysis_kernel(spec.kernel, ac);
  const int K = 12;
  const std::vector<LaneSpec> base = lanes_for(p, mm.omega1, {1.2});
  std::vector<LaneSpec> lanes(K, base[0]);
  std::vector<LaneStart> starts;
  for (int k = 0; k < K; ++k) starts.push_back(random_start(mm, base[0], 7, 0, k, 3));
  spec.omega_star.assign(K, 1.2);
  const std::atomic<bool> stop{false};
  const SweepResult r = run_sweep(mm, lanes, spec, stop, nullptr, &starts);
  const std::vector<LaneAnalysis> a = analyze_lanes(mm, lanes, spec, r, ac);
  std::vector<int> group(K);
  for (int k = 0; k < K; ++k) group[k] = k;
  const MultiStart ms = group_attractors(mm, r.lanes, a, {group}, spec.kernel.strobe, ac);
  ASSERT_EQ(ms.attractor_count.size(), 1u);
  EXPECT_EQ(ms.attractor_count[0], 2);
  std::set<int32_t> codes;
  for (int k = 0; k < K; ++k) codes.insert(a[k].label_code);
  EXPECT_TRUE(codes.count(kLabelNoContact) && codes.count(kLabelHarmonic)); // the two attractors differ in kind
  double total = 0; // basin fractions over distinct attractors sum to 1
  std::set<int32_t> seen;
  for (int k = 0; k < K; ++k)
    if (seen.insert(ms.attractor[k]).second) total += ms.basin_fraction[k];
  EXPECT_NEAR(total, 1.0, 1e-12);
}

// Each step of a continuation starts from the previous step's final state: re-running one step from that
// state reproduces it exactly, and the chain differs from independent runs from rest only through the start.
TEST(AnalysisContinuation, EachStepStartsFromThePreviousEnd) {
  const Params p = paper2007();
  const ModalModel mm = solve_modes(p).modal();
  SweepSpec spec;
  spec.kernel.transient = 30;
  spec.kernel.record = 10;
  spec.target = Target::Scalar;
  const std::vector<double> grid = {2.3, 2.25, 2.35, 2.2}; // unsorted: the chain visits them in ascending order
  const std::vector<LaneSpec> lanes = lanes_for(p, mm.omega1, grid);
  const std::atomic<bool> stop{false};
  const SweepResult up = run_continuation(mm, lanes, 1, true, spec, stop, nullptr);
  ASSERT_TRUE(up.complete);
  // grid[1] = 2.25 comes right after grid[3] = 2.2 in ascending order.
  LaneStart s;
  s.state = up.lanes.final_state[3];
  s.eta.assign(up.lanes.final_eta.begin() + 3 * mm.modes, up.lanes.final_eta.begin() + 4 * mm.modes);
  s.eta_dot.assign(up.lanes.final_eta_dot.begin() + 3 * mm.modes, up.lanes.final_eta_dot.begin() + 4 * mm.modes);
  LaneResults again;
  const std::vector<LaneStart> starts{s};
  run_lanes(mm, {lanes[1]}, spec.kernel, Precision::Double, Target::Scalar, again, &starts);
  ASSERT_EQ(again.offsets[1], up.lanes.offsets[2] - up.lanes.offsets[1]);
  for (int64_t i = 0; i < again.offsets[1]; ++i)
    EXPECT_EQ(again.impacts[i].impulse_star, up.lanes.impacts[up.lanes.offsets[1] + i].impulse_star);
  // The first step of the chain (2.2) starts from rest, so it equals an ordinary sweep lane.
  const SweepResult plain = run_sweep(mm, {lanes[3]}, spec, stop, nullptr);
  ASSERT_EQ(plain.lanes.offsets[1], up.lanes.offsets[4] - up.lanes.offsets[3]);
  for (int64_t i = 0; i < plain.lanes.offsets[1]; ++i)
    EXPECT_EQ(plain.lanes.impacts[i].impulse_star, up.lanes.impacts[up.lanes.offsets[3] + i].impulse_star);
}

// The map command writes [ny][nx] charts whose cells equal a sweep --analyze of the same row.
TEST(CliMap, CellsEqualTheRowSweeps) {
  ScratchDir dir;
  const RunResult r = run_cli({"map", "--x", "omega:1.3:2.4:5", "--y", "damping.xi1:0.01:0.05:3", "--transient", "300",
                               "--record", "140", "--out", dir.file("m.h5"), "--quiet"});
  ASSERT_TRUE(r.ok()) << r;
  H5Reader h(dir.file("m.h5"));
  const Array2<int32_t> period = h.read_matrix<int32_t>("/period", 3, 5);
  const Array2<double> lyap = h.read_matrix<double>("/lyapunov_max", 3, 5);
  EXPECT_EQ(h.read_int_attr("/", "complete"), 1);
  const std::vector<double> ys = h.read_vector<double>("/y", 3);
  for (size_t row = 0; row < 3; ++row) {
    Params p = paper2007();
    p.damping.xi1 = ys[row];
    const ModalModel mm = solve_modes(p).modal();
    AnalysisConfig ac;
    SweepSpec spec;
    spec.kernel.transient = 300;
    spec.kernel.record = 140;
    spec.kernel = analysis_kernel(spec.kernel, ac);
    spec.omega_star = h.read_vector<double>("/x", 5);
    const std::vector<LaneSpec> lanes = lanes_for(p, mm.omega1, spec.omega_star);
    const std::atomic<bool> stop{false};
    const std::vector<LaneAnalysis> a = analyze_lanes(mm, lanes, spec, run_sweep(mm, lanes, spec, stop, nullptr), ac);
    for (size_t c = 0; c < 5; ++c) {
      EXPECT_EQ(period(row, c), a[c].period) << row << " " << c;
      EXPECT_EQ(lyap(row, c), a[c].lyapunov) << row << " " << c;
    }
  }
  for (int32_t m : h.read_vector<int32_t>("/modes_propagated", 3)) EXPECT_EQ(m, 4); // damping keeps the symmetry
  const RunResult bad = run_cli({"map", "--x", "omega:1:2:3", "--y", "beam2.h:1:2:3", "--out", dir.file("b.h5")});
  EXPECT_EQ(bad.exit_code, 2) << bad;
  EXPECT_NE(bad.err.find("beam2.h"), std::string::npos);
}

// Moving the stop along the body breaks the symmetry the unexcited modes rest on: only the row with the stop at the
// centre drops them.
TEST(CliMap, OnlyTheCentredStopDropsModes) {
  ScratchDir dir;
  const double half = paper2007().body.Lm / 2;
  const std::string y = "contact.a:" + std::to_string(0.5 * half) + ":" + std::to_string(1.5 * half) + ":3";
  const RunResult r = run_cli({"map", "--x", "omega:1.3:2.4:3", "--y", y, "--transient", "50", "--record", "20",
                               "--out", dir.file("m.h5"), "--quiet"});
  ASSERT_TRUE(r.ok()) << r;
  H5Reader h(dir.file("m.h5"));
  EXPECT_NEAR(h.read_vector<double>("/y", 3)[1], half, 1e-12 * half);
  EXPECT_EQ(h.read_vector<int32_t>("/modes_propagated", 3), (std::vector<int32_t>{8, 4, 8}));
}

// --all-modes keeps every mode in the run and the analysis: the same response (the dropped modes stay at rest), and
// a full-phase-space Floquet spectrum that contains the excited one (the two sets do not couple).
TEST(CliMap, AllModesPropagatesEveryModeToTheSameResponse) {
  ScratchDir dir;
  const std::vector<std::string> base = {"map",         "--x", "omega:1.3:2.4:5", "--y", "excitation.accel:6:14:2",
                                         "--transient", "60",  "--record",        "24",  "--quiet"};
  std::vector<std::string> dropped = base, all = base;
  dropped.insert(dropped.end(), {"--out", dir.file("d.h5")});
  all.insert(all.end(), {"--all-modes", "--out", dir.file("a.h5")});
  ASSERT_TRUE(run_cli(dropped).ok());
  const RunResult r = run_cli(all);
  ASSERT_TRUE(r.ok()) << r;
  H5Reader d(dir.file("d.h5")), a(dir.file("a.h5"));
  EXPECT_EQ(d.read_vector<int32_t>("/modes_propagated", 2), (std::vector<int32_t>{4, 4}));
  EXPECT_EQ(a.read_vector<int32_t>("/modes_propagated", 2), (std::vector<int32_t>{8, 8}));
  for (const char* name : {"/period", "/impacts_per_cycle", "/label_code"})
    EXPECT_EQ(d.read_matrix<int32_t>(name, 2, 5).data, a.read_matrix<int32_t>(name, 2, 5).data) << name;
  auto doubles = [](const H5Reader& h, const char* name) { return h.read_matrix<double>(name, 2, 5).data; };
  const std::vector<double> imax_d = doubles(d, "/impulse_max"), imax_a = doubles(a, "/impulse_max");
  const std::vector<double> fl_d = doubles(d, "/floquet_max"), fl_a = doubles(a, "/floquet_max");
  for (int i = 0; i < 10; ++i) {
    EXPECT_NEAR(imax_d[i], imax_a[i], 1e-9 * std::abs(imax_a[i])) << i;
    EXPECT_GE(fl_a[i], fl_d[i] - 1e-9) << i;
  }
}

} // namespace
} // namespace vs::test
