// The exact modal solver against an independent Hermite-cubic FE model, the paper's modal numbers and limits.
#include "model/modes.hpp"
#include "model/params.hpp"
#include "support/fe_model.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

namespace vs::test {
namespace {

constexpr int kElements = 60; // coarse FE mesh per beam; references extrapolate 60 and 120 elements
constexpr int kCompared = 12; // modes compared per state

// The paper set solved for kCompared modes.
Params paper() {
  Params p = paper2007();
  p.modes = kCompared;
  return p;
}

// An asymmetric set: beam 1 half as thick, contact at a quarter of the body, a stiff spring.
Params asymmetric() {
  Params p = paper();
  p.beam1.h /= 2;
  p.contact.a = p.body.Lm / 4;
  p.contact.k = 1e7;
  return p;
}

// Largest |phi(x)| of one FE mode over its sample points.
double peak(const FeReference& fe, int mode) {
  return fe.shape.col(mode).cwiseAbs().maxCoeff();
}

// Flips FE modes whose sampled shape opposes the exact mode, so both share the exact solver's signs.
void align(FeReference& fe, const ModeSet& ms, int s) {
  for (int m = 0; m < fe.omega.size(); ++m) {
    double dot = 0;
    for (Eigen::Index i = 0; i < fe.x.size(); ++i) dot += fe.shape(i, m) * ms.displacement(s, m, fe.x(i));
    if (dot < 0) fe.flip(m);
  }
}

// The cubic-Hermite result sampled against the exact one: max |difference| / max |FE shape| per mode.
double shape_error(const FeReference& fe, const ModeSet& ms, int s, int m) {
  double err = 0;
  for (Eigen::Index i = 0; i < fe.x.size(); ++i)
    err = std::max(err, std::abs(ms.displacement(s, m, fe.x(i)) - fe.shape(i, m)));
  return err / peak(fe, m);
}

// k-th positive root of cos x cosh x = 1 (clamped-clamped beam, beta L), by bisection near (k + 1/2) pi.
double clamped_clamped_root(int k) {
  double lo = (k + 0.5) * std::numbers::pi - 0.5, hi = lo + 1;
  auto f = [](double x) { return std::cos(x) - 1 / std::cosh(x); };
  const double f_lo = f(lo);
  for (int i = 0; i < 200 && hi - lo > 0; ++i) {
    const double mid = (lo + hi) / 2;
    if ((f(mid) < 0) == (f_lo < 0))
      lo = mid;
    else
      hi = mid;
  }
  return (lo + hi) / 2;
}

// The oracle itself: with Lm = m = J = 0 the structure is one uniform clamped-clamped beam of length L1 + L2.
TEST(ModesFeOracle, UniformClampedClampedBeam) {
  Params p = paper();
  p.beam1.L = 0.04;
  p.beam2 = p.beam1;
  p.beam2.L = 0.06;
  p.body = Body{.Lm = 0, .m = 0, .J = 0};
  const FeReference fe = fe_reference(p, 0, kElements, kCompared);
  const double L = p.total_length(), scale = std::sqrt(p.beam1.EI() / p.beam1.rhoA()) / (L * L);
  EXPECT_NEAR(clamped_clamped_root(1), 4.730040744862704, 1e-13);
  for (int i = 0; i < kCompared; ++i) {
    const double bl = clamped_clamped_root(i + 1);
    EXPECT_NEAR(fe.omega(i) / (bl * bl * scale), 1, 1e-8) << "mode " << i;
  }
}

// The extrapolated reference is converged: doubling both meshes moves frequencies by less than 1e-8 and
// sampled shapes by less than 1e-7 of their peak (S0 of the paper set, S1 of the asymmetric set, whose thin
// beam 1 is hardest).
TEST(ModesFeOracle, ExtrapolationConverged) {
  for (const auto& [p, s] : {std::pair{paper(), 0}, {asymmetric(), 1}}) {
    const FeReference a = fe_reference(p, s, kElements, kCompared);
    const FeReference b = fe_reference(p, s, 2 * kElements, kCompared);
    for (int m = 0; m < kCompared; ++m) {
      SCOPED_TRACE("state " + std::to_string(s) + " mode " + std::to_string(m));
      EXPECT_NEAR(a.omega(m) / b.omega(m), 1, 1e-8);
      // Node i of a beam in a is node 2 i in b.
      Eigen::VectorXd va(2 * (kElements + 1)), vb(va.size());
      for (int beam = 0; beam < 2; ++beam)
        for (int i = 0; i <= kElements; ++i) {
          va(beam * (kElements + 1) + i) = a.shape(beam * (kElements + 1) + i, m);
          vb(beam * (kElements + 1) + i) = b.shape(beam * (2 * kElements + 1) + 2 * i, m);
        }
      if (va.dot(vb) < 0) vb = -vb;
      EXPECT_LT((va - vb).cwiseAbs().maxCoeff() / peak(a, m), 1e-7);
    }
  }
}

// Static centroid stiffness of the symmetric set is 24 E I / L1^3 (each beam clamped-guided), nodally exact
// in FE.
TEST(ModesFeOracle, StaticStiffnessSymmetric) {
  const Params p = paper();
  EXPECT_NEAR(fe_static_centroid_stiffness(p, kElements) / (24 * p.beam1.EI() / std::pow(p.beam1.L, 3)), 1, 1e-10);
}

// One parameter variant of the exact-versus-FE comparison.
struct Variant {
  std::string name;
  Params params;
};

// Prints a variant by its name in failure messages.
void PrintTo(const Variant& v, std::ostream* os) {
  *os << v.name;
}

// The compared variants: the paper set, beam 1 thinner or thicker, contact moved, spring stiffness swept.
std::vector<Variant> variants() {
  std::vector<Variant> v;
  v.push_back({"Paper", paper()});
  Params p = paper();
  p.beam1.h /= 2;
  v.push_back({"H1Halved", p});
  p = paper();
  p.beam1.h *= 2;
  v.push_back({"H1Doubled", p});
  p = paper();
  p.contact.a = 0;
  v.push_back({"ContactAtEnd", p});
  p = paper();
  p.contact.a = p.body.Lm / 4;
  v.push_back({"ContactAtQuarter", p});
  for (const auto& [name, k] : {std::pair{"K1e3", 1e3}, {"K1e5", 1e5}, {"K1e7", 1e7}, {"K1e9", 1e9}}) {
    p = paper();
    p.contact.k = k;
    v.push_back({name, p});
  }
  return v;
}

class ModesFeExact : public ::testing::TestWithParam<Variant> {};

// Frequencies, sampled shapes, Y, Theta, Gamma, psi of the first 12 modes of both states, and k_b.
TEST_P(ModesFeExact, MatchesFe) {
  const Params& p = GetParam().params;
  const ModeSet ms = solve_modes(p);
  const double total_mass = p.beam1.rhoA() * p.beam1.L + p.beam2.rhoA() * p.beam2.L + p.body.m;
  for (int s = 0; s < 2; ++s) {
    FeReference fe = fe_reference(p, s, kElements, kCompared);
    align(fe, ms, s);
    const StateModes& ex = ms.state[s];
    ASSERT_GE(ex.omega.size(), static_cast<size_t>(kCompared));
    for (int m = 0; m < kCompared; ++m) {
      SCOPED_TRACE("state " + std::to_string(s) + " mode " + std::to_string(m));
      const double scale = peak(fe, m); // psi, Y, Theta Lm/2 relative to the mode's largest displacement
      EXPECT_NEAR(ex.omega[m] / fe.omega(m), 1, 1e-6);
      EXPECT_LT(shape_error(fe, ms, s, m), 1e-6);
      EXPECT_NEAR(ex.shape[m].Y, fe.Y(m), 1e-6 * scale);
      EXPECT_NEAR(ex.shape[m].Theta * p.body.Lm / 2, fe.Theta(m) * p.body.Lm / 2, 1e-6 * scale);
      EXPECT_NEAR(ex.psi[m], fe.psi(m), 1e-6 * scale);
      EXPECT_NEAR(ex.gamma[m], fe.gamma(m), 1e-6 * std::sqrt(total_mass)); // sum Gamma^2 = total mass
    }
  }
  const double kb = fe_static_centroid_stiffness(p, kElements);
  EXPECT_NEAR(static_centroid_stiffness(p) / kb, 1, 1e-9);
  EXPECT_NEAR(ms.k_b / kb, 1, 1e-9);
}

INSTANTIATE_TEST_SUITE_P(ModesFe, ModesFeExact, ::testing::ValuesIn(variants()),
                         [](const ::testing::TestParamInfo<Variant>& info) { return info.param.name; });

// Frequency ratio omega_i / omega_1^(0) of mode i of state s.
double ratio(const ModeSet& ms, int s, int i) {
  return ms.state[s].omega[i] / ms.state[0].omega[0];
}

// MODEL.md: S0 ratios 1, 3.460, 8.732, 11.103 (paper 1, 3.46, 8.74, 11.11) and omega_1 = 2967.97 rad/s.
TEST(ModesFePaper, FreeFrequencies) {
  const ModeSet ms = solve_modes(paper());
  EXPECT_NEAR(ms.state[0].omega[0], 2967.97, 0.01);
  EXPECT_NEAR(ms.omega1, ms.state[0].omega[0], 1e-12 * ms.omega1);
  const double expected[] = {1, 3.460, 8.732, 11.103};
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(ratio(ms, 0, i), expected[i], 5e-4) << "mode " << i;
}

// MODEL.md: k = 1.33e6 N/m (paper k* = 1e4) gives a first S1 ratio of 2.121 (paper 2.12).
TEST(ModesFePaper, ContactFrequencyK4) {
  const ModeSet ms = solve_modes(paper());
  EXPECT_NEAR(ratio(ms, 1, 0), 2.121, 5e-4);
}

// Index of the first mode of state s dominated by centroid displacement (a symmetric mode of the symmetric
// set), -1 if none.
int first_symmetric(const ModeSet& ms, int s) {
  const auto& shapes = ms.state[s].shape;
  for (size_t i = 0; i < shapes.size(); ++i)
    if (std::abs(shapes[i].Y) > std::abs(shapes[i].Theta) * ms.params.body.Lm / 2) return static_cast<int>(i);
  return -1;
}

// MODEL.md: k = 1.33e7 N/m (paper k* = 1e5) gives S1 ratios 3.460, 5.741, 9.140, 11.103, and the first
// symmetric mode's centroid deflection drops by 12.07% against S0. The drop is that of the mass-normalized Y;
// normalized by each mode's largest displacement instead it would be 19.78% (the S1 mode peaks on beam 1, not
// on the body).
TEST(ModesFePaper, ContactFrequenciesK5) {
  Params p = paper();
  p.contact.k = 1.33e7;
  const ModeSet ms = solve_modes(p);
  const double expected[] = {3.460, 5.741, 9.140, 11.103};
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(ratio(ms, 1, i), expected[i], 5e-4) << "mode " << i;
  const int s0 = first_symmetric(ms, 0), s1 = first_symmetric(ms, 1);
  EXPECT_EQ(s0, 0);
  EXPECT_EQ(s1, 1);
  const double drop = 1 - ms.state[1].shape[s1].Y / ms.state[0].shape[s0].Y;
  EXPECT_NEAR(100 * drop, 12.07, 0.2);
}

// MODEL.md: the antisymmetric mode (Y = 0 for a = Lm/2) is the lowest S1 mode above k = 4.24e6 N/m.
TEST(ModesFePaper, AntisymmetricBecomesLowest) {
  Params p = paper();
  p.contact.k = 4.0e6;
  EXPECT_EQ(first_symmetric(solve_modes(p), 1), 0);
  p.contact.k = 4.5e6;
  const ModeSet ms = solve_modes(p);
  const ModeShape& lowest = ms.state[1].shape[0];
  EXPECT_NEAR(lowest.Y, 0, 1e-9 * std::abs(lowest.Theta) * p.body.Lm / 2);
  EXPECT_EQ(first_symmetric(ms, 1), 1);
}

// MODEL.md: k_b = 24 E I / L1^3 = 3.7706e5 N/m for the symmetric set.
TEST(ModesFePaper, StaticStiffness) {
  const Params p = paper();
  const double kb = static_centroid_stiffness(p);
  EXPECT_NEAR(kb, 3.7706e5, 5); // to the printed digits
  EXPECT_NEAR(kb / (24 * p.beam1.EI() / std::pow(p.beam1.L, 3)), 1, 1e-10);
  EXPECT_NEAR(solve_modes(p).k_b / kb, 1, 1e-12);
}

// k = 0: S1 is S0 (same computation), so its frequencies match to rounding and T01 is S0's Gram matrix, the
// identity.
TEST(ModesFeLimits, ZeroStiffnessIsFree) {
  Params p = paper();
  p.contact.k = 0;
  const ModeSet ms = solve_modes(p);
  for (int i = 0; i < kCompared; ++i)
    EXPECT_NEAR(ms.state[1].omega[i] / ms.state[0].omega[i], 1, 1e-14) << "mode " << i;
  EXPECT_LT((ms.T01 - Eigen::MatrixXd::Identity(kCompared, kCompared)).cwiseAbs().maxCoeff(), 1e-14);
}

// k = 1e12 N/m approaches the FE structure with the contact point pinned; the gap is O(structure stiffness /
// k), 2.6e-5 at most over the first 12 modes (a = Lm/2 and Lm/4).
TEST(ModesFeLimits, StiffSpringIsPinned) {
  for (const double a : {0.5, 0.25}) {
    Params p = paper();
    p.contact.k = 1e12;
    p.contact.a = a * p.body.Lm;
    const ModeSet ms = solve_modes(p);
    const FeReference pinned = fe_reference(p, kFePinned, kElements, kCompared);
    for (int i = 0; i < kCompared; ++i)
      EXPECT_NEAR(ms.state[1].omega[i] / pinned.omega(i), 1, 5e-5) << "a/Lm " << a << " mode " << i;
  }
}

// For a = Lm/2 on the symmetric set the spring does not see antisymmetric modes (Y = 0): same frequency in
// S1.
TEST(ModesFeLimits, AntisymmetricModesIgnoreSpring) {
  for (const double k : {1.33e6, 1.33e7, 1e9}) {
    Params p = paper();
    p.contact.k = k;
    const ModeSet ms = solve_modes(p);
    int found = 0;
    for (int i = 0; i < kCompared; ++i) {
      const ModeShape& m = ms.state[1].shape[i];
      if (std::abs(m.Y) > 1e-9 * std::abs(m.Theta) * p.body.Lm / 2) continue;
      ++found;
      double best = 1;
      for (int j = 0; j < kCompared; ++j)
        best = std::min(best, std::abs(ms.state[1].omega[i] / ms.state[0].omega[j] - 1));
      EXPECT_LT(best, 1e-12) << "k " << k << " mode " << i;
    }
    EXPECT_GE(found, 5) << "k " << k;
  }
}

// T01 against the mass projection of the FE modes of S0 onto those of S1 (signs taken from the exact modes).
TEST(ModesFeProjection, MatchesFe) {
  for (const Params& p : {paper(), asymmetric()}) {
    const ModeSet ms = solve_modes(p);
    FeReference s0 = fe_reference(p, 0, kElements, kCompared), s1 = fe_reference(p, 1, kElements, kCompared);
    align(s0, ms, 0);
    align(s1, ms, 1);
    const Eigen::MatrixXd fe = fe_projection(s0, s1);
    ASSERT_EQ(ms.T01.rows(), kCompared);
    ASSERT_EQ(ms.T01.cols(), kCompared);
    EXPECT_LT((ms.T01 - fe).cwiseAbs().maxCoeff(), 1e-6) << "exact\n" << ms.T01 << "\nFE\n" << fe;
  }
}

// Mass-orthonormality of 60 exact modes per state, symmetric and asymmetric sets.
TEST(ModesFeOrthonormality, SixtyModes) {
  for (Params p : {paper(), asymmetric()}) {
    p.modes = 60;
    const ModeSet ms = solve_modes(p);
    for (int s = 0; s < 2; ++s) EXPECT_LT(ms.orthonormality_error(s), 1e-10) << "state " << s;
  }
}

} // namespace
} // namespace vs::test
