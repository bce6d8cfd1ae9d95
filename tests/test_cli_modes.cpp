// `vibrosweep modes` end to end: the table, the JSON and the modal file against the library, and the exit
// status, message and absence of output for each kind of bad input.
#include "io/modal_h5.hpp"
#include "model/modal_model.hpp"
#include "model/modes.hpp"
#include "model/params.hpp"
#include "support/cli_runner.hpp"

#include <boost/property_tree/json_parser.hpp>
#include <boost/property_tree/ptree.hpp>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

namespace vs::test {
namespace {

namespace pt = boost::property_tree;

// ------------------------------------------------------------------------------------------ table parsing

// One row of a state's table.
struct TableRow {
  int mode = 0;
  double omega_star = 0, hz = 0, gamma = 0, psi = 0;
  std::string label, note; ///< symmetry class; "unexcited" for a mode sweeps leave out
};

// The parsed table: the header's scales and both states' rows.
struct Table {
  double omega1 = 0, hz1 = 0, k_b = 0, L = 0, k = 0, kstar = 0;
  bool header = false;
  std::vector<TableRow> state[2];
  double orthonormality_error[2] = {-1, -1};
};

// The number that follows `key` in line (e.g. "k_b = "), or NaN if key is absent.
double number_after(const std::string& line, const std::string& key) {
  const auto at = line.find(key);
  if (at == std::string::npos) return std::nan("");
  return std::strtod(line.c_str() + at + key.size(), nullptr);
}

Table parse_table(const std::string& text) {
  Table t;
  std::istringstream in(text);
  std::string line;
  int s = -1;
  while (std::getline(in, line)) {
    if (line.starts_with("omega_1 = ")) {
      t.header = true;
      t.omega1 = number_after(line, "omega_1 = ");
      t.hz1 = number_after(line, "rad/s (");
      t.k_b = number_after(line, "k_b = ");
      t.L = number_after(line, "   L = ");
      t.k = number_after(line, "   k = ");
      t.kstar = number_after(line, "(k* = ");
    } else if (line.starts_with("state S0 (free)")) {
      s = 0;
      t.orthonormality_error[0] = number_after(line, "orthonormality error ");
    } else if (line.starts_with("state S1 (in contact)")) {
      s = 1;
      t.orthonormality_error[1] = number_after(line, "orthonormality error ");
    } else if (s >= 0) {
      std::istringstream row(line);
      TableRow r;
      if (row >> r.mode >> r.omega_star >> r.hz >> r.gamma >> r.psi) {
        row >> r.label >> r.note;
        t.state[s].push_back(r);
      }
    }
  }
  return t;
}

// The label the table prints for a symmetry class.
std::string label_of(Symmetry s) {
  return s == Symmetry::Symmetric ? "symmetric" : s == Symmetry::Antisymmetric ? "antisymmetric" : "";
}

// |printed - exact| within the rounding of a %.6e field (7 significant digits; a %.6g field has 6: pass
// rel = 6e-6), with slack.
void expect_printed(double printed, double exact, double abs_floor, const std::string& what, double rel = 6e-7) {
  EXPECT_NEAR(printed, exact, rel * std::abs(exact) + abs_floor) << what;
}

// ------------------------------------------------------------------------------------------ JSON access

pt::ptree parse_json(const std::string& text) {
  std::istringstream in(text);
  pt::ptree tree;
  pt::read_json(in, tree); // throws on anything that is not exactly one JSON value
  return tree;
}

// A JSON number, converted with strtod (correctly rounded, so %.17g output reads back exactly).
double number(const pt::ptree& node) {
  const std::string& s = node.data();
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || *end != '\0') ADD_FAILURE() << "not a JSON number: '" << s << "'";
  return v;
}

double number(const pt::ptree& tree, const std::string& key) {
  return number(tree.get_child(key));
}

// A JSON array of numbers.
std::vector<double> numbers(const pt::ptree& array) {
  std::vector<double> v;
  for (const auto& [key, child] : array) {
    EXPECT_TRUE(key.empty()) << "object member '" << key << "' where an array element was expected";
    v.push_back(number(child));
  }
  return v;
}

// The i-th element of a JSON array.
const pt::ptree& element(const pt::ptree& array, size_t i) {
  auto it = array.begin();
  std::advance(it, static_cast<long>(std::min(i, array.size())));
  if (it == array.end())
    throw std::out_of_range("JSON array has " + std::to_string(array.size()) + " elements, wanted index " +
                            std::to_string(i));
  return it->second;
}

// Expects two vectors equal to a relative 1e-14 of their largest magnitude (bitwise in practice: the
// CLI prints %.17g of the very same computation).
void expect_same(const std::vector<double>& got, const std::vector<double>& want, const std::string& what) {
  ASSERT_EQ(got.size(), want.size()) << what;
  double scale = 0;
  for (double w : want) scale = std::max(scale, std::abs(w));
  for (size_t i = 0; i < want.size(); ++i) EXPECT_NEAR(got[i], want[i], 1e-14 * scale) << what << "[" << i << "]";
}

void expect_same(const Eigen::MatrixXd& got, const Eigen::MatrixXd& want, const std::string& what) {
  ASSERT_EQ(got.rows(), want.rows()) << what;
  ASSERT_EQ(got.cols(), want.cols()) << what;
  const double scale = want.cwiseAbs().maxCoeff();
  for (Eigen::Index p = 0; p < want.rows(); ++p)
    for (Eigen::Index q = 0; q < want.cols(); ++q)
      EXPECT_NEAR(got(p, q), want(p, q), 1e-14 * scale) << what << "(" << p << ", " << q << ")";
}

// Relative closeness for scalars that must agree to the last few bits.
void expect_rel(double got, double want, double rel, const std::string& what) {
  EXPECT_NEAR(got, want, rel * std::abs(want)) << what;
}

// The static centroid stiffness of a mirror-symmetric structure, from beam theory alone: a centroid force
// translates the rigid body without rotating it, so each beam is a clamped-guided beam, 12 E I / L^3.
double clamped_guided_pair_stiffness(const Beam& beam) {
  const double I = beam.b * beam.h * beam.h * beam.h / 12;
  return 24 * beam.E * I / (beam.L * beam.L * beam.L);
}

std::vector<double> omega_star_of(const ModeSet& ms, int s) {
  std::vector<double> v;
  for (double w : ms.state[s].omega) v.push_back(w / ms.omega1);
  return v;
}

// ------------------------------------------------------------------------------------------ table

TEST(CliModes, DefaultTableMatchesLibrary) {
  const RunResult r = run_cli({"modes"});
  ASSERT_EQ(r.exit_code, 0) << r;
  EXPECT_EQ(r.err, "") << r;

  const Params p = paper2007();
  const ModeSet ms = solve_modes(p);
  const Table t = parse_table(r.out);
  ASSERT_TRUE(t.header) << r;
  expect_printed(t.omega1, ms.omega1, 1e-6, "omega_1 in the header");
  expect_printed(t.hz1, ms.omega1 / (2 * std::numbers::pi), 1e-4, "omega_1 in Hz in the header");
  expect_printed(t.k_b, ms.k_b, 0, "k_b in the header");
  expect_printed(t.L, p.total_length(), 0, "L in the header (%.6g)", 6e-6);
  expect_printed(t.k, p.contact.k, 0, "k in the header");
  expect_printed(t.kstar, p.contact.k / ms.k_b, 0, "k* in the header (%.6g)", 6e-6);

  bool seen_label[2][2] = {{false, false}, {false, false}};
  for (int s = 0; s < 2; ++s) {
    const StateModes& st = ms.state[s];
    ASSERT_EQ(t.state[s].size(), static_cast<size_t>(p.modes)) << "rows of state " << s << "\n" << r;
    EXPECT_LT(t.orthonormality_error[s], 1e-12) << "state " << s;
    EXPECT_GE(t.orthonormality_error[s], 0) << "state " << s;
    for (int i = 0; i < p.modes; ++i) {
      const TableRow& row = t.state[s][i];
      const std::string at = "state " + std::to_string(s) + " mode " + std::to_string(i + 1);
      EXPECT_EQ(row.mode, i + 1) << at;
      // omega* is printed with 8 decimals: rounding contributes at most 5e-9.
      EXPECT_NEAR(row.omega_star, st.omega[i] / ms.omega1, 1e-8) << at;
      EXPECT_NEAR(row.hz, st.omega[i] / (2 * std::numbers::pi), 1e-6) << at;
      expect_printed(row.gamma, st.gamma[i], 1e-12, at + " Gamma");
      expect_printed(row.psi, st.psi[i], 1e-12, at + " psi");
      EXPECT_EQ(row.label, label_of(st.symmetry[i])) << at;
      // The paper set is mirror-symmetric with the contact at mid-body: the classes alternate, the
      // fundamental symmetric, and an antisymmetric mode neither moves the centroid nor loads the contact.
      EXPECT_EQ(row.label, i % 2 == 0 ? "symmetric" : "antisymmetric") << at;
      if (row.label == "antisymmetric") {
        EXPECT_EQ(row.gamma, 0) << at;
        EXPECT_EQ(row.psi, 0) << at;
      }
      // ... and so nothing excites it: it is marked as left out of sweeps, and no symmetric mode is.
      EXPECT_EQ(row.note, row.label == "antisymmetric" ? "unexcited" : "") << at;
      seen_label[s][row.label == "symmetric" ? 0 : 1] = true;
    }
  }
  for (int s = 0; s < 2; ++s)
    EXPECT_TRUE(seen_label[s][0] && seen_label[s][1]) << "state " << s << " lacks a symmetry class";
  // Independent sanity: the omega* column is ascending and the first S0 entry is exactly the scale.
  EXPECT_EQ(t.state[0].front().omega_star, 1.0);
  for (int s = 0; s < 2; ++s)
    for (size_t i = 1; i < t.state[s].size(); ++i)
      EXPECT_GT(t.state[s][i].omega_star, t.state[s][i - 1].omega_star) << "state " << s << " row " << i + 1;
}

TEST(CliModes, ModesOptionSetsRowCount) {
  const RunResult r = run_cli({"modes", "--modes", "3"});
  ASSERT_EQ(r.exit_code, 0) << r;
  const Table t = parse_table(r.out);
  Params p = paper2007();
  p.modes = 3;
  const ModeSet ms = solve_modes(p);
  for (int s = 0; s < 2; ++s) {
    ASSERT_EQ(t.state[s].size(), 3u) << r;
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(t.state[s][i].omega_star, ms.state[s].omega[i] / ms.omega1, 1e-8);
  }
}

// ------------------------------------------------------------------------------------------ JSON

TEST(CliModes, JsonMatchesLibrary) {
  const RunResult r = run_cli({"modes", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r;
  EXPECT_EQ(r.err, "") << r;
  pt::ptree j;
  ASSERT_NO_THROW(j = parse_json(r.out)) << r;

  const Params p = paper2007();
  const ModeSet ms = solve_modes(p);
  const size_t n = static_cast<size_t>(p.modes);
  expect_rel(number(j, "omega1_rad_s"), ms.omega1, 1e-15, "omega1_rad_s");
  expect_rel(number(j, "k_b"), ms.k_b, 1e-15, "k_b");
  expect_rel(number(j, "L"), p.total_length(), 1e-15, "L");
  EXPECT_EQ(number(j, "modes"), p.modes);
  // k_b of the paper set is that of two clamped-guided beams in parallel.
  expect_rel(number(j, "k_b"), clamped_guided_pair_stiffness(p.beam1), 1e-10, "k_b against 24 E I / L1^3");

  const pt::ptree& states = j.get_child("states");
  ASSERT_EQ(states.size(), 2u);
  for (int s = 0; s < 2; ++s) {
    const pt::ptree& st = element(states, static_cast<size_t>(s));
    const std::string at = "states[" + std::to_string(s) + "].";
    for (const char* key : {"omega_star", "omega_rad_s", "gamma", "psi"})
      ASSERT_EQ(st.get_child(key).size(), n) << at << key;
    expect_same(numbers(st.get_child("omega_star")), omega_star_of(ms, s), at + "omega_star");
    expect_same(numbers(st.get_child("omega_rad_s")), ms.state[s].omega, at + "omega_rad_s");
    expect_same(numbers(st.get_child("gamma")), ms.state[s].gamma, at + "gamma");
    expect_same(numbers(st.get_child("psi")), ms.state[s].psi, at + "psi");
    // The paper set's antisymmetric modes are the ones nothing excites (the class comes from the shapes).
    const pt::ptree& excited = st.get_child("excited");
    ASSERT_EQ(excited.size(), n) << at << "excited";
    for (size_t i = 0; i < n; ++i)
      EXPECT_EQ(element(excited, i).get_value<bool>(), ms.state[s].symmetry[i] != Symmetry::Antisymmetric)
          << at << "excited[" << i << "]";
    const double err = number(st, "orthonormality_error");
    EXPECT_GE(err, 0) << at;
    EXPECT_LT(err, 1e-12) << at;
  }

  const pt::ptree& T = j.get_child("T01");
  ASSERT_EQ(T.size(), n);
  Eigen::MatrixXd T01(n, n);
  for (size_t p_row = 0; p_row < n; ++p_row) {
    const std::vector<double> row = numbers(element(T, p_row));
    ASSERT_EQ(row.size(), n) << "T01 row " << p_row;
    for (size_t q = 0; q < n; ++q) T01(static_cast<Eigen::Index>(p_row), static_cast<Eigen::Index>(q)) = row[q];
  }
  expect_same(T01, ms.T01, "T01");
  // Bessel's inequality: truncated expansions of unit-norm modes in a mass-orthonormal basis have
  // coefficient norms <= 1, by rows and by columns.
  for (Eigen::Index q = 0; q < T01.cols(); ++q) EXPECT_LE(T01.col(q).norm(), 1 + 1e-12) << "column " << q;
  for (Eigen::Index q = 0; q < T01.rows(); ++q) EXPECT_LE(T01.row(q).norm(), 1 + 1e-12) << "row " << q;
}

// ------------------------------------------------------------------------------------------ --out

TEST(CliModes, OutWritesModalFileEqualToLibrary) {
  ScratchDir dir;
  const std::string out = dir.file("modal.h5");
  const RunResult r = run_cli({"modes", "--out", out, "--grid", "33"});
  ASSERT_EQ(r.exit_code, 0) << r;
  EXPECT_EQ(r.err, "") << r;
  EXPECT_TRUE(parse_table(r.out).header) << "the table is still printed with --out\n" << r;
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"modal.h5"}) << "partial or stray files left behind";

  ModalModel got;
  ASSERT_NO_THROW(got = read_modal_h5(out));
  const ModalModel want = solve_modes(paper2007()).modal();
  EXPECT_EQ(got.modes, want.modes);
  for (int s = 0; s < 2; ++s) {
    const std::string at = "state" + std::to_string(s) + "/";
    expect_same(got.state[s].omega, want.state[s].omega, at + "omega");
    expect_same(got.state[s].gamma, want.state[s].gamma, at + "gamma");
    expect_same(got.state[s].psi, want.state[s].psi, at + "psi");
    expect_same(got.state[s].Y, want.state[s].Y, at + "Y");
    expect_same(got.state[s].Theta, want.state[s].Theta, at + "Theta");
  }
  expect_same(got.T01, want.T01, "T01");
  expect_rel(got.k, want.k, 1e-15, "k");
  EXPECT_EQ(got.c, want.c);
  expect_rel(got.omega1, want.omega1, 1e-15, "omega1");
  expect_rel(got.k_b, want.k_b, 1e-15, "k_b");
  expect_rel(got.L, want.L, 1e-15, "L");
}

TEST(CliModes, OutReplacesAnExistingFile) {
  ScratchDir dir;
  const std::string out = dir.file("modal.h5");
  std::ofstream(out) << "not an HDF5 file";
  const RunResult r = run_cli({"modes", "--modes", "4", "--json", "--out", out});
  ASSERT_EQ(r.exit_code, 0) << r;
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"modal.h5"});
  ModalModel got;
  ASSERT_NO_THROW(got = read_modal_h5(out));
  EXPECT_EQ(got.modes, 4);
  ASSERT_NO_THROW(parse_json(r.out)) << "--json with --out still prints exactly one JSON object\n" << r;
}

