// Naive clamped-beam shapes and the mass Gram matrix of a mode set evaluated with them and with the stable ones.
#include "support/naive_shapes.hpp"

#include "model/quadrature.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>

namespace vs::test {

NaiveBeamShape::NaiveBeamShape(const Beam& beam, double omega, double w_end, double slope_end) {
  beta = std::sqrt(std::sqrt(omega * omega * beam.rhoA() / beam.EI()));
  const double x = beta * beam.L;
  const double C = std::cosh(x) - std::cos(x), S = std::sinh(x) - std::sin(x); // W's two functions at ell
  const double dC = beta * (std::sinh(x) + std::sin(x)), dS = beta * (std::cosh(x) - std::cos(x)); // and W'
  const double det = C * dS - S * dC;
  A = (w_end * dS - S * slope_end) / det;
  B = (C * slope_end - dC * w_end) / det;
}

double NaiveBeamShape::value(double s) const {
  const double x = beta * s;
  return A * (std::cosh(x) - std::cos(x)) + B * (std::sinh(x) - std::sin(x));
}

namespace {

// Gram matrix of n modes whose beam-i shape at local s is shape(i, mode, s); body terms from (Y, Theta).
Eigen::MatrixXd gram(const ModeSet& ms, int s, int n, const std::function<double(int, int, double)>& shape) {
  const Params& p = ms.params;
  const StateModes& st = ms.state[s];
  Eigen::MatrixXd G = Eigen::MatrixXd::Zero(n, n);
  for (int beam = 0; beam < 2; ++beam) {
    const Beam& b = beam == 0 ? p.beam1 : p.beam2;
    double beta = 0;
    for (int m = 0; m < n; ++m) beta = std::max(beta, (beam == 0 ? st.shape[m].w1 : st.shape[m].w2).beta);
    const QuadratureRule q = composite_gauss_legendre(b.L, panels_for(beta, b.L));
    Eigen::MatrixXd V(q.x.size(), n);
    for (int m = 0; m < n; ++m)
      for (size_t k = 0; k < q.x.size(); ++k) V(k, m) = shape(beam, m, q.x[k]);
    const Eigen::Map<const Eigen::VectorXd> w(q.w.data(), q.w.size());
    G += b.rhoA() * V.transpose() * w.asDiagonal() * V;
  }
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      G(i, j) += p.body.m * st.shape[i].Y * st.shape[j].Y + p.body.J * st.shape[i].Theta * st.shape[j].Theta;
  return G;
}

} // namespace

Eigen::MatrixXd naive_gram(const ModeSet& ms, int s, int n) {
  const Params& p = ms.params;
  const StateModes& st = ms.state[s];
  const double half = p.body.Lm / 2;
  std::vector<NaiveBeamShape> w1, w2;
  for (int m = 0; m < n; ++m) {
    const double Y = st.shape[m].Y, Th = st.shape[m].Theta;
    // MODEL.md compatibility: w1(L1) = Y - Lm/2 Theta, w1' = Theta; beam 2 in s = L - x: Y + Lm/2 Theta, -Theta.
    w1.emplace_back(p.beam1, st.omega[m], Y - half * Th, Th);
    w2.emplace_back(p.beam2, st.omega[m], Y + half * Th, -Th);
  }
  return gram(ms, s, n, [&](int beam, int m, double x) { return (beam == 0 ? w1 : w2)[m].value(x); });
}

Eigen::MatrixXd stable_gram(const ModeSet& ms, int s, int n) {
  const StateModes& st = ms.state[s];
  return gram(ms, s, n,
              [&](int beam, int m, double x) { return (beam == 0 ? st.shape[m].w1 : st.shape[m].w2).value(x); });
}

double orthonormality_error(const Eigen::MatrixXd& gram, int n) {
  const Eigen::MatrixXd d = gram.topLeftCorner(n, n) - Eigen::MatrixXd::Identity(n, n);
  return d.allFinite() ? d.cwiseAbs().maxCoeff() : std::numeric_limits<double>::infinity();
}

} // namespace vs::test
