// Tests of the presets and of reading, checking and writing parameter sets.
#include "model/param_input.hpp"
#include "model/params.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

namespace {

using vs::AmplitudeKind;
using vs::load_params;
using vs::ParamError;
using vs::Params;

// Expects every field of a and b to be exactly equal.
void expect_same(const Params& a, const Params& b) {
  for (const auto& [x, y] : {std::pair{a.beam1, b.beam1}, std::pair{a.beam2, b.beam2}}) {
    EXPECT_EQ(x.E, y.E);
    EXPECT_EQ(x.rho, y.rho);
    EXPECT_EQ(x.b, y.b);
    EXPECT_EQ(x.h, y.h);
    EXPECT_EQ(x.L, y.L);
  }
  EXPECT_EQ(a.body.Lm, b.body.Lm);
  EXPECT_EQ(a.body.m, b.body.m);
  EXPECT_EQ(a.body.J, b.body.J);
  EXPECT_EQ(a.contact.k, b.contact.k);
  EXPECT_EQ(a.contact.a, b.contact.a);
  EXPECT_EQ(a.contact.c, b.contact.c);
  EXPECT_EQ(a.damping.xi0, b.damping.xi0);
  EXPECT_EQ(a.damping.xi1, b.damping.xi1);
  EXPECT_EQ(a.excitation.kind, b.excitation.kind);
  EXPECT_EQ(a.excitation.value, b.excitation.value);
  EXPECT_EQ(a.modes, b.modes);
}

// Writes text to a file under the test temp dir named after the current test; returns its path.
std::string write_config(const std::string& text) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::string path =
      ::testing::TempDir() + "vibrosweep_" + info->test_suite_name() + "_" + info->name() + ".toml";
  std::ofstream(path) << text;
  return path;
}

