// The ensemble kernel against independent references: Boost.Odeint integration, a closed-form single-mode orbit,
// and the positive homogeneity of the c = 0 system.
#include "kernels/kernel_api.hpp"
#include "model/modes.hpp"
#include "model/params.hpp"
#include "support/odeint_oracle.hpp"

#include "support/lane_fixtures.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <array>
#include <cmath>
#include <complex>
#include <limits>
#include <numbers>
#include <vector>

namespace vs::test {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr int kTransient = 60, kRecord = 20;

// The modal model of the paper set with n modes per state.
ModalModel paper_model(int n) {
  Params p = paper2007();
  p.modes = n;
  return solve_modes(p).modal();
}

// Runs the kernel in double precision on the lanes and checks every lane ran to the end.
LaneResults run_kernel(const ModalModel& m, const std::vector<LaneSpec>& lanes, int transient, int record,
                       Target target) {
  KernelConfig cfg;
  cfg.transient = transient;
  cfg.record = record;
  LaneResults out;
  run_lanes(m, lanes, cfg, Precision::Double, target, out);
  for (size_t l = 0; l < lanes.size(); ++l) EXPECT_EQ(out.status[l], kLaneOk) << "lane " << l;
  return out;
}

// Expects the same number of contacts, times and durations within time_tol, impulses within impulse_rel.
void expect_impacts_match(const std::vector<ImpactRecord>& got, const std::vector<ImpactRecord>& want, double time_tol,
                          double impulse_rel) {
  ASSERT_EQ(got.size(), want.size());
  for (size_t k = 0; k < got.size(); ++k) {
    SCOPED_TRACE(testing::Message() << "impact " << k << " at t* = " << want[k].time_star);
    EXPECT_NEAR(got[k].time_star, want[k].time_star, time_tol);
    EXPECT_NEAR(got[k].duration_star, want[k].duration_star, time_tol);
    EXPECT_NEAR(got[k].impulse_star, want[k].impulse_star, impulse_rel * std::abs(want[k].impulse_star));
  }
}

// The paper set's oracle lanes: omega* 1.36, 2.04, 2.30, each with c = 0, an open gap and a preload.
std::vector<LaneSpec> paper_lanes(const ModalModel& m) {
  std::vector<LaneSpec> lanes;
  for (double omega : {1.36, 2.04, 2.30}) {
    const double amp = free_gap_amplitude(m, omega, 9.81, 0.01);
    for (double c : {0.0, 0.3 * amp, -0.3 * amp}) lanes.push_back(LaneSpec{.omega_star = omega, .c = c});
  }
  return lanes;
}

// One mode's closed-form response from rest to f sin(Omega tau): eta'' + 2 zeta w eta' + w^2 eta = f sin(Omega tau).
struct ModeFromRest {
  double w, zeta, f, omega;

