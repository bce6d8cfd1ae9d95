// Which lanes of the study have a pointwise reference: those the response analysis finds periodic with contacts.
#pragma once

#include "kernels/kernel_api.hpp"
#include "model/modal_model.hpp"
#include "sweep/analysis.hpp"

#include <vector>

namespace vs::tradeoff {

/// The analysis (src/sweep/analysis) of every lane from `starts` (settled states), in double on the widest target:
/// chaotic lanes amplify any difference and have no pointwise reference, periodic ones damp it.
std::vector<LaneAnalysis> classify_lanes(const ModalModel& model, const std::vector<LaneSpec>& lanes,
                                         const std::vector<LaneStart>& starts);

/// Whether a lane's class is a periodic response with contacts (harmonic, fractional harmonic or other P-p).
bool periodic_with_contacts(const LaneAnalysis& a);

} // namespace vs::tradeoff
