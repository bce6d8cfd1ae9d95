// The modal solver at its validated upper limit N = kMaxModes: orthonormality, strictly ascending and
// N-independent frequencies, and Wittrick-Williams counts consistent with every computed root.
#include "model/modes.hpp"
#include "model/param_input.hpp"
#include "model/params.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace vs::test {
namespace {

// Relative offset of the count probes from each root: far above the bisection's last-bit resolution and
// far below the smallest relative gap between neighbouring roots (checked per root).
constexpr double kProbe = 1e-10;

Params paper_at(int n) {
  Params p = paper2007();
  p.modes = n;
  return p;
}

// Asymmetric: beam 1 twice as thick, contact at the body's beam-1 end, a very stiff spring.
Params asymmetric_at(int n) {
  Params p = paper_at(n);
  p.beam1.h *= 2;
  p.contact.a = 0;
  p.contact.k = 1e9;
  return p;
}

// Both sets at N = kMaxModes, solved once for the whole file.
struct Solved {
  std::string name;
  Params p;
  ModeSet ms;
};

const std::vector<Solved>& at_limit() {
  static const std::vector<Solved> sets = [] {
    std::vector<Solved> v;
    for (const auto& [name, p] : {std::pair{std::string("paper"), paper_at(kMaxModes)},
                                  std::pair{std::string("asymmetric"), asymmetric_at(kMaxModes)}}) {
      validate(p);
      v.push_back({name, p, solve_modes(p)});
    }
    return v;
  }();
  return sets;
}

TEST(ModesLimits, LimitIsOneHundred) {
  EXPECT_EQ(kMaxModes, 100);
  EXPECT_NO_THROW(validate(paper_at(kMaxModes)));
  EXPECT_NO_THROW(validate(asymmetric_at(kMaxModes)));
  EXPECT_THROW(validate(paper_at(kMaxModes + 1)), ParamError);
}

TEST(ModesLimits, OrthonormalAtMaxModes) {
  for (const Solved& set : at_limit())
    for (int s = 0; s < 2; ++s) {
      SCOPED_TRACE(set.name + " state " + std::to_string(s));
      ASSERT_EQ(set.ms.state[s].omega.size(), static_cast<size_t>(kMaxModes));
      ASSERT_EQ(set.ms.state[s].shape.size(), static_cast<size_t>(kMaxModes));
      const double err = set.ms.orthonormality_error(s);
      EXPECT_LT(err, 1e-10);
      // Spot-check the highest pair with the public mass product as well.
      const auto& sh = set.ms.state[s].shape;
      EXPECT_NEAR(mass_product(set.p, sh[kMaxModes - 1], sh[kMaxModes - 1]), 1, 1e-10);
      EXPECT_NEAR(mass_product(set.p, sh[kMaxModes - 2], sh[kMaxModes - 1]), 0, 1e-10);
      EXPECT_NEAR(mass_product(set.p, sh[0], sh[kMaxModes - 1]), 0, 1e-10);
    }
}

TEST(ModesLimits, FrequenciesAscendStrictlyAtMaxModes) {
  for (const Solved& set : at_limit())
    for (int s = 0; s < 2; ++s) {
      SCOPED_TRACE(set.name + " state " + std::to_string(s));
      const std::vector<double>& w = set.ms.state[s].omega;
      ASSERT_EQ(w.size(), static_cast<size_t>(kMaxModes));
      EXPECT_GT(w[0], 0);
      for (size_t i = 1; i < w.size(); ++i) EXPECT_GT(w[i], w[i - 1]) << "modes " << i << " and " << i + 1;
      for (double x : w) EXPECT_TRUE(std::isfinite(x));
    }
}

TEST(ModesLimits, FirstSixtyIndependentOfModeCount) {
  for (const Solved& set : at_limit()) {
    Params p60 = set.p;
    p60.modes = 60;
    const ModeSet ms60 = solve_modes(p60);
    for (int s = 0; s < 2; ++s) {
      SCOPED_TRACE(set.name + " state " + std::to_string(s));
      ASSERT_EQ(ms60.state[s].omega.size(), 60u);
      for (int i = 0; i < 60; ++i) {
        const double a = set.ms.state[s].omega[i], b = ms60.state[s].omega[i];
        EXPECT_NEAR(a, b, 1e-13 * b) << "mode " << i + 1;
        EXPECT_NEAR(set.ms.state[s].gamma[i], ms60.state[s].gamma[i], 1e-10) << "Gamma of mode " << i + 1;
        EXPECT_NEAR(set.ms.state[s].psi[i], ms60.state[s].psi[i], 1e-10) << "psi of mode " << i + 1;
      }
    }
  }
}

// count_below just below and just above each root gives i - 1 and i, and i between roots i and i + 1.
TEST(ModesLimits, WittrickWilliamsCountsMatchEveryRoot) {
  for (const Solved& set : at_limit())
    for (int s = 0; s < 2; ++s) {
      SCOPED_TRACE(set.name + " state " + std::to_string(s));
      const std::vector<double>& w = set.ms.state[s].omega;
      EXPECT_EQ(count_below(set.p, s, 0.5 * w[0]), 0);
      for (int i = 1; i <= kMaxModes; ++i) {
        const double wi = w[i - 1];
        double gap = i > 1 ? (wi - w[i - 2]) / wi : 1;
        if (i < kMaxModes) gap = std::min(gap, (w[i] - wi) / wi);
        ASSERT_GT(gap, 100 * kProbe) << "mode " << i << ": roots too close for the fixed probe";
        EXPECT_EQ(count_below(set.p, s, wi * (1 - kProbe)), i - 1) << "just below omega_" << i << " = " << wi;
        EXPECT_EQ(count_below(set.p, s, wi * (1 + kProbe)), i) << "just above omega_" << i << " = " << wi;
        if (i < kMaxModes) {
          EXPECT_EQ(count_below(set.p, s, 0.5 * (wi + w[i])), i) << "between omega_" << i << " and omega_" << i + 1;
        }
      }
      // Just past the last computed root the count agrees with the N = kMaxModes run having found them all.
      EXPECT_EQ(count_below(set.p, s, w.back() * (1 + kProbe)), kMaxModes);
    }
}

// The paper set's modes pair up (symmetric, antisymmetric) ever more closely; 59 and 60 lie 2e-4 apart
// relatively. The count still separates them, sampled across the whole gap.
TEST(ModesLimits, NearDegeneratePairFiftyNineSixty) {
  const Solved& paper = at_limit().front();
  ASSERT_EQ(paper.name, "paper");
  for (int s = 0; s < 2; ++s) {
    SCOPED_TRACE("state " + std::to_string(s));
    const std::vector<double>& w = paper.ms.state[s].omega;
    const double w59 = w[58], w60 = w[59];
    const double rel_gap = (w60 - w59) / w59;
    EXPECT_LT(rel_gap, 1e-3) << "the pair is expected to be near-degenerate";
    EXPECT_GT(rel_gap, 1e-6);
    // Pairs are closer than the gaps around them.
    EXPECT_LT(w60 - w59, 0.01 * (w59 - w[57]));
    EXPECT_LT(w60 - w59, 0.01 * (w[60] - w60));
    EXPECT_EQ(paper.ms.state[s].symmetry[58], Symmetry::Symmetric);
    EXPECT_EQ(paper.ms.state[s].symmetry[59], Symmetry::Antisymmetric);
    for (double f : {1e-9, 1e-6, 1e-3, 0.25, 0.5, 0.75, 1 - 1e-3, 1 - 1e-6, 1 - 1e-9})
      EXPECT_EQ(count_below(paper.p, s, w59 + f * (w60 - w59)), 59) << "at fraction " << f << " of the gap";
    for (double f : {1e-9, 1e-6, 1e-3})
      EXPECT_EQ(count_below(paper.p, s, w59 - f * (w60 - w59)), 58) << "below omega_59 by " << f << " of the gap";
    for (double f : {1e-9, 1e-6, 1e-3})
      EXPECT_EQ(count_below(paper.p, s, w60 + f * (w60 - w59)), 60) << "above omega_60 by " << f << " of the gap";
  }
}

// Far above every mode (beta ell beyond the range of int) the count saturates instead of wrapping: it stays above
// kMaxModes (an unchecked cast made it INT_MIN, and the sum overflowed).
TEST(ModesLimits, CountSaturatesAtHugeFrequencies) {
  const Params p = paper_at(8);
  for (int s = 0; s < 2; ++s)
    for (double w : {1e10, 1e12, 1e20, 1e40, 1e100, 1e200, 1e300, 1.7e308})
      EXPECT_GE(count_below(p, s, w), kMaxModes) << "state " << s << " at omega = " << w;
}

} // namespace
} // namespace vs::test