  // (eta, eta') at tau.
  std::array<double, 2> at(double tau) const {
    const std::complex<double> h = 1.0 / std::complex<double>(w * w - omega * omega, 2 * zeta * w * omega);
    const double s = std::sin(omega * tau), c = std::cos(omega * tau);
    const double a = -f * h.imag(), b = -f * h.real() * omega; // homogeneous part's initial value and rate
    const double alpha = zeta * w, wd = w * std::sqrt(1 - zeta * zeta), bb = (b + alpha * a) / wd;
    const double e = std::exp(-alpha * tau), cd = std::cos(wd * tau), sd = std::sin(wd * tau);
    return {f * (h.real() * s + h.imag() * c) + e * (a * cd + bb * sd),
            f * omega * (h.real() * c - h.imag() * s) + e * (b * cd - (alpha * bb + a * wd) * sd)};
  }
};

// The closed-form contacts of the linear S0 response with an identity switch (what the oracle must reproduce).
std::vector<ImpactRecord> linear_contacts(const ModalModel& m, const LaneSpec& lane, int transient, int record) {
  std::vector<ModeFromRest> modes;
  for (int i = 0; i < m.modes; ++i)
    modes.push_back({m.state[0].omega[i] / m.omega1, lane.xi0, m.state[0].gamma[i] * lane.accel / (m.omega1 * m.omega1),
                     lane.omega_star});
  const auto gap = [&](double tau) {
    double g = 0;
    for (int i = 0; i < m.modes; ++i) g += m.state[0].psi[i] * modes[i].at(tau)[0];
    return g;
  };
  // Int g over [a, b] from each mode's equation: w^2 Int eta = f Int sin - [eta'] - 2 zeta w [eta].
  const auto gap_integral = [&](double a, double b) {
    double q = 0;
    for (int i = 0; i < m.modes; ++i) {
      const ModeFromRest& md = modes[i];
      const auto xa = md.at(a), xb = md.at(b);
      const double int_sin = (std::cos(md.omega * a) - std::cos(md.omega * b)) / md.omega;
      q +=
          m.state[0].psi[i] * (md.f * int_sin - (xb[1] - xa[1]) - 2 * md.zeta * md.w * (xb[0] - xa[0])) / (md.w * md.w);
    }
    return q;
  };
  const double period = 2 * kPi / lane.omega_star;
  const double t_rec = transient * period, t_end = (transient + record) * period, h = period / 4000;
  std::vector<double> down, up; // crossings by direction
  for (double t = t_rec - period; t < t_end; t += h) {
    const double g0 = gap(t), g1 = gap(t + h);
    if ((g0 < 0) == (g1 < 0)) continue;
    double lo = t, hi = t + h;
    for (int it = 0; it < 60; ++it) {
      const double mid = 0.5 * (lo + hi);
      ((gap(mid) < 0) == (g1 < 0) ? hi : lo) = mid;
    }
    (g1 < 0 ? down : up).push_back(0.5 * (lo + hi));
  }
  std::vector<ImpactRecord> out;
  for (double tin : down) {
    if (tin < t_rec) continue;
    for (double tout : up) {
      if (tout <= tin) continue;
      if (tout < t_end)
        out.push_back({.time_star = tin,
                       .impulse_star = -m.k / (m.k_b * m.L) * gap_integral(tin, tout),
                       .duration_star = tout - tin});
      break;
    }
  }
  return out;
}

// One piece of the single-mode gap equation: g'' + 2 zeta w g' + w^2 g = F sin(Omega tau) + C.
struct GapPiece {
  double w, zeta, F, C, omega;

  // (g, g') at tau0 + s from (g0, v0) at tau0, in closed form.
  std::array<double, 2> advance(double tau0, double g0, double v0, double s) const {
    const std::complex<double> h = 1.0 / std::complex<double>(w * w - omega * omega, 2 * zeta * w * omega);
    const auto particular = [&](double t) -> std::array<double, 2> {
      const double sn = std::sin(omega * t), cs = std::cos(omega * t);
      return {F * (h.real() * sn + h.imag() * cs) + C / (w * w), F * omega * (h.real() * cs - h.imag() * sn)};
    };
    const auto p0 = particular(tau0), p1 = particular(tau0 + s);
    const double a = g0 - p0[0], b = v0 - p0[1];
    const double alpha = zeta * w, wd = w * std::sqrt(1 - zeta * zeta), bb = (b + alpha * a) / wd;
    const double e = std::exp(-alpha * s), cd = std::cos(wd * s), sd = std::sin(wd * s);
    return {p1[0] + e * (a * cd + bb * sd), p1[1] + e * (b * cd - (alpha * bb + a * wd) * sd)};
  }