// The what() of the ParamError that f throws; a test failure if it throws none.
std::string param_error(const std::function<void()>& f) {
  try {
    f();
  } catch (const ParamError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no ParamError thrown";
  return "";
}

// The ParamError message of loading the default preset with the given overrides.
std::string set_error(const std::vector<std::string>& sets) {
  return param_error([&] { load_params("", "", sets); });
}

// The ParamError message of loading the default preset with the given config file text.
std::string config_error(const std::string& text) {
  const std::string path = write_config(text);
  return param_error([&] { load_params("", path, {}); });
}

// k_b = 24 E I / L^3 of a symmetric structure of two clamped-guided beams of height h.
double symmetric_kb(double h, double L) {
  const double E = 69e9, b = 2.54e-2;
  return 24 * E * (b * h * h * h / 12) / (L * L * L);
}

TEST(ParamPreset, Paper2007MatchesTable1WithCorrections) {
  const Params p = vs::paper2007();
  for (const vs::Beam& beam : {p.beam1, p.beam2}) {
    EXPECT_EQ(beam.L, 6.35e-2);
    EXPECT_EQ(beam.E, 69e9);
    EXPECT_EQ(beam.rho, 2690);
    EXPECT_EQ(beam.b, 2.54e-2);
    EXPECT_EQ(beam.h, 3.02e-3);
  }
  EXPECT_EQ(p.body.Lm, 2.54e-2);
  EXPECT_EQ(p.body.m, 3.30e-2);
  EXPECT_EQ(p.body.J, 2.786e-6);
  EXPECT_EQ(p.contact.k, 1.33e6);
  EXPECT_EQ(p.contact.a, 1.27e-2);
  EXPECT_EQ(p.contact.c, 0);
  EXPECT_EQ(p.damping.xi0, 0.01);
  EXPECT_EQ(p.damping.xi1, 0.01);
  EXPECT_EQ(p.excitation.kind, AmplitudeKind::Acceleration);
  EXPECT_EQ(p.excitation.value, 9.81);
  EXPECT_EQ(p.modes, 8);
  EXPECT_NO_THROW(vs::validate(p));
  EXPECT_EQ(vs::preset_names(), std::vector<std::string>{"paper2007"});
}

TEST(ParamInput, DefaultAndNamedPresetArePaper2007) {
  expect_same(load_params("", "", {}), vs::paper2007());
  expect_same(load_params("paper2007", "", {}), vs::paper2007());
}

TEST(ParamInput, UnknownPresetListsTheKnownOnes) {
  const std::string msg = param_error([] { load_params("paper1999", "", {}); });
  EXPECT_NE(msg.find("paper1999"), std::string::npos) << msg;
  EXPECT_NE(msg.find("paper2007"), std::string::npos) << msg;
}

TEST(ParamInput, TomlRoundTripIsExact) {
  Params p = vs::paper2007();
  p.beam1.E = 1e6 * (0.1 + 0.2);
  p.beam1.h = std::nextafter(3.02e-3, 1.0);
  p.beam2.E = std::nextafter(1e13, 0.0);
  p.beam2.L = 1.0 / 3;
  p.body.J = 2.786e-6 * (1 + 3e-16);
  p.body.m = 1e-9;
  p.contact.k = 0;
  p.contact.a = p.body.Lm;
  p.contact.c = -2.0 / 3 * 1e-5;
  p.damping.xi0 = 0;
  p.damping.xi1 = std::nextafter(1.0, 0.0);
  p.excitation = {AmplitudeKind::Displacement, 1.2345678901234567e-5};
  p.modes = vs::kMaxModes;
  for (const Params& q : {vs::paper2007(), p}) {
    const std::string text = vs::to_toml(q);
    SCOPED_TRACE(text);
    expect_same(load_params("", write_config(text), {}), q);
  }
}

TEST(ParamInput, TomlWritesTheAmplitudeKindInUse) {
  const std::string accel = vs::to_toml(vs::paper2007());
  EXPECT_NE(accel.find("accel = 9.81"), std::string::npos) << accel;
  EXPECT_EQ(accel.find("disp"), std::string::npos) << accel;
  EXPECT_EQ(accel.find("kstar"), std::string::npos) << accel;
  const std::string disp = vs::to_toml(load_params("", "", {"excitation.disp=1e-5"}));
  EXPECT_NE(disp.find("disp = 1e-05"), std::string::npos) << disp;
  EXPECT_EQ(disp.find("accel"), std::string::npos) << disp;
}

TEST(ParamInput, ConfigOverridesPresetAndSetOverridesConfigInOrder) {
  const std::string path = write_config("[beam1]\nh = 0.004\nL = 0.07\n[body]\nm = 1\n[model]\nmodes = 12\n");
  const Params p = load_params("", path, {"beam1.h=0.005", "model.modes = 20", "beam1.h=0.006"});
  EXPECT_EQ(p.beam1.h, 0.006);
  EXPECT_EQ(p.beam1.L, 0.07);
  EXPECT_EQ(p.body.m, 1.0);
  EXPECT_EQ(p.modes, 20);
  EXPECT_EQ(p.beam2.h, 3.02e-3);
  EXPECT_EQ(p.contact.k, 1.33e6);
}

TEST(ParamInput, KstarResolvesAgainstTheFinalStructure) {
  EXPECT_NEAR(symmetric_kb(3.02e-3, 6.35e-2), 3.7706e5, 5); // MODEL.md's k_b of the paper set

  const Params p = load_params("", "", {"contact.kstar=10"});
  EXPECT_NEAR(p.contact.k, 10 * symmetric_kb(3.02e-3, 6.35e-2), 1e-9 * p.contact.k);

  const Params q = load_params("", "", {"contact.kstar=2", "beam1.h=0.004", "beam2.h=0.004"});
  EXPECT_NEAR(q.contact.k, 2 * symmetric_kb(0.004, 6.35e-2), 1e-9 * q.contact.k);

  const std::string path = write_config("[contact]\nkstar = 3\n");
  const Params r = load_params("", path, {"beam1.L=0.05", "beam2.L=0.05"});
  EXPECT_NEAR(r.contact.k, 3 * symmetric_kb(3.02e-3, 0.05), 1e-9 * r.contact.k);
}

TEST(ParamInput, LaterSourceOverridesAnExclusivePair) {
  const std::string path = write_config("[contact]\nkstar = 3\n[excitation]\naccel = 2\n");
  const Params p = load_params("", path, {"contact.k=5e5", "excitation.disp=1e-5"});
  EXPECT_EQ(p.contact.k, 5e5);
  EXPECT_EQ(p.excitation.kind, AmplitudeKind::Displacement);
  EXPECT_EQ(p.excitation.value, 1e-5);

  const Params q = load_params("", path, {});
  EXPECT_EQ(q.excitation.kind, AmplitudeKind::Acceleration);
  EXPECT_EQ(q.excitation.value, 2);
}

TEST(ParamInput, BothKeysOfAPairInOneSourceIsAnError) {
  for (const std::string& msg :
       {config_error("[contact]\nk = 1e6\nkstar = 3\n"), set_error({"contact.kstar=3", "contact.k=1e6"})}) {
    EXPECT_NE(msg.find("contact.k "), std::string::npos) << msg;
    EXPECT_NE(msg.find("contact.kstar"), std::string::npos) << msg;
  }
  for (const std::string& msg : {config_error("[excitation]\naccel = 1\ndisp = 1e-5\n"),
                                 set_error({"excitation.accel=1", "excitation.disp=1e-5"})}) {
    EXPECT_NE(msg.find("excitation.accel"), std::string::npos) << msg;
    EXPECT_NE(msg.find("excitation.disp"), std::string::npos) << msg;
  }
}

TEST(ParamInput, InvalidValuesNameKeyAndValue) {
  struct Case {
    std::string set, key, value;
  };
  const std::vector<Case> cases = {
      {"beam1.h=-0.001", "beam1.h", "-0.001"},
      {"beam2.E=0", "beam2.E", "0"},
      {"beam1.L=inf", "beam1.L", "inf"},
      {"beam2.rho=nan", "beam2.rho", "nan"},
      {"beam1.b=-1", "beam1.b", "-1"},
      {"body.Lm=0", "body.Lm", "0"},
      {"body.m=0", "body.m", "0"},
      {"body.J=-1e-6", "body.J", "-1e-06"},
      {"contact.k=-5", "contact.k", "-5"},
      {"contact.k=inf", "contact.k", "inf"},
      {"contact.kstar=-1", "contact.kstar", "-1"},
      {"contact.a=0.03", "contact.a", "0.03"},
      {"contact.a=-0.001", "contact.a", "-0.001"},
      {"contact.c=inf", "contact.c", "inf"},
      {"damping.xi0=1", "damping.xi0", "1"},
      {"damping.xi1=-0.1", "damping.xi1", "-0.1"},
      {"excitation.accel=0", "excitation.accel", "0"},
      {"excitation.disp=-1e-5", "excitation.disp", "-1e-05"},
      {"excitation.accel=inf", "excitation.accel", "inf"},
      {"model.modes=0", "model.modes", "0"},
      {"model.modes=101", "model.modes", "101"},
      {"model.modes=8.5", "model.modes", "8.5"},
      {"model.modes=99999999999", "model.modes", "99999999999"},
      {"beam1.E=abc", "beam1.E", "abc"},
      {"beam1.E=", "beam1.E", "= :"},
  };
  for (const Case& c : cases) {
    const std::string msg = set_error({c.set});
    EXPECT_NE(msg.find(c.key), std::string::npos) << c.set << ": " << msg;
    EXPECT_NE(msg.find(c.value), std::string::npos) << c.set << ": " << msg;
  }
}

// Values that passed a bare > 0 check but overflow or underflow the modal solver (it failed with "cannot bracket
// mode 1", naming no key) are refused by the key's range, named with the value and the range.
TEST(ParamInput, ExtremeValuesAreRefusedWithTheirRange) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"beam1.E=1e308", "beam1.E = 1e+308: must be in ["},
      {"beam2.h=1e-300", "beam2.h = 1e-300: must be in ["},
      {"body.m=1e300", "body.m = 1e+300: must be in ["},
      {"contact.k=1e300", "contact.k = 1e+300: must be in ["},
      {"contact.c=-1e300", "contact.c = -1e+300: must be in ["}};
  for (const auto& [set, prefix] : cases) {
    const std::string msg = set_error({set});
    EXPECT_EQ(msg.rfind(prefix, 0), 0u) << set << ": " << msg;
  }
}

