// Independent Hermite-cubic finite-element model of the beam-body-spring structure: the modes' test oracle.
#pragma once

#include "model/params.hpp"

#include <Eigen/Dense>
#include <Eigen/Sparse>

namespace vs::test {

/// The state argument of solve_fe that replaces the spring by a pinned contact point (y + d theta = 0).
inline constexpr int kFePinned = 2;

/// The lowest modes of one state of the FE model, mass-normalized, signed like the exact modes.
struct FeModes {
  Params params;
  int n_el = 0;                       ///< elements per beam
  Eigen::VectorXd omega;              ///< natural frequencies (rad/s), ascending
  Eigen::MatrixXd dofs;               ///< one mode per column, on the independent DOFs
  Eigen::MatrixXd full;               ///< the same modes on all DOFs: beam-1 nodes (w, w'), beam-2 nodes, then y, theta
  Eigen::SparseMatrix<double> M_full; ///< mass matrix on all DOFs

  double displacement(int mode, double x) const;               ///< Hermite-interpolated phi(x) over global x in [0, L]
  double Y(int mode) const;                                    ///< centroid displacement
  double Theta(int mode) const;                                ///< body rotation
  double gamma(int mode) const;                                ///< participation factor r^T M phi
  double psi(int mode) const;                                  ///< contact influence Y + d Theta
  double product(int mode, const FeModes& other, int j) const; ///< <M phi_mode, other.phi_j>
  void flip(int mode);                                         ///< reverses the sign of one mode
};

/// Solves state 0 (free), 1 (spring k) or kFePinned with n_el elements per beam for the lowest count modes.
FeModes solve_fe(const Params& p, int state, int n_el, int count);

/// Static centroid stiffness of state 0 (N/m): K condensed to y with theta free (nodally exact).
double fe_static_centroid_stiffness(const Params& p, int n_el);

/// FE results of one state extrapolated to zero element size from n_el and 2 n_el elements (Richardson, h^4).
struct FeReference {
  FeModes coarse, fine;                 ///< the two meshes, fine signs aligned to coarse
  Eigen::VectorXd x;                    ///< sample points: the coarse nodes of both beams and points on the body
  Eigen::VectorXd omega;                ///< extrapolated frequencies (rad/s)
  Eigen::MatrixXd shape;                ///< shape(i, mode): extrapolated displacement at x(i)
  Eigen::VectorXd Y, Theta, gamma, psi; ///< extrapolated body motion, participation, contact influence

  void flip(int mode); ///< reverses the sign of one mode in every field
};

/// Extrapolated FE reference of one state (0, 1 or kFePinned) for its lowest count modes.
FeReference fe_reference(const Params& p, int state, int n_el, int count);

/// Extrapolated T01(p, q) = <M phi_q^(0), phi_p^(1)> between the references of states 0 and 1.
Eigen::MatrixXd fe_projection(const FeReference& s0, const FeReference& s1);

} // namespace vs::test
