// Hermite-cubic FE model: assembly on all DOFs, reduction to independent DOFs, inverse-form eigen solve.
#include "support/fe_model.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace vs::test {
namespace {

using Triplets = std::vector<Eigen::Triplet<double>>;

// Full DOF layout: beam 1 nodes 0..n at x = i L1 / n, beam 2 nodes 0..n from x = L1 + Lm to L, then y, theta.
struct Layout {
  int n = 0;
  int beam_offset(int beam) const { return beam == 1 ? 0 : 2 * (n + 1); }
  int y() const { return 4 * (n + 1); }
  int theta() const { return y() + 1; }
  int size() const { return y() + 2; }
};

// Adds the consistent mass and EB stiffness of every element of one beam, in global-x slopes.
void add_beam(const Beam& beam, int offset, int n, Triplets& K, Triplets& M) {
  const double l = beam.L / n;
  const double ke[4][4] = {{12, 6 * l, -12, 6 * l},
                           {6 * l, 4 * l * l, -6 * l, 2 * l * l},
                           {-12, -6 * l, 12, -6 * l},
                           {6 * l, 2 * l * l, -6 * l, 4 * l * l}};
  const double me[4][4] = {{156, 22 * l, 54, -13 * l},
                           {22 * l, 4 * l * l, 13 * l, -3 * l * l},
                           {54, 13 * l, 156, -22 * l},
                           {-13 * l, -3 * l * l, -22 * l, 4 * l * l}};
  const double kc = beam.EI() / (l * l * l), mc = beam.rhoA() * l / 420;
  for (int e = 0; e < n; ++e)
    for (int a = 0; a < 4; ++a)
      for (int b = 0; b < 4; ++b) {
        K.emplace_back(offset + 2 * e + a, offset + 2 * e + b, kc * ke[a][b]);
        M.emplace_back(offset + 2 * e + a, offset + 2 * e + b, mc * me[a][b]);
      }
}

// Transformation from independent DOFs (interior beam nodes, then the body's free DOFs) to all DOFs.
Eigen::SparseMatrix<double> transformation(const Params& p, const Layout& f, int state) {
  const int n = f.n, interior = 2 * (n - 1);
  const int body = 2 * interior; // first independent body DOF
  const double h = p.body.Lm / 2, d = p.contact_offset();
  Triplets t;
  for (int beam = 1; beam <= 2; ++beam)
    for (int i = 0; i < interior; ++i) t.emplace_back(f.beam_offset(beam) + 2 + i, (beam - 1) * interior + i, 1.0);
  // Body DOFs from the independent ones: (y, theta), or theta alone with y = -d theta when pinned.
  const bool pinned = state == kFePinned;
  const int th = pinned ? body : body + 1;
  auto add_y = [&](int row) { t.emplace_back(row, pinned ? th : body, pinned ? -d : 1.0); };
  add_y(f.y());
  t.emplace_back(f.theta(), th, 1);
  const int end1 = f.beam_offset(1) + 2 * n, end2 = f.beam_offset(2);
  add_y(end1);
  t.emplace_back(end1, th, -h);
  t.emplace_back(end1 + 1, th, 1);
  add_y(end2);
  t.emplace_back(end2, th, h);
  t.emplace_back(end2 + 1, th, 1);
  Eigen::SparseMatrix<double> T(f.size(), th + 1);
  T.setFromTriplets(t.begin(), t.end());
  return T;
}

// Stiffness and mass on all DOFs of one state (the spring only in state 1).
void assemble(const Params& p, const Layout& f, int state, Eigen::SparseMatrix<double>& K,
              Eigen::SparseMatrix<double>& M) {
  Triplets k, m;
  add_beam(p.beam1, f.beam_offset(1), f.n, k, m);
  add_beam(p.beam2, f.beam_offset(2), f.n, k, m);
  m.emplace_back(f.y(), f.y(), p.body.m);
  m.emplace_back(f.theta(), f.theta(), p.body.J);
  if (state == 1) {
    const double d = p.contact_offset(), ks = p.contact.k;
    k.emplace_back(f.y(), f.y(), ks);
    k.emplace_back(f.y(), f.theta(), ks * d);
    k.emplace_back(f.theta(), f.y(), ks * d);
    k.emplace_back(f.theta(), f.theta(), ks * d * d);
  }
  K.resize(f.size(), f.size());
  M.resize(f.size(), f.size());
  K.setFromTriplets(k.begin(), k.end());
  M.setFromTriplets(m.begin(), m.end());
}

// Cubic Hermite interpolation of a beam's nodal (w, w') at global x, the beam starting at x0.
double hermite(const Eigen::VectorXd& u, int offset, int n, double x0, double length, double x) {
  const double l = length / n;
  const int e = std::clamp(static_cast<int>((x - x0) / l), 0, n - 1);
  const double s = (x - x0) / l - e, s2 = s * s, s3 = s2 * s;
  const int i = offset + 2 * e;
  return (1 - 3 * s2 + 2 * s3) * u(i) + l * (s - 2 * s2 + s3) * u(i + 1) + (3 * s2 - 2 * s3) * u(i + 2) +
         l * (s3 - s2) * u(i + 3);
}

// Int EI w''^2 over one beam, element by element from the linear curvature (no large-entry cancellation).
double bending_energy(const Beam& beam, const Eigen::VectorXd& u, int offset, int n) {
  const double l = beam.L / n;
  double sum = 0;
  for (int e = 0; e < n; ++e) {
    const int i = offset + 2 * e;
    const double dw = u(i + 2) - u(i), t1 = l * u(i + 1), t2 = l * u(i + 3);
    const double c0 = 6 * dw - 4 * t1 - 2 * t2, c1 = -6 * dw + 2 * t1 + 4 * t2; // l^2 w'' at both ends
    sum += (c0 * c0 + c0 * c1 + c1 * c1) / 3;
  }
  return beam.EI() * sum / (l * l * l);
}

// Rayleigh quotient omega^2 of a full DOF vector with the stiffness evaluated as strain energy: the
// assembled K loses ~eps cond(K) (1e-8 at 200 elements) on the lowest eigenvalues, the energy does not.
double rayleigh(const Params& p, const Layout& f, int state, const Eigen::SparseMatrix<double>& M,
                const Eigen::VectorXd& u) {
  double energy = bending_energy(p.beam1, u, f.beam_offset(1), f.n) + bending_energy(p.beam2, u, f.beam_offset(2), f.n);
  if (state == 1) {
    const double yc = u(f.y()) + p.contact_offset() * u(f.theta());
    energy += p.contact.k * yc * yc;
  }
  return energy / u.dot(M * u);
}

// Zero-size limit of a quantity with an h^4 leading error from its values at h (coarse) and h/2 (fine).
double richardson(double fine, double coarse) {
  return (16 * fine - coarse) / 15;
}

} // namespace

