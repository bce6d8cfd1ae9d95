// Modal data of both states in the kernel's value type and nondimensional units, shared by all lanes.
#pragma once

#include "kernels/lane_view.hpp"

#include <vector>

namespace vs {
struct ModalModel; ///< model/modal_model.hpp
}

namespace vs::kernel {

/// omega_i / omega_1, psi_i and Gamma_i per state, T01 row-major, and the constant factors of the equations.
template <class T> struct KernelModel {
  int n = 0;
  std::vector<T> w[2], psi[2], gamma[2];
  std::vector<T> t01;       ///< t01[p * n + q] = T01(p, q)
  double force_scale = 0;   ///< 1 / omega1^2: modal force per unit Gamma * accel in tau units
  double k = 0;             ///< contact stiffness (N/m)
  double impulse_scale = 0; ///< k / (k_b L): I* = -impulse_scale * Int g dtau

  /// Raw-pointer view for the shared per-lane code.
  ModalView<T> view() const {
    return {n, {w[0].data(), w[1].data()}, {psi[0].data(), psi[1].data()}, t01.data(), impulse_scale};
  }
};

/// Converts the modal model to the kernel's units and value type.
template <class T> KernelModel<T> make_kernel_model(const ModalModel& m);

} // namespace vs::kernel
