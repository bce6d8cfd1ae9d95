// The sweep and trace commands end to end: output against the library, bad input, --modal, interruption.
#include "io/h5file.hpp"
#include "kernels/kernel_api.hpp"
#include "model/modes.hpp"
#include "model/params.hpp"
#include "support/cli_runner.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <spawn.h>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

extern char** environ;

namespace vs::test {
namespace {

struct SweepFile {
  std::vector<double> omega, time, impulse, duration;
  std::vector<int64_t> offsets;
  std::vector<int32_t> status;
  int64_t complete = -1, lanes_done = -1;
};

SweepFile read_sweep(const std::string& path) {
  H5Reader r(path);
  SweepFile f;
  f.omega = r.read_vector<double>("/omega_star");
  f.offsets = r.read_vector<int64_t>("/impacts/offsets");
  f.time = r.read_vector<double>("/impacts/time_star");
  f.impulse = r.read_vector<double>("/impacts/impulse_star");
  f.duration = r.read_vector<double>("/impacts/duration_star");
  f.status = r.read_vector<int32_t>("/lane_status");
  f.complete = r.read_int_attr("/", "complete");
  f.lanes_done = r.read_int_attr("/", "lanes_done");
  return f;
}

// The file holds exactly what run_lanes computes for the same lanes (the CLI adds no arithmetic of its own).
TEST(CliSweep, FileEqualsLibraryRun) {
  ScratchDir dir;
  const std::string out = dir.file("s.h5");
  const RunResult r = run_cli({"sweep", "--preset", "paper2007", "--omega-list", "1.36,2.04,2.3,0.9,3.1", "--transient",
                               "30", "--record", "6", "--out", out, "--quiet"});
  ASSERT_TRUE(r.ok()) << r;
  const SweepFile f = read_sweep(out);
  EXPECT_EQ(f.complete, 1);
  const Params p = paper2007();
  const ModalModel mm = solve_modes(p).modal();
  std::vector<LaneSpec> lanes;
  for (double w : f.omega) lanes.push_back({w, 9.81, p.damping.xi0, p.damping.xi1, p.contact.c});
  KernelConfig cfg;
  cfg.transient = 30;
  cfg.record = 6;
  LaneResults ref;
  run_lanes(mm, lanes, cfg, Precision::Double, Target::Best, ref);
  ASSERT_EQ(f.offsets, ref.offsets);
  ASSERT_GT(ref.impacts.size(), 0u);
  for (size_t i = 0; i < ref.impacts.size(); ++i) {
    EXPECT_EQ(f.time[i], ref.impacts[i].time_star);
    EXPECT_EQ(f.impulse[i], ref.impacts[i].impulse_star);
    EXPECT_EQ(f.duration[i], ref.impacts[i].duration_star);
  }
  EXPECT_EQ(f.status, ref.status);
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"s.h5"});
}

// Every --compress level holds the same numbers; no compression takes the most room.
TEST(CliSweep, CompressLevelsHoldTheSameNumbers) {
  ScratchDir dir;
  std::vector<SweepFile> files;
  std::vector<std::uintmax_t> sizes;
  for (const char* level : {"0", "1", "9"}) {
    const std::string out = dir.file(std::string("c") + level + ".h5");
    const RunResult r = run_cli({"sweep", "--preset", "paper2007", "--omega", "0.6:3.4:40", "--transient", "20",
                                 "--record", "10", "--compress", level, "--out", out, "--quiet"});
    ASSERT_TRUE(r.ok()) << r;
    files.push_back(read_sweep(out));
    sizes.push_back(std::filesystem::file_size(out));
  }
  ASSERT_GT(files[0].impulse.size(), 0u);
  for (size_t i = 1; i < files.size(); ++i) {
    EXPECT_EQ(files[i].offsets, files[0].offsets);
    EXPECT_EQ(files[i].time, files[0].time);
    EXPECT_EQ(files[i].impulse, files[0].impulse);
    EXPECT_EQ(files[i].duration, files[0].duration);
    EXPECT_LT(sizes[i], sizes[0]) << "level " << (i == 1 ? 1 : 9);
  }
}

