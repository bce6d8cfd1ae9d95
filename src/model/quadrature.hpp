// Composite Gauss-Legendre quadrature for integrals of products of beam mode shapes.
#pragma once

#include <vector>

namespace vs {

/// Nodes and weights of a quadrature rule on an interval.
struct QuadratureRule {
  std::vector<double> x, w;
};

/// Composite rule on [0, ell] with `panels` equal panels of the 20-point Gauss-Legendre rule.
/// Exact for polynomials of degree 39 per panel; for shapes with beta*ell/panels <= 2 the error is below 1e-15.
QuadratureRule composite_gauss_legendre(double ell, int panels);

/// Panels needed on a segment of length ell for shapes whose largest wavenumber is beta.
int panels_for(double beta, double ell);

} // namespace vs
