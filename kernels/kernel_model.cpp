#include "kernels/kernel_model.hpp"
#include "model/modal_model.hpp"

namespace vs::kernel {

template <class T> KernelModel<T> make_kernel_model(const ModalModel& m) {
  KernelModel<T> km;
  km.n = m.modes;
  km.t01.resize(static_cast<size_t>(m.modes) * m.modes);
  for (int s = 0; s < 2; ++s) {
    for (int i = 0; i < km.n; ++i) {
      km.w[s].push_back(static_cast<T>(m.state[s].omega[i] / m.omega1));
      km.psi[s].push_back(static_cast<T>(m.state[s].psi[i]));
      km.gamma[s].push_back(static_cast<T>(m.state[s].gamma[i]));
    }
  }
  for (int p = 0; p < km.n; ++p)
    for (int q = 0; q < km.n; ++q) km.t01[p * km.n + q] = static_cast<T>(m.T01(p, q));
  km.force_scale = 1.0 / (m.omega1 * m.omega1);
  km.k = m.k;
  km.impulse_scale = m.k / (m.k_b * m.L);
  return km;
}

template KernelModel<double> make_kernel_model<double>(const ModalModel&);
template KernelModel<float> make_kernel_model<float>(const ModalModel&);
template KernelModel<long double> make_kernel_model<long double>(const ModalModel&);

} // namespace vs::kernel