// ------------------------------------------------------------------------------------------ bad input

// One bad invocation: its arguments (before --out) and the fragments stderr must contain.
struct BadCase {
  std::string name;
  std::vector<std::string> args;
  std::vector<std::string> expect_in_err;
};

// Runs a bad invocation with --out into a fresh directory (or, with out_name, that path below it) and
// checks exit code 2, the message, an empty stdout and an untouched directory.
void expect_rejected(const BadCase& c, const std::string& out_name = "out.h5", const std::string& config_text = "") {
  SCOPED_TRACE(c.name);
  ScratchDir dir;
  std::vector<std::string> args;
  for (const std::string& a : c.args) {
    // "@CONFIG" stands for a config file holding config_text, "@DIR" for the scratch directory.
    if (a == "@CONFIG") {
      const std::string path = (dir.path().parent_path() / (dir.path().filename().string() + ".toml")).string();
      std::ofstream(path) << config_text;
      args.push_back(path);
    } else if (a.starts_with("@DIR")) {
      args.push_back(dir.path().string() + a.substr(4));
    } else {
      args.push_back(a);
    }
  }
  args.push_back("--out");
  args.push_back(dir.file(out_name));
  const RunResult r = run_cli(args);
  for (const std::string& a : c.args)
    if (a == "@CONFIG") std::filesystem::remove(dir.path().parent_path() / (dir.path().filename().string() + ".toml"));
  EXPECT_EQ(r.exit_code, 2) << r;
  EXPECT_FALSE(r.signaled) << r;
  EXPECT_EQ(r.out, "") << "nothing on stdout for a rejected invocation\n" << r;
  for (const std::string& frag : c.expect_in_err)
    EXPECT_NE(r.err.find(frag), std::string::npos) << "stderr lacks '" << frag << "'\n" << r;
  EXPECT_TRUE(dir.entries().empty()) << "files created by a rejected invocation: " << dir.entries().size() << "\n" << r;
}