TEST(ParamInput, BoundaryValuesAreAccepted) {
  const Params p = load_params(
      "", "", {"contact.a=0", "contact.c=-1e-5", "contact.k=0", "damping.xi0=0", "model.modes=1", "beam1.E=+7e10"});
  EXPECT_EQ(p.contact.a, 0);
  EXPECT_EQ(p.contact.c, -1e-5);
  EXPECT_EQ(p.beam1.E, 7e10);
  EXPECT_NO_THROW(load_params("", "", {"contact.a=0.0254", "model.modes=100"}));
}

TEST(ParamValidate, MessageNamesKeyValueRangeAndUnit) {
  Params p = vs::paper2007();
  p.beam1.h = -0.001;
  EXPECT_EQ(param_error([&] { vs::validate(p); }), "beam1.h = -0.001: must be in [1e-06, 10] (m)");
  p = vs::paper2007();
  p.contact.a = 0.03;
  EXPECT_EQ(param_error([&] { vs::validate(p); }), "contact.a = 0.03: must be in [0, body.Lm] = [0, 0.0254] (m)");
  p = vs::paper2007();
  p.modes = 0;
  EXPECT_EQ(param_error([&] { vs::validate(p); }), "model.modes = 0: must be in [1, 100]");
}

TEST(ParamInput, ConfigValueErrorsNameKeyValueAndLine) {
  const std::string text_value = config_error("[beam1]\nE = \"69e9\"\n");
  EXPECT_NE(text_value.find("beam1.E = "), std::string::npos) << text_value;
  EXPECT_NE(text_value.find("69e9"), std::string::npos) << text_value;
  EXPECT_NE(text_value.find("line 2"), std::string::npos) << text_value;

  const std::string float_modes = config_error("[model]\nmodes = 8.0\n");
  EXPECT_NE(float_modes.find("model.modes = 8.0"), std::string::npos) << float_modes;
  EXPECT_NE(float_modes.find("integer"), std::string::npos) << float_modes;

  const std::string invalid = config_error("[damping]\nxi1 = 1.5\n");
  EXPECT_NE(invalid.find("damping.xi1 = 1.5"), std::string::npos) << invalid;
}