  // Int g over [tau0, tau0 + s] given the end values, from the equation itself.
  double integral(double tau0, double s, std::array<double, 2> x0, std::array<double, 2> x1) const {
    const double int_sin = (std::cos(omega * tau0) - std::cos(omega * (tau0 + s))) / omega;
    return (F * int_sin + C * s - (x1[1] - x0[1]) - 2 * zeta * w * (x1[0] - x0[0])) / (w * w);
  }
};

// The single-mode P-1 orbit: contact from phase to phase + duration, entering at rate v_in (before the switch).
struct BilinearOrbit {
  double phase = 0, duration = 0, v_in = 0, v_out = 0, impulse_star = 0;
  bool admissible = false; ///< g < 0 throughout the contact and > 0 throughout the free flight
};

// Closed-form P-1 orbit of the N = 1 model: Newton on (phase, duration, entry rate) for the periodicity of the gap.
// The switch maps eta by T = T01 (a number), so g - c and g' jump by rho01 = psi1 T / psi0 at a contact and by
// rho10 = psi0 T / psi1 at a release, from g = 0.
BilinearOrbit bilinear_orbit(const ModalModel& m, const LaneSpec& lane) {
  const double w1sq = m.omega1 * m.omega1, w0 = m.state[0].omega[0] / m.omega1, w1 = m.state[1].omega[0] / m.omega1;
  const double p0 = m.state[0].psi[0], p1 = m.state[1].psi[0];
  const double rho01 = p1 * m.T01(0, 0) / p0, rho10 = p0 * m.T01(0, 0) / p1;
  const double g_in = lane.c * (1 - rho01), g_out = lane.c * (1 - rho10); // g just after a contact, a release
  const GapPiece free{w0, lane.xi0, p0 * m.state[0].gamma[0] * lane.accel / w1sq, w0 * w0 * lane.c, lane.omega_star};
  const GapPiece contact{w1, lane.xi1, p1 * m.state[1].gamma[0] * lane.accel / w1sq,
                         (w1 * w1 - m.k * p1 * p1 / w1sq) * lane.c, lane.omega_star};
  const double period = 2 * kPi / lane.omega_star;
  const double scale = lane.accel / w1sq; // gap length scale: entry rate and residuals are measured in it
  // Residual of u = (phase, duration, entry rate / scale): the contact closes, and the free flight returns to it.
  const auto residual = [&](const Eigen::Vector3d& u) -> Eigen::Vector3d {
    const auto out = contact.advance(u(0), g_in, rho01 * u(2) * scale, u(1));
    const auto back = free.advance(u(0) + u(1), g_out, rho10 * out[1], period - u(1));
    return Eigen::Vector3d(out[0] / scale, back[0] / scale, back[1] / scale - u(2));
  };
  const double half = kPi / (w1 * std::sqrt(1 - lane.xi1 * lane.xi1)); // a free half cycle of S1
  Eigen::Vector3d u(0, half, -1);
  double best = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 64; ++i)
    for (int j = 0; j <= 32; ++j) {
      const Eigen::Vector3d t(period * i / 64, half, -std::pow(10.0, j / 8.0));
      const double r = residual(t).norm();
      if (r < best) {
        best = r;
        u = t;
      }
    }
  for (int it = 0; it < 100; ++it) {
    Eigen::Matrix3d J;
    for (int k = 0; k < 3; ++k) {
      Eigen::Vector3d du = Eigen::Vector3d::Zero();
      du(k) = 1e-7 * (k == 2 ? std::abs(u(2)) : 1.0);
      J.col(k) = (residual(u + du) - residual(u - du)) / (2 * du(k));
    }
    const Eigen::Vector3d step = J.partialPivLu().solve(residual(u));
    u -= step;
    if (std::abs(step(0)) + std::abs(step(1)) < 1e-14 * period && std::abs(step(2)) < 1e-14 * std::abs(u(2))) break;
  }
  BilinearOrbit o;
  o.phase = std::fmod(std::fmod(u(0), period) + period, period);
  o.duration = u(1);
  o.v_in = u(2) * scale;
  const auto out = contact.advance(u(0), g_in, rho01 * o.v_in, u(1));
  o.v_out = out[1];
  o.impulse_star = -m.k / (m.k_b * m.L) * contact.integral(u(0), u(1), {g_in, rho01 * o.v_in}, out);
  o.admissible = residual(u).norm() < 1e-12 && o.v_in < 0 && o.v_out > 0 && o.duration > 0 && o.duration < period;
  for (int k = 1; k < 1000 && o.admissible; ++k) { // past the jumps' residuals, g keeps the sign of its state
    const double s = k / 1000.0;
    o.admissible = contact.advance(u(0), g_in, rho01 * o.v_in, s * u(1))[0] < 0 &&
                   free.advance(u(0) + u(1), g_out, rho10 * o.v_out, s * (period - u(1)))[0] > 0;
  }
  return o;
}

TEST(KernelOracle, OdeintMatchesLinearClosedForm) {
  // With S1 = S0 and an identity switch the switched model is the linear S0 response; its contacts are in closed form.
  ModalModel m = paper_model(8);
  m.state[1] = m.state[0];
  m.T01 = Eigen::MatrixXd::Identity(m.modes, m.modes);
  for (double omega : {1.36, 2.04}) {
    SCOPED_TRACE(testing::Message() << "omega* = " << omega);
    const LaneSpec lane{.omega_star = omega};
    const auto want = linear_contacts(m, lane, kTransient, kRecord);
    ASSERT_GE(want.size(), static_cast<size_t>(kRecord - 1));
    expect_impacts_match(odeint_impacts(m, lane, kTransient, kRecord, 1e-12), want, 1e-9, 1e-9);
  }
}