TEST(CliModesBadInput, NegativeThickness) {
  expect_rejected({"beam1.h=-1", {"modes", "--set", "beam1.h=-1"}, {"beam1.h", "-1", "[1e-06, 10]"}});
}

TEST(CliModesBadInput, ContactOffTheBody) {
  expect_rejected({"contact.a=1", {"modes", "--set", "contact.a=1"}, {"contact.a", "1", "[0, body.Lm]", "0.0254"}});
}

TEST(CliModesBadInput, DampingRatioOne) {
  expect_rejected({"damping.xi0=1", {"modes", "--set", "damping.xi0=1"}, {"damping.xi0", "1", "[0, 1)"}});
}

TEST(CliModesBadInput, ZeroModes) {
  expect_rejected({"model.modes=0", {"modes", "--set", "model.modes=0"}, {"model.modes", "0", "[1, 100]"}});
}

TEST(CliModesBadInput, ModesAboveLimit) {
  expect_rejected({"--modes 101", {"modes", "--modes", "101"}, {"modes", "101", "[1, 100]"}});
}

TEST(CliModesBadInput, UnknownSection) {
  expect_rejected({"nosuch.key=1", {"modes", "--set", "nosuch.key=1"}, {"nosuch", "beam1", "contact", "model"}});
}

TEST(CliModesBadInput, UnknownKey) {
  expect_rejected({"beam1.nosuch=1", {"modes", "--set", "beam1.nosuch=1"}, {"beam1.nosuch", "E, rho, b, h, L"}});
}

