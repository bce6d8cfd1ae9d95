#include "model/beam_member.hpp"

#include <cmath>
#include <numbers>

namespace vs {

namespace {
// Below this beta*ell the exact end stiffness is replaced by K - omega^2 M (error O(lambda^8), < 1e-13 relative).
constexpr double kSmallLambda = 0.02;
// Largest count fixed_end_count returns: far above kMaxModes, and three of them still fit an int.
constexpr int kCountCap = 1 << 28;
} // namespace

BeamMember::BeamMember(const Beam& beam, double omega) : beam_(beam), omega_(omega) {
  beta_ = std::sqrt(std::sqrt(omega * omega * beam.rhoA() / beam.EI()));
  lambda_ = beta_ * beam.L;
}

Eigen::Matrix2d BeamMember::end_stiffness() const {
  const double EI = beam_.EI(), ell = beam_.L;
  Eigen::Matrix2d D;
  if (lambda_ < kSmallLambda) {
    const double k = EI / (ell * ell * ell), mu = omega_ * omega_ * beam_.rhoA() * ell / 420;
    D << 12 * k - 156 * mu, -6 * ell * k + 22 * ell * mu, -6 * ell * k + 22 * ell * mu,
        4 * ell * ell * k - 4 * ell * ell * mu;
    return D;
  }
  const double eps = std::exp(-lambda_), c = std::cos(lambda_), s = std::sin(lambda_);
  const double e2 = eps * eps;
  const double delta = 2 * eps - c * (1 + e2); // 2 eps (1 - cos cosh)
  const double b = beta_;
  const double kww = EI * b * b * b * (c * (1 - e2) + s * (1 + e2)) / delta;
  const double kwt = -EI * b * b * s * (1 - e2) / delta;
  const double ktt = EI * b * (s * (1 + e2) - c * (1 - e2)) / delta;
  D << kww, kwt, kwt, ktt;
  return D;
}

int BeamMember::fixed_end_count() const {
  if (lambda_ < kSmallLambda) return 0;
  const double turns = std::floor(lambda_ / std::numbers::pi);
  if (!(turns < kCountCap)) return kCountCap; // beyond int (and any mode asked for): the count saturates
  const double eps = std::exp(-lambda_);
  const double delta = 2 * eps - std::cos(lambda_) * (1 + eps * eps);
  const int i = static_cast<int>(turns);
  const int sign_delta = delta > 0 ? 1 : (delta < 0 ? -1 : 0);
  const int parity = (i % 2 == 0) ? 1 : -1;
  return i - (1 - parity * sign_delta) / 2;
}

BeamShape BeamMember::shape(double w, double theta) const {
  BeamShape sh;
  sh.beta = beta_;
  sh.ell = beam_.L;
  const double eps = std::exp(-lambda_), c = std::cos(lambda_), s = std::sin(lambda_);
  const double e2 = eps * eps;
  const double delta = 2 * eps - c * (1 + e2);
  const double t = theta / beta_;
  // W = A (cos - cosh) + B (sin - sinh), rewritten with exp(-beta s) and exp(-beta (ell - s)).
  const double A = ((2 * eps * c - 1 - e2) * w - (2 * eps * s - 1 + e2) * t) / (2 * delta);
  const double B = ((2 * eps * s + 1 - e2) * w + (2 * eps * c - 1 - e2) * t) / (2 * delta);
  sh.a[0] = A;
  sh.a[1] = B;
  sh.a[2] = -((eps * (c - s) - 1) * w + (1 - eps * (s + c)) * t) / (2 * delta);
  sh.a[3] = -((c + s - eps) * w + (c - s - eps) * t) / (2 * delta);
  return sh;
}

double BeamShape::value(double s) const {
  return derivative(s, 0);
}

double BeamShape::derivative(double s, int order) const {
  const double x = beta * s, c = std::cos(x), sn = std::sin(x);
  const double trig[4] = {a[0] * c + a[1] * sn, -a[0] * sn + a[1] * c, -a[0] * c - a[1] * sn, a[0] * sn - a[1] * c};
  const double sign = (order % 2 == 0) ? 1.0 : -1.0;
  return std::pow(beta, order) * (trig[order & 3] + sign * a[2] * std::exp(-x) + a[3] * std::exp(-beta * (ell - s)));
}

} // namespace vs