double FeModes::displacement(int mode, double x) const {
  const Layout f{n_el};
  const auto u = full.col(mode);
  const double L1 = params.beam1.L, Lm = params.body.Lm;
  if (x <= L1) return hermite(u, f.beam_offset(1), n_el, 0, L1, x);
  if (x < L1 + Lm) return u(f.y()) + (x - L1 - Lm / 2) * u(f.theta());
  return hermite(u, f.beam_offset(2), n_el, L1 + Lm, params.beam2.L, x);
}

double FeModes::Y(int mode) const {
  return full(Layout{n_el}.y(), mode);
}

double FeModes::Theta(int mode) const {
  return full(Layout{n_el}.theta(), mode);
}

double FeModes::gamma(int mode) const {
  const Layout f{n_el};
  Eigen::VectorXd r = Eigen::VectorXd::Zero(f.size());
  for (int i = 0; i < f.y(); i += 2) r(i) = 1;
  r(f.y()) = 1;
  return r.dot(M_full * full.col(mode));
}

double FeModes::psi(int mode) const {
  return Y(mode) + params.contact_offset() * Theta(mode);
}

double FeModes::product(int mode, const FeModes& other, int j) const {
  return full.col(mode).dot(M_full * other.full.col(j));
}

void FeModes::flip(int mode) {
  dofs.col(mode) *= -1;
  full.col(mode) *= -1;
}