TEST(CliModesBadInput, MalformedTomlConfig) {
  expect_rejected({"malformed TOML", {"modes", "--config", "@CONFIG"}, {".toml", "line 2", "TOML"}}, "out.h5",
                  "[beam1]\nh = = 3\n");
}

TEST(CliModesBadInput, OutOfRangeValueInConfig) {
  expect_rejected({"config damping.xi1 = 2", {"modes", "--config", "@CONFIG"}, {"damping.xi1", "2", "[0, 1)"}},
                  "out.h5", "[damping]\nxi1 = 2.0\n");
}

TEST(CliModesBadInput, MissingConfigFile) {
  expect_rejected({"missing config", {"modes", "--config", "@DIR/no-such-config.toml"}, {"no-such-config.toml"}});
}

TEST(CliModesBadInput, UnknownPreset) {
  expect_rejected({"unknown preset", {"modes", "--preset", "paper1999"}, {"paper1999", "paper2007"}});
}

TEST(CliModesBadInput, OutIntoMissingDirectory) {
  expect_rejected({"--out into a missing directory", {"modes"}, {"no-such-dir", "does not exist"}},
                  "no-such-dir/modal.h5");
}

TEST(CliModesBadInput, GridOfOnePoint) {
  expect_rejected({"--grid 1", {"modes", "--grid", "1"}, {"--grid", "1", "2"}});
}