// Modal data written by `modes --out` drives the sweep to the same result as the exact modes.
TEST(CliSweep, ModalFileDrivesTheSameSweep) {
  ScratchDir dir;
  ASSERT_TRUE(run_cli({"modes", "--preset", "paper2007", "--out", dir.file("m.h5")}).ok());
  const std::vector<std::string> common = {"sweep", "--omega",  "1:3:7", "--transient",
                                           "20",    "--record", "5",     "--quiet"};
  auto args_exact = common, args_modal = common;
  args_exact.insert(args_exact.end(), {"--out", dir.file("a.h5")});
  args_modal.insert(args_modal.end(), {"--modal", dir.file("m.h5"), "--out", dir.file("b.h5")});
  ASSERT_TRUE(run_cli(args_exact).ok());
  const RunResult rm = run_cli(args_modal);
  ASSERT_TRUE(rm.ok()) << rm;
  const SweepFile a = read_sweep(dir.file("a.h5")), b = read_sweep(dir.file("b.h5"));
  EXPECT_EQ(a.offsets, b.offsets);
  EXPECT_EQ(a.impulse, b.impulse);
  EXPECT_EQ(a.time, b.time);
}

// The paper structure's antisymmetric modes are dropped by default (also with --precision auto and with
// --continuation, which put lanes together one by one) and propagated with --all-modes: the file says which
// (modes_propagated), and the contacts agree to rounding.
TEST(CliSweep, AllModesPropagatesTheDroppedModesToTheSameContacts) {
  ScratchDir dir;
  const std::vector<std::string> common = {"sweep",       "--preset", "paper2007", "--omega", "0.6:3.4:11",
                                           "--transient", "30",       "--record",  "8",       "--quiet"};
  auto dropped = common, all = common;
  dropped.insert(dropped.end(), {"--out", dir.file("d.h5")});
  all.insert(all.end(), {"--all-modes", "--out", dir.file("a.h5")});
  ASSERT_TRUE(run_cli(dropped).ok());
  ASSERT_TRUE(run_cli(all).ok());
  EXPECT_EQ(H5Reader(dir.file("d.h5")).read_int_attr("/", "modes_propagated"), 4);
  EXPECT_EQ(H5Reader(dir.file("a.h5")).read_int_attr("/", "modes_propagated"), 8);
  for (const std::vector<std::string>& extra :
       {std::vector<std::string>{"--precision", "auto"}, std::vector<std::string>{"--continuation", "up"}}) {
    auto args = common;
    args.insert(args.end(), extra.begin(), extra.end());
    args.insert(args.end(), {"--out", dir.file("x.h5")});
    ASSERT_TRUE(run_cli(args).ok()) << extra[0];
    EXPECT_EQ(H5Reader(dir.file("x.h5")).read_int_attr("/", "modes_propagated"), 4) << extra[0];
    std::filesystem::remove(dir.file("x.h5"));
  }
  const SweepFile a = read_sweep(dir.file("d.h5")), b = read_sweep(dir.file("a.h5"));
  ASSERT_EQ(a.offsets, b.offsets);
  ASSERT_GT(b.impulse.size(), 0u);
  double scale = 0;
  for (double v : b.impulse) scale = std::max(scale, std::abs(v));
  for (size_t i = 0; i < b.impulse.size(); ++i) {
    EXPECT_NEAR(a.impulse[i], b.impulse[i], 1e-12 * scale);
    EXPECT_NEAR(a.time[i], b.time[i], 1e-12 * b.time[i]);
  }
}

// Each bad input: exit code 2, a message naming the problem, and no file written.
TEST(CliSweep, BadInputExitsTwoAndWritesNothing) {
  ScratchDir dir;
  const std::string out = dir.file("x.h5");
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"--omega-list", "0,1.2"}, "omega"},
      {{"--omega-list", "-1"}, "omega"},
      {{"--omega", "1:2:0"}, "COUNT"},
      {{"--omega", "2:1:5"}, "MAX"},
      {{"--omega", "1:2"}, "MIN:MAX:COUNT"},
      {{"--omega-list", ""}, "omega-list"},
      {{}, "--omega"},
      {{"--omega", "1:2:3", "--omega-list", "1"}, "exactly one"},
      {{"--omega", "1:2:3", "--record", "0"}, "--record"},
      {{"--omega", "1:2:3", "--transient", "-1"}, "--transient"},
      {{"--omega", "1:2:3", "--precision", "half"}, "--precision"},
      {{"--omega", "1:2:3", "--target", "neon"}, "--target"},
      {{"--omega", "1:2:3", "--steps-per-period", "2"}, "--steps-per-period"},
      {{"--omega", "1:2:3", "--modal", dir.file("missing.h5")}, "missing.h5"},
      {{"--omega", "1:2:3", "--set", "damping.xi1=1.5"}, "damping.xi1"},
      {{"--omega", "1:2:3", "--compress", "10"}, "--compress = 10: must be in [0, 9]"},
      {{"--omega", "1:2:3", "--compress", "-1"}, "--compress = -1: must be in [0, 9]"},
  };
  for (const auto& [extra, needle] : cases) {
    std::vector<std::string> args = {"sweep", "--out", out, "--quiet"};
    args.insert(args.end(), extra.begin(), extra.end());
    const RunResult r = run_cli(args);
    EXPECT_EQ(r.exit_code, 2) << r;
    EXPECT_NE(r.err.find(needle), std::string::npos) << "expected '" << needle << "' in: " << r.err;
    EXPECT_TRUE(dir.entries().empty()) << r;
  }
  const RunResult r = run_cli({"sweep", "--omega", "1:2:3", "--out", dir.file("no/such/dir/x.h5"), "--quiet"});
  EXPECT_EQ(r.exit_code, 2) << r;
  EXPECT_NE(r.err.find("does not exist"), std::string::npos) << r.err;
  EXPECT_TRUE(dir.entries().empty());
}