FeModes solve_fe(const Params& p, int state, int n_el, int count) {
  const Layout f{n_el};
  Eigen::SparseMatrix<double> K, M;
  assemble(p, f, state, K, M);
  const Eigen::SparseMatrix<double> T = transformation(p, f, state);
  const Eigen::MatrixXd Kr = Eigen::MatrixXd(T.transpose() * K * T);
  const Eigen::MatrixXd Mr = Eigen::MatrixXd(T.transpose() * M * T);
  if (count > Kr.rows()) throw std::invalid_argument("solve_fe: more modes requested than DOFs");
  // Inverse form M v = mu K v: the lowest frequencies are the largest mu, accurate relative to mu_max.
  const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> eig(Mr, Kr);
  if (eig.info() != Eigen::Success) throw std::runtime_error("solve_fe: eigen solver failed");
  FeModes out;
  out.params = p;
  out.n_el = n_el;
  out.omega.resize(count);
  out.dofs.resize(Kr.rows(), count);
  const int last = static_cast<int>(Kr.rows()) - 1;
  for (int i = 0; i < count; ++i) {
    const Eigen::VectorXd v = eig.eigenvectors().col(last - i);
    out.dofs.col(i) = v / std::sqrt(v.dot(Mr * v));
  }
  out.full = T * out.dofs;
  out.M_full = M;
  for (int i = 0; i < count; ++i) out.omega(i) = std::sqrt(rayleigh(p, f, state, M, out.full.col(i)));
  // Sign convention of the exact modes: the larger of |Y|, |Theta Lm / 2| is positive.
  for (int i = 0; i < count; ++i) {
    const double y = out.Y(i), t = out.Theta(i) * p.body.Lm / 2;
    if ((std::abs(y) >= std::abs(t) ? y : t) < 0) out.flip(i);
  }
  return out;
}

double fe_static_centroid_stiffness(const Params& p, int n_el) {
  const Layout f{n_el};
  Eigen::SparseMatrix<double> K, M;
  assemble(p, f, 0, K, M);
  const Eigen::SparseMatrix<double> T = transformation(p, f, 0);
  const Eigen::MatrixXd Kr = Eigen::MatrixXd(T.transpose() * K * T);
  const Eigen::Index y = Kr.rows() - 2;
  return 1 / Kr.llt().solve(Eigen::VectorXd::Unit(Kr.rows(), y))(y);
}

void FeReference::flip(int mode) {
  coarse.flip(mode);
  fine.flip(mode);
  shape.col(mode) *= -1;
  Y(mode) *= -1;
  Theta(mode) *= -1;
  gamma(mode) *= -1;
  psi(mode) *= -1;
}

FeReference fe_reference(const Params& p, int state, int n_el, int count) {
  FeReference r;
  r.coarse = solve_fe(p, state, n_el, count);
  r.fine = solve_fe(p, state, 2 * n_el, count);
  const double L1 = p.beam1.L, Lm = p.body.Lm, L2 = p.beam2.L;
  constexpr int body_points = 8;
  r.x.resize(2 * (n_el + 1) + body_points);
  for (int i = 0; i <= n_el; ++i) {
    r.x(i) = L1 * i / n_el;
    r.x(n_el + 1 + i) = L1 + Lm + L2 * i / n_el;
  }
  for (int i = 0; i < body_points; ++i) r.x(2 * (n_el + 1) + i) = L1 + Lm * (i + 0.5) / body_points;
  r.omega.resize(count);
  r.shape.resize(r.x.size(), count);
  r.Y.resize(count);
  r.Theta.resize(count);
  r.gamma.resize(count);
  r.psi.resize(count);
  for (int m = 0; m < count; ++m) {
    Eigen::VectorXd c(r.x.size()), f(r.x.size());
    for (Eigen::Index i = 0; i < r.x.size(); ++i) {
      c(i) = r.coarse.displacement(m, r.x(i));
      f(i) = r.fine.displacement(m, r.x(i));
    }
    if (c.dot(f) < 0) {
      r.fine.flip(m);
      f = -f;
    }
    r.omega(m) = std::sqrt(richardson(std::pow(r.fine.omega(m), 2), std::pow(r.coarse.omega(m), 2)));
    r.shape.col(m) = (16 * f - c) / 15;
    r.Y(m) = richardson(r.fine.Y(m), r.coarse.Y(m));
    r.Theta(m) = richardson(r.fine.Theta(m), r.coarse.Theta(m));
    r.gamma(m) = richardson(r.fine.gamma(m), r.coarse.gamma(m));
    r.psi(m) = richardson(r.fine.psi(m), r.coarse.psi(m));
  }
  return r;
}

Eigen::MatrixXd fe_projection(const FeReference& s0, const FeReference& s1) {
  const Eigen::Index n = s1.omega.size(), m = s0.omega.size();
  Eigen::MatrixXd t(n, m);
  for (Eigen::Index p = 0; p < n; ++p)
    for (Eigen::Index q = 0; q < m; ++q)
      t(p, q) = richardson(s1.fine.product(p, s0.fine, q), s1.coarse.product(p, s0.coarse, q));
  return t;
}

} // namespace vs::test
