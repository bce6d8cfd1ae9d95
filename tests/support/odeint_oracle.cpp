// Step-end-sign-check integration of the switched modal model with Boost.Odeint's dense-output Dormand-Prince.
#include "support/odeint_oracle.hpp"

#include <boost/numeric/odeint.hpp>

#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>

namespace vs::test {
namespace {

namespace odeint = boost::numeric::odeint;
using State = std::vector<double>;

// One contact state's modal equations in the scaled coordinates z = eta / sigma (d/dtau), with q' = g / sigma.
struct StateRhs {
  int n = 0;
  std::vector<double> w2, damp, force, offset, psi;
  double omega = 0, c_scaled = 0;

  // Writes the derivative of x = (z, z', q) at tau.
  void operator()(const State& x, State& dxdt, double tau) const {
    const double s = std::sin(omega * tau);
    for (int i = 0; i < n; ++i) {
      dxdt[i] = x[n + i];
      dxdt[n + i] = force[i] * s - offset[i] - damp[i] * x[n + i] - w2[i] * x[i];
    }
    dxdt[2 * n] = gap(x);
  }

  // g / sigma of the state x.
  double gap(const State& x) const {
    double g = c_scaled;
    for (int i = 0; i < n; ++i) g += psi[i] * x[i];
    return g;
  }

  // g' / sigma of the state x.
  double gap_rate(const State& x) const {
    double v = 0;
    for (int i = 0; i < n; ++i) v += psi[i] * x[n + i];
    return v;
  }

  // g'' / sigma of the state x at tau.
  double gap_accel(const State& x, double tau) const {
    State d(x.size());
    (*this)(x, d, tau);
    double a = 0;
    for (int i = 0; i < n; ++i) a += psi[i] * d[n + i];
    return a;
  }