// --modes auto: the file's mode count is the chosen one and its evidence is consistent; the sweep equals a plain
// run with that count.
TEST(CliSweep, ModesAutoRecordsItsEvidence) {
  ScratchDir dir;
  const std::vector<std::string> common = {"sweep", "--preset",         "paper2007", "--set",      "contact.k=3.99e7",
                                           "--set", "damping.xi1=0.05", "--omega",   "1.5:2.1:32", "--transient",
                                           "300",   "--record",         "16"};
  auto args = common;
  args.insert(args.end(), {"--modes", "auto", "--modes-pilot", "8", "--modes-max", "16", "--out", dir.file("a.h5")});
  const RunResult r = run_cli(args);
  ASSERT_TRUE(r.ok()) << r;
  EXPECT_NE(r.err.find("<- chosen"), std::string::npos) << r.err;
  H5Reader f(dir.file("a.h5"));
  const int64_t chosen = f.read_int_attr("/modes_auto", "chosen");
  EXPECT_EQ(f.read_int_attr("/", "modes"), chosen);
  EXPECT_EQ(f.read_int_attr("/modes_auto", "reference"), 16);
  const double tol = f.read_double_attr("/modes_auto", "tol");
  EXPECT_EQ(tol, 0.02);
  const auto cand = f.read_doubles_attr("/modes_auto", "candidates"), err = f.read_doubles_attr("/modes_auto", "error");
  EXPECT_EQ(cand, (std::vector<double>{2, 3, 4, 6, 8, 12, 16}));
  ASSERT_EQ(err.size(), cand.size());
  EXPECT_EQ(err.back(), 0);
  for (size_t k = 0; k < cand.size(); ++k)
    if (cand[k] >= chosen) {
      EXPECT_LE(err[k], tol) << cand[k];
    }
  const auto at = std::find(cand.begin(), cand.end(), static_cast<double>(chosen)) - cand.begin();
  ASSERT_GT(at, 0);
  EXPECT_GT(err[at - 1], tol);
  const auto pilot = f.read_doubles_attr("/modes_auto", "pilot_omega");
  const auto omega = f.read_vector<double>("/omega_star");
  EXPECT_EQ(pilot.size(), 8u);
  for (double w : pilot) EXPECT_NE(std::find(omega.begin(), omega.end(), w), omega.end()) << w;
  EXPECT_EQ(f.read_doubles_attr("/modes_auto", "pilot_used").size(), 8u);
  EXPECT_NE(f.read_string_attr("/", "params_toml").find("modes = " + std::to_string(chosen)), std::string::npos);
  args = common;
  args.insert(args.end(), {"--modes", std::to_string(chosen), "--quiet", "--out", dir.file("b.h5")});
  ASSERT_TRUE(run_cli(args).ok());
  const SweepFile a = read_sweep(dir.file("a.h5")), b = read_sweep(dir.file("b.h5"));
  EXPECT_EQ(a.offsets, b.offsets);
  EXPECT_EQ(a.impulse, b.impulse);
}