TEST(CliModesBadInput, UnknownOption) {
  expect_rejected({"unknown option", {"modes", "--frobnicate"}, {"--frobnicate"}});
}

TEST(CliModesBadInput, MalformedSet) {
  expect_rejected({"--set without '='", {"modes", "--set", "beam1.h"}, {"beam1.h", "section.key=value"}});
}

TEST(CliModesBadInput, NonNumericValue) {
  expect_rejected({"--set beam1.E=abc", {"modes", "--set", "beam1.E=abc"}, {"beam1.E", "abc", "number"}});
}

// ------------------------------------------------------------------------------------------ contact.kstar

TEST(CliModes, KstarScalesByStaticCentroidStiffness) {
  const Params base = paper2007();
  const double k_b = clamped_guided_pair_stiffness(base.beam1); // independent of the solver

  const RunResult table = run_cli({"modes", "--set", "contact.kstar=10"});
  ASSERT_EQ(table.exit_code, 0) << table;
  const Table t = parse_table(table.out);
  ASSERT_TRUE(t.header) << table;
  expect_printed(t.k, 10 * k_b, 0, "k in the table header");
  expect_printed(t.k_b, k_b, 0, "k_b in the table header");
  EXPECT_EQ(t.kstar, 10) << table;

  ScratchDir dir;
  const RunResult json = run_cli({"modes", "--set", "contact.kstar=10", "--json", "--out", dir.file("k.h5")});
  ASSERT_EQ(json.exit_code, 0) << json;
  pt::ptree j;
  ASSERT_NO_THROW(j = parse_json(json.out)) << json;
  const double k_b_json = number(j, "k_b");
  expect_rel(k_b_json, k_b, 1e-10, "k_b in the JSON against 24 E I / L1^3");
  ModalModel mm;
  ASSERT_NO_THROW(mm = read_modal_h5(dir.file("k.h5")));
  expect_rel(mm.k, 10 * k_b_json, 1e-15, "k in the modal file against 10 k_b of the JSON");
  expect_rel(mm.k, 10 * k_b, 1e-10, "k in the modal file against 10 * 24 E I / L1^3");

  // The stiffer spring raises the in-contact fundamental; the free state is untouched.
  Params p = base;
  p.contact.k = mm.k;
  const ModeSet ms = solve_modes(p);
  const pt::ptree& states = j.get_child("states");
  expect_same(numbers(element(states, 0).get_child("omega_rad_s")), ms.state[0].omega, "S0 omega with k* = 10");
  expect_same(numbers(element(states, 1).get_child("omega_rad_s")), ms.state[1].omega, "S1 omega with k* = 10");
  EXPECT_GT(ms.state[1].omega[0], solve_modes(base).state[1].omega[0]);
}