  // Whether g at x lies on the side that ends contact state j (S0: g < 0, S1: g > 0).
  bool left(int j, const State& x) const { return j == 0 ? gap(x) < 0 : gap(x) > 0; }
};

// The equations of state j of the lane with eta scaled by sigma.
StateRhs make_rhs(const ModalModel& m, const LaneSpec& lane, int j, double sigma) {
  const StateModal& st = m.state[j];
  const double xi = j == 0 ? lane.xi0 : lane.xi1;
  const double w1sq = m.omega1 * m.omega1;
  StateRhs r;
  r.n = m.modes;
  r.omega = lane.omega_star;
  r.c_scaled = lane.c / sigma;
  r.psi = st.psi;
  for (int i = 0; i < m.modes; ++i) {
    const double w = st.omega[i] / m.omega1;
    r.w2.push_back(w * w);
    r.damp.push_back(2 * xi * w);
    r.force.push_back(st.gamma[i] * lane.accel / w1sq / sigma);
    r.offset.push_back(j == 1 ? m.k * lane.c * st.psi[i] / w1sq / sigma : 0.0);
  }
  return r;
}

// Maps x from state `from` into the other state: projection by T01 or T01^T, then (GapConsistent) the correction.
State switch_state(const ModalModel& m, const StateRhs& old_rhs, const StateRhs& new_rhs, int from, const State& x,
                   SwitchMap map) {
  const int n = m.modes;
  Eigen::Map<const Eigen::VectorXd> z(x.data(), n), v(x.data() + n, n);
  Eigen::VectorXd zn = from == 0 ? Eigen::VectorXd(m.T01 * z) : Eigen::VectorXd(m.T01.transpose() * z);
  Eigen::VectorXd vn = from == 0 ? Eigen::VectorXd(m.T01 * v) : Eigen::VectorXd(m.T01.transpose() * v);
  Eigen::Map<const Eigen::VectorXd> psi(new_rhs.psi.data(), n);
  if (map == SwitchMap::GapConsistent) {
    const double pp = psi.squaredNorm();
    zn -= ((psi.dot(zn) + new_rhs.c_scaled) / pp) * psi;
    vn -= ((psi.dot(vn) - old_rhs.gap_rate(x)) / pp) * psi;
  }
  State out(2 * n + 1, 0.0);
  std::copy(zn.data(), zn.data() + n, out.begin());
  std::copy(vn.data(), vn.data() + n, out.begin() + n);
  return out;
}

} // namespace

std::vector<ImpactRecord> odeint_impacts(const ModalModel& model, const LaneSpec& lane, int transient, int record,
                                         double tol, OdeintWork* work, SwitchMap switch_map) {
  const int n = model.modes;
  double psi_max = 0;
  for (double p : model.state[0].psi) psi_max = std::max(psi_max, std::abs(p));
  const double length = lane.accel / (model.omega1 * model.omega1) + std::abs(lane.c);
  const double sigma = length > 0 && psi_max > 0 ? length / psi_max : 1.0;
  const StateRhs rhs[2] = {make_rhs(model, lane, 0, sigma), make_rhs(model, lane, 1, sigma)};

  const double period = 2 * std::numbers::pi / lane.omega_star;
  const double t_rec = transient * period, t_end = (transient + record) * period;
  const double impulse_scale = -model.k / (model.k_b * model.L) * sigma;

  int s = lane.c >= 0 ? 0 : 1;
  bool armed = true; // g on the side of state s: a sign change ends the state
  double tau_in = 0;
  // Whether g at x moves on beyond zero for state j (S0: g' <= 0, S1: g' >= 0).
  const auto further = [&rhs](int j, const State& x) {
    const double v = rhs[j].gap_rate(x);
    return j == 0 ? v <= 0 : v >= 0;
  };
  // Whether g, beyond zero for state j at x (time tau) just after a switch, moves on beyond: g' that way and either
  // g'' too or a rise before g turns back (g'^2 / 2|g''|) above 1e-12 of the scaled state (O(1)).
  const auto moves_on = [&rhs](int j, const State& x, double tau) {
    const double sign = j == 0 ? -1 : 1, v = sign * rhs[j].gap_rate(x), a = sign * rhs[j].gap_accel(x, tau);
    return v >= 0 && (a >= 0 || v * v > 2 * -a * 1e-12);
  };
  auto stepper = odeint::make_dense_output(tol, tol, odeint::runge_kutta_dopri5<State>());
  stepper.initialize(State(2 * n + 1, 0.0), 0.0, period / 64);
  std::vector<ImpactRecord> out;
  State xm(2 * n + 1);
  OdeintWork done;
  while (stepper.current_time() < t_end) {
    const StateRhs& r = rhs[s];
    const auto [t0, t1] = stepper.do_step([&r, &done](const State& x, State& d, double t) {
      ++done.rhs_evals;
      r(x, d, t);
    });
    ++done.steps;
    // The event in this step: g leaving the side of state s or, while g is still beyond zero after the last switch,
    // the turning point where it moves on beyond (located by bisection of the condition).
    const State& x1 = stepper.current_state();
    std::function<bool(const State&)> ended;
    if (armed) {
      if (!r.left(s, x1)) continue;
      ended = [&](const State& x) { return r.left(s, x); };
    } else {
      if (!r.left(s, x1)) { // back on its side
        armed = true;
        continue;
      }
      if (!further(s, x1)) continue;
      ended = [&](const State& x) { return further(s, x); };
    }
    double lo = t0, hi = t1;
    while (hi - lo > 1e-14 * period) {
      const double mid = 0.5 * (lo + hi);
      if (mid <= lo || mid >= hi) break;
      stepper.calc_state(mid, xm);
      (ended(xm) ? hi : lo) = mid;
    }
    const double te = 0.5 * (lo + hi);
    if (te >= t_end) break;
    stepper.calc_state(te, xm);
    State next = xm;
    // Switches at te until the state holds: one switched into with g beyond zero and moving on beyond did not.
    for (int again = 0; again < 64; ++again) {
      if (s == 1 && tau_in >= t_rec && te > tau_in)
        out.push_back(ImpactRecord{
            .time_star = tau_in, .impulse_star = impulse_scale * next[2 * n], .duration_star = te - tau_in});
      next = switch_state(model, rhs[s], rhs[1 - s], s, next, switch_map);
      s = 1 - s;
      if (s == 1) tau_in = te;
      if (!(rhs[s].left(s, next) && moves_on(s, next, te))) break;
    }
    armed = !rhs[s].left(s, next);
    stepper.initialize(next, te, stepper.current_time_step());
  }
  if (work) {
    work->steps += done.steps;
    work->rhs_evals += done.rhs_evals;
  }
  return out;
}

} // namespace vs::test