TEST(KernelOracle, OdeintConvergedAtTol12) {
  // The oracle's own error at tol 1e-12 (against 1e-13) is far inside the kernel comparison's tolerances.
  const ModalModel m = paper_model(8);
  for (const LaneSpec& lane : paper_lanes(m)) {
    SCOPED_TRACE(testing::Message() << "omega* = " << lane.omega_star << ", c = " << lane.c);
    expect_impacts_match(odeint_impacts(m, lane, kTransient, kRecord, 1e-12),
                         odeint_impacts(m, lane, kTransient, kRecord, 1e-13), 1e-9, 1e-9);
  }
}

TEST(KernelOracle, PaperSetMatchesOdeint) {
  const ModalModel m = paper_model(8);
  const std::vector<LaneSpec> lanes = paper_lanes(m);
  std::vector<std::vector<ImpactRecord>> want;
  for (const LaneSpec& lane : lanes) want.push_back(odeint_impacts(m, lane, kTransient, kRecord, 1e-12));
  for (Target target : {Target::Scalar, Target::Best}) {
    const LaneResults got = run_kernel(m, lanes, kTransient, kRecord, target);
    for (size_t l = 0; l < lanes.size(); ++l) {
      SCOPED_TRACE(testing::Message() << target_name(target) << ": omega* = " << lanes[l].omega_star
                                      << ", c = " << lanes[l].c);
      EXPECT_GE(want[l].size(), 10u);
      expect_impacts_match(lane_impacts(got, l), want[l], 1e-8, 1e-7);
    }
  }
}

TEST(KernelOracle, SingleModeMatchesClosedFormOrbit) {
  // N = 1: the gap is a bilinear oscillator; its P-1 orbit near the bilinear frequency is found algebraically.
  const ModalModel m = paper_model(1);
  const double w1 = m.state[1].omega[0] / m.omega1, bilinear = 2 * w1 / (1 + w1);
  const double amp = free_gap_amplitude(m, bilinear, 9.81, 0.01);
  const std::vector<LaneSpec> lanes = {LaneSpec{.omega_star = bilinear}, LaneSpec{.omega_star = 0.95 * bilinear},
                                       LaneSpec{.omega_star = bilinear, .c = 0.3 * amp},
                                       LaneSpec{.omega_star = bilinear, .c = -0.3 * amp}};
  const LaneResults got = run_kernel(m, lanes, 500, 10, Target::Best);
  for (size_t l = 0; l < lanes.size(); ++l) {
    SCOPED_TRACE(testing::Message() << "omega* = " << lanes[l].omega_star << ", c = " << lanes[l].c);
    const BilinearOrbit orbit = bilinear_orbit(m, lanes[l]);
    ASSERT_TRUE(orbit.admissible);
    const double period = 2 * kPi / lanes[l].omega_star;
    const std::vector<ImpactRecord> impacts = lane_impacts(got, l);
    ASSERT_GE(impacts.size(), 9u);
    for (const ImpactRecord& r : impacts) {
      const double phase = r.time_star - period * std::round((r.time_star - orbit.phase) / period);
      EXPECT_NEAR(phase, orbit.phase, 1e-9);
      EXPECT_NEAR(r.duration_star, orbit.duration, 1e-9);
      EXPECT_NEAR(r.impulse_star, orbit.impulse_star, 1e-9 * orbit.impulse_star);
    }
  }
}

TEST(KernelOracle, ImpulseHomogeneousInAmplitude) {
  // c = 0: doubling the excitation doubles every impulse and leaves every contact time unchanged.
  const ModalModel m = paper_model(8);
  std::vector<LaneSpec> lanes;
  for (double omega : {1.36, 2.04, 2.30})
    for (double accel : {9.81, 19.62}) lanes.push_back(LaneSpec{.omega_star = omega, .accel = accel});
  const LaneResults got = run_kernel(m, lanes, kTransient, kRecord, Target::Best);
  for (size_t l = 0; l < lanes.size(); l += 2) {
    SCOPED_TRACE(testing::Message() << "omega* = " << lanes[l].omega_star);
    const double period = 2 * kPi / lanes[l].omega_star;
    const auto base = lane_impacts(got, l), doubled = lane_impacts(got, l + 1);
    ASSERT_EQ(base.size(), doubled.size());
    ASSERT_GE(base.size(), 10u);
    for (size_t k = 0; k < base.size(); ++k) {
      EXPECT_NEAR(doubled[k].time_star, base[k].time_star, 1e-12 * period);
      EXPECT_NEAR(doubled[k].duration_star, base[k].duration_star, 1e-12 * period);
      EXPECT_NEAR(doubled[k].impulse_star, 2 * base[k].impulse_star, 2e-12 * base[k].impulse_star);
    }
  }
}

} // namespace
} // namespace vs::test
