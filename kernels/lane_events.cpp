#include "kernels/lane_events.hpp"

#include "kernels/lane_event_code.hpp"

#include <cmath>
#include <numbers>
#include <type_traits>

namespace vs::kernel {

template <class T> PhaseTable<T>::PhaseTable(int steps_per_period) {
  for (int k = 0; k <= steps_per_period; ++k) {
    using R = std::conditional_t<(sizeof(T) > sizeof(double)), long double, double>;
    const R a = 2 * std::numbers::pi_v<R> * k / steps_per_period;
    sin.push_back(static_cast<T>(k == steps_per_period ? R(0) : std::sin(a)));
    cos.push_back(static_cast<T>(k == steps_per_period ? R(1) : std::cos(a)));
  }
}

// Flattened: the helpers inline into one function as when they were local to this file (out of line, the sweep
// ran 5% slower).
template <class T>
[[gnu::flatten]] void handle_step(const ModalView<T>& km, const LaneView<T>& b, const PhaseView<T>& ph, int l, int m,
                                  int k, bool flip, const KernelConfig& cfg) {
  handle_lane_step(km, b, ph, l, m, k, flip, cfg);
}

template struct PhaseTable<double>;
template struct PhaseTable<float>;
template struct PhaseTable<long double>;
template void handle_step(const ModalView<double>&, const LaneView<double>&, const PhaseView<double>&, int, int, int,
                          bool, const KernelConfig&);
template void handle_step(const ModalView<float>&, const LaneView<float>&, const PhaseView<float>&, int, int, int, bool,
                          const KernelConfig&);
template void handle_step(const ModalView<long double>&, const LaneView<long double>&, const PhaseView<long double>&,
                          int, int, int, bool, const KernelConfig&);

} // namespace vs::kernel