// --precision auto without --analyze: double lanes equal the all-double run, float lanes meet --accuracy on
// this periodic band, and the file says which lane ran in what.
TEST(CliSweep, PrecisionAutoAgainstAllDouble) {
  ScratchDir dir;
  const std::vector<std::string> common = {"sweep",       "--preset", "paper2007", "--omega", "1.2:1.6:96",
                                           "--transient", "400",      "--record",  "20",      "--quiet"};
  auto a_args = common, d_args = common;
  a_args.insert(a_args.end(), {"--precision", "auto", "--accuracy", "1e-4", "--out", dir.file("a.h5")});
  d_args.insert(d_args.end(), {"--precision", "double", "--out", dir.file("d.h5")});
  const RunResult r = run_cli(a_args);
  ASSERT_TRUE(r.ok()) << r;
  ASSERT_TRUE(run_cli(d_args).ok());
  H5Reader f(dir.file("a.h5"));
  EXPECT_EQ(f.read_string_attr("/", "precision"), "auto");
  EXPECT_EQ(f.read_double_attr("/precision_auto", "accuracy"), 1e-4);
  const auto used = f.read_vector<int32_t>("/precision_used", 96);
  const auto samples = f.read_vector<int64_t>("/precision_auto/sample_lane");
  EXPECT_EQ(static_cast<int64_t>(samples.size()), f.read_int_attr("/precision_auto", "blocks"));
  const SweepFile a = read_sweep(dir.file("a.h5")), d = read_sweep(dir.file("d.h5"));
  int floats = 0;
  for (size_t l = 0; l < 96; ++l) {
    const int64_t n = a.offsets[l + 1] - a.offsets[l];
    ASSERT_EQ(n, d.offsets[l + 1] - d.offsets[l]) << l;
    double scale = 0, diff = 0;
    for (int64_t i = 0; i < n; ++i) {
      scale = std::max(scale, d.impulse[d.offsets[l] + i]);
      diff = std::max(diff, std::abs(a.impulse[a.offsets[l] + i] - d.impulse[d.offsets[l] + i]));
    }
    floats += used[l];
    if (used[l])
      EXPECT_LE(diff, 1e-4 * scale) << l;
    else
      EXPECT_EQ(diff, 0) << l;
  }
  EXPECT_GT(floats, 48);
}

// Bad values of the automatic options: exit 2, the option, its value and the allowed range named, no file.
TEST(CliSweep, AutoOptionsRejectBadValues) {
  ScratchDir dir;
  const std::vector<std::pair<std::vector<std::string>, std::vector<std::string>>> cases = {
      {{"--modes", "auto", "--modes-tol", "-1"}, {"--modes-tol", "-1", "(0, 1]"}},
      {{"--modes", "auto", "--modes-max", "1"}, {"--modes-max", "1", "[2, 100]"}},
      {{"--modes", "auto", "--modes-pilot", "2"}, {"--modes-pilot", "2", "[4, 1000]"}},
      {{"--modes-tol", "0.1"}, {"--modes-tol", "--modes auto"}},
      {{"--precision", "auto", "--accuracy", "0"}, {"--accuracy", "0", "[1e-7, 0.1]"}},
      {{"--accuracy", "1e-3"}, {"--accuracy", "--precision auto"}},
      {{"--precision", "fast"}, {"--precision", "fast", "double, float or auto"}},
      {{"--modes", "fast"}, {"--modes", "fast", "[1, 100] or auto"}},
      {{"--modes", "0"}, {"--modes", "0", "[1, 100] or auto"}},
      {{"--precision", "auto", "--continuation", "up"}, {"--precision auto", "--continuation"}},
  };
  for (const auto& [extra, needles] : cases) {
    std::vector<std::string> args = {"sweep", "--omega", "1:2:3", "--out", dir.file("x.h5"), "--quiet"};
    args.insert(args.end(), extra.begin(), extra.end());
    const RunResult r = run_cli(args);
    EXPECT_EQ(r.exit_code, 2) << r;
    for (const std::string& n : needles) EXPECT_NE(r.err.find(n), std::string::npos) << "'" << n << "' in: " << r.err;
    EXPECT_TRUE(dir.entries().empty()) << r;
  }
  for (const char* cmd : {"trace", "map"}) {
    std::vector<std::string> args = {cmd, "--modes", "auto", "--out", dir.file("t.h5")};
    if (std::string(cmd) == "trace")
      args.insert(args.end(), {"--omega", "1.3"});
    else
      args.insert(args.end(), {"--x", "omega:1:2:3", "--y", "contact.c:0:1e-6:2"});
    const RunResult r = run_cli(args);
    EXPECT_EQ(r.exit_code, 2) << r;
    EXPECT_NE(r.err.find("--modes = auto"), std::string::npos) << r.err;
    EXPECT_TRUE(dir.entries().empty()) << r;
  }
  const RunResult r = run_cli({"trace", "--omega", "1.3", "--precision", "auto", "--out", dir.file("t.h5")});
  EXPECT_EQ(r.exit_code, 2) << r;
  EXPECT_NE(r.err.find("must be double or float"), std::string::npos) << r.err;
}

