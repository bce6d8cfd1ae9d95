// `modes --json` text: valid JSON whatever the values (NaN and infinities included), and the values of the ModeSet.
#include "io/modes_json.hpp"
#include "model/modes.hpp"
#include "model/params.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <limits>

namespace vs::test {
namespace {

ModeSet paper_modes(int n) {
  Params p = paper2007();
  p.modes = n;
  return solve_modes(p);
}

TEST(ModesJson, HoldsTheModeSetsValuesExactly) {
  const ModeSet ms = paper_modes(3);
  const nlohmann::json j = nlohmann::json::parse(modes_json(ms));
  EXPECT_EQ(j.at("omega1_rad_s").get<double>(), ms.omega1);
  EXPECT_EQ(j.at("k_b").get<double>(), ms.k_b);
  EXPECT_EQ(j.at("modes").get<int>(), 3);
  for (int s = 0; s < 2; ++s) {
    const auto& st = j.at("states").at(s);
    EXPECT_EQ(st.at("omega_rad_s").get<std::vector<double>>(), ms.state[s].omega);
    EXPECT_EQ(st.at("gamma").get<std::vector<double>>(), ms.state[s].gamma);
    EXPECT_EQ(st.at("psi").get<std::vector<double>>(), ms.state[s].psi);
    EXPECT_EQ(st.at("excited").size(), 3u);
  }
  for (int p = 0; p < 3; ++p)
    for (int q = 0; q < 3; ++q) EXPECT_EQ(j.at("T01").at(p).at(q).get<double>(), ms.T01(p, q));
}

// printf("%.17g") wrote nan and inf, which no JSON parser reads; they are null now.
TEST(ModesJson, NonFiniteValuesStayValidJson) {
  ModeSet ms = paper_modes(2);
  ms.state[0].omega[1] = std::numeric_limits<double>::quiet_NaN();
  ms.state[1].gamma[0] = std::numeric_limits<double>::infinity();
  ms.k_b = -std::numeric_limits<double>::infinity();
  ms.T01(0, 1) = std::numeric_limits<double>::quiet_NaN();
  nlohmann::json j;
  ASSERT_NO_THROW(j = nlohmann::json::parse(modes_json(ms)));
  EXPECT_TRUE(j.at("states").at(0).at("omega_rad_s").at(1).is_null());
  EXPECT_TRUE(j.at("states").at(1).at("gamma").at(0).is_null());
  EXPECT_TRUE(j.at("k_b").is_null());
  EXPECT_TRUE(j.at("T01").at(0).at(1).is_null());
  EXPECT_EQ(j.at("states").at(0).at("omega_rad_s").at(0).get<double>(), ms.state[0].omega[0]);
}

} // namespace
} // namespace vs::test
