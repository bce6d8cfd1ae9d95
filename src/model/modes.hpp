// Exact natural frequencies and mass-orthonormal mode shapes of both contact states.
#pragma once

#include "model/modal_model.hpp"
#include "model/params.hpp"

#include <Eigen/Dense>
#include <vector>

namespace vs {

/// Shape of one beam segment in a mode, in its local coordinate s (s = 0 at the clamp, s = ell at the body).
/// W(s) = a0 cos(beta s) + a1 sin(beta s) + a2 exp(-beta s) + a3 exp(-beta (ell - s)): every term O(1) for any beta.
struct BeamShape {
  double beta = 0, ell = 0;
  double a[4] = {0, 0, 0, 0};
  double value(double s) const;                 ///< W(s)
  double derivative(double s, int order) const; ///< d^order W / ds^order, order 0..3
};

/// One mode: both beam shapes and the body's centroid displacement Y and rotation Theta.
struct ModeShape {
  BeamShape w1, w2; ///< beam 1 in s = x, beam 2 in s = L - x
  double Y = 0, Theta = 0;
};

/// Symmetry class of a mode of a mirror-symmetric structure.
enum class Symmetry { None, Symmetric, Antisymmetric };

/// The modes of one state.
struct StateModes {
  std::vector<double> omega;      ///< rad/s, ascending
  std::vector<ModeShape> shape;   ///< mass-orthonormal shapes
  std::vector<double> gamma, psi; ///< participation factors and contact influences
  std::vector<Symmetry> symmetry; ///< None unless the state's structure is mirror-symmetric
};

/// Result of the modal precomputation for one parameter set.
struct ModeSet {
  Params params;
  StateModes state[2];
  Eigen::MatrixXd T01; ///< T01(p, q) = <M phi_q^(0), phi_p^(1)>
  double omega1 = 0, k_b = 0;

  double displacement(int s, int mode, double x) const; ///< phi(x) over global x in [0, L]
  ModalModel modal() const;                             ///< what the kernel sees
  double orthonormality_error(int s) const;             ///< max |<M phi_p, phi_q> - delta_pq| over the state's modes
};

/// Solves both states for params.modes modes each. Throws ParamError (naming the structure's keys) if a root cannot
/// be isolated or a mode is not resolved.
ModeSet solve_modes(const Params& p);

/// Static stiffness at the centroid to a centroid force in S0 (N/m): k_b of MODEL.md.
double static_centroid_stiffness(const Params& p);

/// 2x2 dynamic stiffness on the body's (y, theta) at frequency omega in state s (0 or 1).
Eigen::Matrix2d dynamic_stiffness(const Params& p, int s, double omega);

/// Wittrick-Williams count of natural frequencies of state s strictly below omega.
int count_below(const Params& p, int s, double omega);

/// M-inner product <M phi_a, phi_b> of two modes of one parameter set (either state), by Gauss-Legendre quadrature.
double mass_product(const Params& p, const ModeShape& a, const ModeShape& b);

} // namespace vs
