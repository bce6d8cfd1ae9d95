#include "model/modes.hpp"

#include "model/beam_member.hpp"
#include "model/param_input.hpp"
#include "model/quadrature.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace vs {

namespace {

// Local end coordinates (w, dw/ds) of each beam in terms of the body's (y, theta).
Eigen::Matrix2d beam1_map(double half) {
  return (Eigen::Matrix2d() << 1, -half, 0, 1).finished();
}
Eigen::Matrix2d beam2_map(double half) {
  return (Eigen::Matrix2d() << 1, half, 0, -1).finished();
}

Eigen::Matrix2d contact_stiffness(const Params& p, int s) {
  if (s == 0) return Eigen::Matrix2d::Zero();
  const double d = p.contact_offset();
  return p.contact.k * (Eigen::Matrix2d() << 1, d, d, d * d).finished();
}

int negative_eigenvalues(const Eigen::Matrix2d& K) {
  const double det = K(0, 0) * K(1, 1) - K(0, 1) * K(1, 0);
  if (det < 0) return 1;
  return (K(0, 0) + K(1, 1) < 0) ? 2 : 0;
}

bool same_beam(const Beam& a, const Beam& b) {
  auto eq = [](double x, double y) { return std::abs(x - y) <= 1e-12 * std::max(std::abs(x), std::abs(y)); };
  return eq(a.E, b.E) && eq(a.rho, b.rho) && eq(a.b, b.b) && eq(a.h, b.h) && eq(a.L, b.L);
}

bool mirror_symmetric(const Params& p, int s) {
  return same_beam(p.beam1, p.beam2) &&
         (s == 0 || p.contact.k == 0 || std::abs(p.contact_offset()) <= 1e-12 * p.body.Lm);
}

// Finds the i-th (1-based) natural frequency of state s by bisection on the Wittrick-Williams count.
double isolate_root(const Params& p, int s, int i, double lo, double hi_guess) {
  double hi = std::max(hi_guess, 2 * lo);
  for (int it = 0; count_below(p, s, hi) < i; ++it) {
    if (it > 200) throw std::runtime_error("modal solver: cannot bracket mode " + std::to_string(i));
    lo = hi;
    hi *= 2;
  }
  for (;;) {
    const double mid = lo + 0.5 * (hi - lo);
    if (mid <= lo || mid >= hi) break;
    (count_below(p, s, mid) >= i ? hi : lo) = mid;
  }
  return 0.5 * (lo + hi);
}

// Body motion (Y, Theta) of the mode at a root: the null vector of the dynamic stiffness.
Eigen::Vector2d body_null_vector(const Params& p, int s, double omega, int i) {
  const double half = p.body.Lm / 2;
  const Eigen::Matrix2d scale = (Eigen::Matrix2d() << 1, 0, 0, 1 / half).finished();
  const Eigen::Matrix2d K = scale * dynamic_stiffness(p, s, omega) * scale; // on (y, half * theta)
  // Closed-form eigen-decomposition of the symmetric 2x2: big = eigenvalue of larger modulus, small = det / big.
  const double a = K(0, 0), b = K(0, 1), c = K(1, 1);
  const double mean = 0.5 * (a + c), rad = std::hypot(0.5 * (a - c), b);
  const double big = mean >= 0 ? mean + rad : mean - rad;
  const double small = (a * c - b * b) / big;
  if (!(std::abs(small) <= 1e-6 * std::abs(big)))
    throw std::runtime_error("modal solver: mode " + std::to_string(i) + " of state " + std::to_string(s) +
                             " is a repeated frequency or leaves the body at rest; not supported");
  const Eigen::Vector2d r0(b, small - a), r1(small - c, b);
  const Eigen::Vector2d v = (r0.norm() >= r1.norm() ? r0 : r1).normalized();
  return Eigen::Vector2d(v(0), v(1) / half);
}

ModeShape unnormalized_shape(const Params& p, double omega, const Eigen::Vector2d& body) {
  const double half = p.body.Lm / 2;
  const Eigen::Vector2d u1 = beam1_map(half) * body, u2 = beam2_map(half) * body;
  ModeShape m;
  m.w1 = BeamMember(p.beam1, omega).shape(u1(0), u1(1));
  m.w2 = BeamMember(p.beam2, omega).shape(u2(0), u2(1));
  m.Y = body(0);
  m.Theta = body(1);
  return m;
}

// Shape values at quadrature nodes: one column per mode.
Eigen::MatrixXd sample(const std::vector<ModeShape>& shapes, const QuadratureRule& q, bool beam2) {
  Eigen::MatrixXd S(q.x.size(), shapes.size());
  for (size_t j = 0; j < shapes.size(); ++j)
    for (size_t n = 0; n < q.x.size(); ++n) S(n, j) = (beam2 ? shapes[j].w2 : shapes[j].w1).value(q.x[n]);
  return S;
}

// Gram matrix <M phi_a, phi_b> between two lists of shapes, and the M-weighted integral of each shape of `a`.
struct Projection {
  Eigen::MatrixXd gram;
  Eigen::VectorXd gamma;
};

Projection project(const Params& p, const std::vector<ModeShape>& a, const std::vector<ModeShape>& b) {
  double b1 = 0, b2 = 0;
  for (const auto* list : {&a, &b})
    for (const ModeShape& m : *list) {
      b1 = std::max(b1, m.w1.beta);
      b2 = std::max(b2, m.w2.beta);
    }
  const QuadratureRule q1 = composite_gauss_legendre(p.beam1.L, panels_for(b1, p.beam1.L));
  const QuadratureRule q2 = composite_gauss_legendre(p.beam2.L, panels_for(b2, p.beam2.L));
  const Eigen::Map<const Eigen::VectorXd> w1(q1.w.data(), q1.w.size()), w2(q2.w.data(), q2.w.size());
  const Eigen::MatrixXd A1 = sample(a, q1, false), A2 = sample(a, q2, true);
  const Eigen::MatrixXd B1 = sample(b, q1, false), B2 = sample(b, q2, true);
  Eigen::VectorXd ya(a.size()), ta(a.size()), yb(b.size()), tb(b.size());
  for (size_t j = 0; j < a.size(); ++j) ya(j) = a[j].Y, ta(j) = a[j].Theta;
  for (size_t j = 0; j < b.size(); ++j) yb(j) = b[j].Y, tb(j) = b[j].Theta;
  Projection r;
  r.gram = p.beam1.rhoA() * A1.transpose() * w1.asDiagonal() * B1 +
           p.beam2.rhoA() * A2.transpose() * w2.asDiagonal() * B2 + p.body.m * ya * yb.transpose() +
           p.body.J * ta * tb.transpose();
  r.gamma = p.beam1.rhoA() * A1.transpose() * w1 + p.beam2.rhoA() * A2.transpose() * w2 + p.body.m * ya;
  return r;
}

void scale_shape(ModeShape& m, double f) {
  for (double& a : m.w1.a) a *= f;
  for (double& a : m.w2.a) a *= f;
  m.Y *= f;
  m.Theta *= f;
}

StateModes solve_state(const Params& p, int s) {
  StateModes st;
  const int n = p.modes;
  const double half = p.body.Lm / 2;
  const bool symmetric = mirror_symmetric(p, s);
  // First guess of the scale: the fundamental of beam 1 as a clamped-pinned-like segment.
  double guess = 22.4 / (p.beam1.L * p.beam1.L) * std::sqrt(p.beam1.EI() / p.beam1.rhoA());
  double lo = 0;
  for (int i = 1; i <= n; ++i) {
    const double w = isolate_root(p, s, i, lo, i == 1 ? guess : 1.5 * lo);
    if (i > 1 && !(w > lo))
      throw std::runtime_error("modal solver: repeated natural frequency at mode " + std::to_string(i));
    st.omega.push_back(w);
    lo = w;
  }
  for (int i = 0; i < n; ++i) {
    ModeShape m = unnormalized_shape(p, st.omega[i], body_null_vector(p, s, st.omega[i], i + 1));
    st.shape.push_back(m);
  }
  const Projection self = project(p, st.shape, st.shape);
  for (int i = 0; i < n; ++i) {
    ModeShape& m = st.shape[i];
    // Sign convention: the larger of Y and Theta*Lm/2 is positive.
    const double lead = std::abs(m.Y) >= std::abs(m.Theta * half) ? m.Y : m.Theta;
    scale_shape(m, (lead < 0 ? -1.0 : 1.0) / std::sqrt(self.gram(i, i)));
    st.gamma.push_back((lead < 0 ? -1.0 : 1.0) * self.gamma(i) / std::sqrt(self.gram(i, i)));
    st.psi.push_back(m.Y + p.contact_offset() * m.Theta);
    Symmetry sym = Symmetry::None;
    if (symmetric) sym = std::abs(m.Y) >= std::abs(m.Theta * half) ? Symmetry::Symmetric : Symmetry::Antisymmetric;
    st.symmetry.push_back(sym);
  }
  return st;
}

} // namespace