TEST(CliModes, KstarResolvesAgainstTheFinalStructure) {
  // kstar comes first on the command line, the beam lengths after it: k must use the final lengths.
  Params p = paper2007();
  p.beam1.L = p.beam2.L = 0.05;
  const double k_b = clamped_guided_pair_stiffness(p.beam1);
  ScratchDir dir;
  const RunResult r = run_cli({"modes", "--set", "contact.kstar=2.5", "--set", "beam1.L=0.05", "--set", "beam2.L=0.05",
                               "--modes", "2", "--out", dir.file("k.h5")});
  ASSERT_EQ(r.exit_code, 0) << r;
  ModalModel mm;
  ASSERT_NO_THROW(mm = read_modal_h5(dir.file("k.h5")));
  expect_rel(mm.k_b, k_b, 1e-10, "k_b of the shortened beams");
  expect_rel(mm.k, 2.5 * k_b, 1e-10, "k = 2.5 k_b of the shortened beams");
  const Table t = parse_table(r.out);
  expect_printed(t.k, 2.5 * k_b, 0, "k in the table header");
}

// ------------------------------------------------------------------------------------------ runner

// The runner itself, on /bin/sh: streams kept apart, exit status, signals, timeout, stdin, cwd and env.
TEST(CliModesRunner, CapturesWhatTheChildDid) {
  RunOptions sh;
  sh.executable = "/bin/sh";
  const RunResult r = run_program({"-c", "echo to-out; echo to-err >&2; exit 3"}, sh);
  EXPECT_EQ(r.exit_code, 3) << r;
  EXPECT_FALSE(r.signaled);
  EXPECT_EQ(r.out, "to-out\n");
  EXPECT_EQ(r.err, "to-err\n");

  const RunResult killed = run_program({"-c", "kill -TERM $$"}, sh);
  EXPECT_TRUE(killed.signaled) << killed;
  EXPECT_EQ(killed.exit_code, 128 + 15) << killed;

  RunOptions slow = sh;
  slow.timeout_s = 0.3;
  const RunResult hung = run_program({"-c", "exec sleep 30"}, slow);
  EXPECT_TRUE(hung.timed_out) << hung;
  EXPECT_TRUE(hung.signaled) << hung;
  EXPECT_LT(hung.wall_s, 10) << hung;

  ScratchDir dir;
  RunOptions fed = sh;
  fed.stdin_text = "line one\nline two\n";
  fed.cwd = dir.path().string();
  fed.env = {{"VS_RUNNER_PROBE", "a b"}, {"HOME", "/nowhere"}};
  const RunResult io = run_program({"-c", "cat; pwd; printf '%s|%s' \"$VS_RUNNER_PROBE\" \"$HOME\""}, fed);
  EXPECT_EQ(io.exit_code, 0) << io;
  EXPECT_EQ(io.out, "line one\nline two\n" + std::filesystem::canonical(dir.path()).string() + "\na b|/nowhere") << io;
  EXPECT_EQ(run_program({"-c", "cat"}, sh).out, "") << "stdin is empty by default";
}

TEST(CliModesRunner, ReportsStartFailureAndSeparatesStreams) {
  RunOptions missing_exe;
  missing_exe.executable = "/nonexistent/vibrosweep";
  EXPECT_THROW(run_program({}, missing_exe), std::runtime_error);
  RunOptions missing_dir;
  missing_dir.cwd = "/nonexistent-dir-for-vibrosweep-tests";
  EXPECT_THROW(run_cli({"--version"}, missing_dir), std::runtime_error);
  const RunResult r = run_cli({"--version"});
  EXPECT_EQ(r.exit_code, 0) << r;
  EXPECT_NE(r.out.find(VIBROSWEEP_VERSION), std::string::npos) << r;
  const RunResult bad = run_cli({"modes", "--set", "beam1.h=-1"});
  EXPECT_EQ(bad.exit_code, 2) << bad;
  EXPECT_EQ(bad.out, "");
  EXPECT_NE(bad.err, "");
}

} // namespace
} // namespace vs::test
