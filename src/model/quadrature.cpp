#include "model/quadrature.hpp"

#include <array>
#include <cmath>
#include <numbers>

namespace vs {

namespace {
constexpr int kPoints = 20;

struct GaussLegendre20 {
  std::array<double, kPoints> x{}, w{};
  GaussLegendre20() {
    // Newton iteration on P_n from the Chebyshev guess; converges to machine precision in a few steps.
    for (int i = 0; i < kPoints; ++i) {
      double z = std::cos(std::numbers::pi * (i + 0.75) / (kPoints + 0.5)), dp = 0;
      for (int it = 0; it < 100; ++it) {
        double p0 = 1, p1 = z;
        for (int n = 2; n <= kPoints; ++n) {
          const double p2 = ((2 * n - 1) * z * p1 - (n - 1) * p0) / n;
          p0 = p1;
          p1 = p2;
        }
        dp = kPoints * (z * p1 - p0) / (z * z - 1);
        const double dz = p1 / dp;
        z -= dz;
        if (std::abs(dz) < 1e-17) break;
      }
      x[i] = z;
      w[i] = 2 / ((1 - z * z) * dp * dp);
    }
  }
};
} // namespace

QuadratureRule composite_gauss_legendre(double ell, int panels) {
  static const GaussLegendre20 gl;
  QuadratureRule r;
  r.x.reserve(panels * kPoints);
  r.w.reserve(panels * kPoints);
  const double h = ell / panels;
  for (int p = 0; p < panels; ++p)
    for (int i = 0; i < kPoints; ++i) {
      r.x.push_back(h * (p + 0.5 * (1 + gl.x[i])));
      r.w.push_back(0.5 * h * gl.w[i]);
    }
  return r;
}

int panels_for(double beta, double ell) {
  return 1 + static_cast<int>(std::ceil(beta * ell / 2));
}

} // namespace vs