TEST(ParamInput, UnknownKeysListTheValidOnes) {
  const std::string key = config_error("[beam1]\nE = 1e9\nfoo = 1\n");
  EXPECT_NE(key.find("beam1.foo"), std::string::npos) << key;
  EXPECT_NE(key.find("E, rho, b, h, L"), std::string::npos) << key;
  EXPECT_NE(key.find("line 3"), std::string::npos) << key;

  const std::string section = config_error("[bogus]\nx = 1\n");
  EXPECT_NE(section.find("bogus"), std::string::npos) << section;
  EXPECT_NE(section.find("beam1, beam2, body, contact, damping, excitation, model"), std::string::npos) << section;

  const std::string top = config_error("modes = 8\n");
  EXPECT_NE(top.find("modes"), std::string::npos) << top;

  const std::string set = set_error({"contact.kb=3"});
  EXPECT_NE(set.find("contact.kb"), std::string::npos) << set;
  EXPECT_NE(set.find("k, kstar, a, c"), std::string::npos) << set;

  const std::string malformed = set_error({"beam1.h"});
  EXPECT_NE(malformed.find("section.key=value"), std::string::npos) << malformed;
}

TEST(ParamInput, MalformedTomlGivesParserMessageAndLine) {
  const std::string msg = config_error("[beam1]\nE = 1e9\nh = = 3\n");
  EXPECT_NE(msg.find("invalid TOML"), std::string::npos) << msg;
  EXPECT_NE(msg.find("line 3"), std::string::npos) << msg;
}

TEST(ParamInput, MissingConfigFileIsAnError) {
  const std::string path = ::testing::TempDir() + "vibrosweep_no_such_config.toml";
  const std::string msg = param_error([&] { load_params("", path, {}); });
  EXPECT_NE(msg.find(path), std::string::npos) << msg;
}

} // namespace
