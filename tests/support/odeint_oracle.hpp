// Independent reference integration of the switched modal model with Boost.Odeint: the test oracle of the kernel.
#pragma once

#include "kernels/kernel_api.hpp"
#include "model/modal_model.hpp"

#include <cstdint>
#include <vector>

namespace vs::test {

/// Work an odeint run did: accepted steps and right-hand-side evaluations (rejected trial steps included).
struct OdeintWork {
  int64_t steps = 0;
  int64_t rhs_evals = 0;
};

/// The map of the modal state at a switch.
enum class SwitchMap {
  Plain,         ///< eta+ = T eta-, eta'+ = T eta'- (MODEL.md; the kernel's)
  GapConsistent, ///< the plain map, then a correction along psi of the new state that sets g = 0 and keeps g'
};

/// Contacts of one lane over transient + record excitation periods from rest, integrated with dense-output
/// Dormand-Prince at absolute and relative tolerance tol (on the state scaled to O(1)), g's sign checked at every
/// step end and crossings located by bisection; returns the contacts the kernel would record, in time order, and
/// adds the run's work to *work when given. After a switch whose map leaves g beyond zero (a truncation residual),
/// the next switch waits until g has come back to the side of the new state.
std::vector<ImpactRecord> odeint_impacts(const ModalModel& model, const LaneSpec& lane, int transient, int record,
                                         double tol, OdeintWork* work = nullptr,
                                         SwitchMap switch_map = SwitchMap::Plain);

} // namespace vs::test