// SIGINT stops a long sweep between chunks: finished lanes are kept in a file marked incomplete.
TEST(CliSweep, InterruptKeepsFinishedLanes) {
  ScratchDir dir;
  const std::string out = dir.file("big.h5");
  const std::string cli = cli_path();
  std::vector<std::string> args = {cli,  "sweep", "--omega", "0.5:3.5:400000", "--transient", "100", "--record",
                                   "50", "--out", out,       "--quiet"};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  // The signal must arrive while lanes are being computed: before the handlers are installed (setup is slow on a
  // loaded machine) it ends the process, before the first chunk finishes nothing is kept. Retry later then.
  int status = 0;
  for (int delay_ms : {2500, 8000, 20000}) {
    pid_t pid = 0;
    ASSERT_EQ(posix_spawn(&pid, cli.c_str(), nullptr, nullptr, argv.data(), environ), 0);
    std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms));
    kill(pid, SIGINT);
    ASSERT_EQ(waitpid(pid, &status, 0), pid);
    if (WIFEXITED(status) && std::filesystem::exists(out) && read_sweep(out).lanes_done > 0) break;
  }
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 128 + SIGINT);
  ASSERT_TRUE(std::filesystem::exists(out));
  const SweepFile f = read_sweep(out);
  EXPECT_EQ(f.complete, 0);
  ASSERT_GT(f.lanes_done, 0);
  ASSERT_LT(f.lanes_done, 400000);
  ASSERT_EQ(f.offsets.size(), 400001u);
  EXPECT_EQ(f.offsets.back(), static_cast<int64_t>(f.impulse.size()));
  for (int64_t l = 0; l < 400000; ++l) {
    if (l < f.lanes_done)
      ASSERT_NE(f.status[l], kLaneNotRun) << l;
    else
      ASSERT_EQ(f.status[l], kLaneNotRun) << l;
  }
  EXPECT_EQ(f.offsets[f.lanes_done], f.offsets.back()); // lanes not run hold no impacts
  for (const std::string& e : dir.entries()) { // the file, and the parts --resume continues from; nothing partial
    EXPECT_TRUE(e == "big.h5" || e.starts_with("big.h5.parts")) << e;
    EXPECT_EQ(e.find(".partial"), std::string::npos) << e;
  }
}

// trace records the same impacts as a sweep of its frequency (the closed form does not depend on the grid),
// and its samples are consistent with its states.
TEST(CliTrace, MatchesSweepAndStatesMatchGap) {
  ScratchDir dir;
  ASSERT_TRUE(
      run_cli({"trace", "--omega", "2.3", "--transient", "40", "--record", "4", "--out", dir.file("t.h5")}).ok());
  ASSERT_TRUE(run_cli({"sweep", "--omega-list", "2.3", "--transient", "40", "--record", "4", "--out", dir.file("s.h5"),
                       "--quiet"})
                  .ok());
  H5Reader t(dir.file("t.h5"));
  const SweepFile s = read_sweep(dir.file("s.h5"));
  const auto imp = t.read_vector<double>("/impacts/impulse_star"), tin = t.read_vector<double>("/impacts/time_star");
  ASSERT_EQ(imp.size(), s.impulse.size());
  ASSERT_GT(imp.size(), 0u);
  for (size_t i = 0; i < imp.size(); ++i) {
    EXPECT_NEAR(imp[i], s.impulse[i], 1e-10 * std::abs(s.impulse[i]));
    EXPECT_NEAR(tin[i], s.time[i], 1e-9);
  }
  const auto gap = t.read_vector<double>("/gap_star"), y = t.read_vector<double>("/y_star");
  const auto state = t.read_vector<int32_t>("/state");
  ASSERT_EQ(gap.size(), 4u * 64u);
  double amp = 0;
  for (double g : gap) amp = std::max(amp, std::abs(g));
  for (size_t i = 0; i < gap.size(); ++i) {
    if (state[i] == 0)
      EXPECT_GE(gap[i], -1e-9 * amp) << i;
    else
      EXPECT_LE(gap[i], 1e-9 * amp) << i;
  }
  // a = Lm/2, c = 0: the gap is the centroid displacement.
  for (size_t i = 0; i < gap.size(); ++i) EXPECT_NEAR(gap[i], y[i], 1e-12 * amp);
}

} // namespace
} // namespace vs::test
