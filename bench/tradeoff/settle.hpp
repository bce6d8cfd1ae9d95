// Settled starting states: the study times and compares the recorded response on the attractor, not the transient.
#pragma once

#include "kernels/kernel_api.hpp"
#include "model/modal_model.hpp"

#include <vector>

namespace vs::tradeoff {

/// Each lane's state after `periods` excitation periods from rest (a period boundary), run at `precision` on
/// `target`: the start of the study's timed runs. With 1 % damping about 1000 periods leave the response
/// periodic to 1e-6, and errors made in the transient (amplified by near-grazing contacts there) decay with it.
std::vector<LaneStart> settle(const ModalModel& model, const std::vector<LaneSpec>& lanes, int periods,
                              Precision precision, Target target);

} // namespace vs::tradeoff