Eigen::Matrix2d dynamic_stiffness(const Params& p, int s, double omega) {
  const double half = p.body.Lm / 2;
  const Eigen::Matrix2d R1 = beam1_map(half), R2 = beam2_map(half);
  Eigen::Matrix2d K = R1.transpose() * BeamMember(p.beam1, omega).end_stiffness() * R1 +
                      R2.transpose() * BeamMember(p.beam2, omega).end_stiffness() * R2;
  K(0, 0) -= omega * omega * p.body.m;
  K(1, 1) -= omega * omega * p.body.J;
  return K + contact_stiffness(p, s);
}

int count_below(const Params& p, int s, double omega) {
  if (omega <= 0) return 0;
  return BeamMember(p.beam1, omega).fixed_end_count() + BeamMember(p.beam2, omega).fixed_end_count() +
         negative_eigenvalues(dynamic_stiffness(p, s, omega));
}

double static_centroid_stiffness(const Params& p) {
  const Eigen::Matrix2d K = dynamic_stiffness(p, 0, 0.0);
  return 1.0 / K.inverse()(0, 0);
}

double mass_product(const Params& p, const ModeShape& a, const ModeShape& b) {
  return project(p, {a}, {b}).gram(0, 0);
}

ModeSet solve_modes(const Params& p) {
  ModeSet ms;
  ms.params = p;
  try {
    ms.state[0] = solve_state(p, 0);
    ms.state[1] = solve_state(p, 1);
  } catch (const std::runtime_error& e) { // values each inside its range, but not together
    throw ParamError(std::string(e.what()) +
                     ": the keys that define the structure (beam1.*, beam2.*, body.*, contact.k, contact.a, "
                     "model.modes) are each inside their range but not together; change the extreme ones");
  }
  ms.T01 = project(p, ms.state[1].shape, ms.state[0].shape).gram;
  ms.omega1 = ms.state[0].omega.front();
  ms.k_b = static_centroid_stiffness(p);
  return ms;
}

