// The modal data of both contact states: everything the sweep kernel sees of the structure.
#pragma once

#include <Eigen/Dense>
#include <vector>

namespace vs {

/// Modal data of one contact state (N mass-orthonormal modes, SI units).
struct StateModal {
  std::vector<double> omega; ///< natural frequencies (rad/s), ascending
  std::vector<double> gamma; ///< participation factors Gamma_i = Int rhoA W + m Y (kg^1/2)
  std::vector<double> psi;   ///< contact influences psi_i = Y_i + d Theta_i (kg^-1/2)
  std::vector<double> Y;     ///< centroid displacement of each mode (kg^-1/2)
  std::vector<double> Theta; ///< body rotation of each mode (kg^-1/2 m^-1)
};

/// Both states plus the projection between them and the scales used to nondimensionalize.
struct ModalModel {
  int modes = 0;       ///< N per state
  StateModal state[2]; ///< S0 (free), S1 (in contact)
  Eigen::MatrixXd T01; ///< T01(p, q) = <M phi_q^(0), phi_p^(1)>; T10 = T01^T
  double k = 0;        ///< contact stiffness (N/m)
  double c = 0;        ///< clearance (m)
  double omega1 = 0;   ///< fundamental of S0 (rad/s)
  double k_b = 0;      ///< static centroid stiffness of S0 (N/m)
  double L = 0;        ///< total length (m)
};

} // namespace vs
