// Independent reference integration of the switched modal model with Boost.Odeint: the test oracle of the kernel.
#pragma once

#include "kernels/kernel_api.hpp"
#include "model/modal_model.hpp"

#include <vector>

namespace vs::test {

/// Contacts of one lane over transient + record excitation periods from rest, integrated with dense-output
/// Dormand-Prince at absolute and relative tolerance tol (on the state scaled to O(1)), g's sign checked at every
/// step end and crossings located by bisection; returns the contacts the kernel would record, in time order.
std::vector<ImpactRecord> odeint_impacts(const ModalModel& model, const LaneSpec& lane, int transient, int record,
                                         double tol);

} // namespace vs::test