double ModeSet::displacement(int s, int mode, double x) const {
  const ModeShape& m = state[s].shape[mode];
  const double L1 = params.beam1.L, Lm = params.body.Lm;
  if (x <= L1) return m.w1.value(x);
  if (x >= L1 + Lm) return m.w2.value(params.total_length() - x);
  return m.Y + (x - (L1 + Lm / 2)) * m.Theta;
}

ModalModel ModeSet::modal() const {
  ModalModel mm;
  mm.modes = params.modes;
  for (int s = 0; s < 2; ++s) {
    const StateModes& st = state[s];
    mm.state[s].omega = st.omega;
    mm.state[s].gamma = st.gamma;
    mm.state[s].psi = st.psi;
    for (const ModeShape& m : st.shape) {
      mm.state[s].Y.push_back(m.Y);
      mm.state[s].Theta.push_back(m.Theta);
    }
  }
  mm.T01 = T01;
  mm.k = params.contact.k;
  mm.c = params.contact.c;
  mm.omega1 = omega1;
  mm.k_b = k_b;
  mm.L = params.total_length();
  return mm;
}

double ModeSet::orthonormality_error(int s) const {
  const Eigen::MatrixXd G = project(params, state[s].shape, state[s].shape).gram;
  return (G - Eigen::MatrixXd::Identity(G.rows(), G.cols())).cwiseAbs().maxCoeff();
}

} // namespace vs
