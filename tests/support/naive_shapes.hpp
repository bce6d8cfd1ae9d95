// The textbook form of the clamped-beam mode shapes (cosh, sinh, cos, sin), kept as the counter-example to the
// project's exponentially stable beam functions: the "many modes" study of where methods fail.
#pragma once

#include "model/modes.hpp"
#include "model/params.hpp"

#include <Eigen/Dense>

namespace vs::test {

/// W(s) = A (cosh bs - cos bs) + B (sinh bs - sin bs) on a beam clamped at s = 0, with A and B solved by Cramer's
/// rule from the end displacement and slope at s = ell: the classical form, which cancels ~ exp(beta ell) eps.
struct NaiveBeamShape {
  double beta = 0, A = 0, B = 0;
  NaiveBeamShape(const Beam& beam, double omega, double w_end, double slope_end); ///< solves for A and B
  double value(double s) const;                                                   ///< W(s)
};

/// Gram matrix <M phi_p, phi_q> of the first n modes of state s, with both beams rebuilt in the naive form from
/// the project's frequencies and body motion (Y, Theta), integrated by composite Gauss-Legendre quadrature.
Eigen::MatrixXd naive_gram(const ModeSet& ms, int s, int n);

/// The same Gram matrix with the project's stable shapes (BeamShape::value) at the same quadrature nodes.
Eigen::MatrixXd stable_gram(const ModeSet& ms, int s, int n);

/// max |G - I| over the leading n x n block (+inf if any entry is not finite).
double orthonormality_error(const Eigen::MatrixXd& gram, int n);

} // namespace vs::test
