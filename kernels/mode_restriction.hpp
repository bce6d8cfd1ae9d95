// Runs on the excited modes only (model/excited_modes.hpp): starts restricted to them, results widened back to N.
#pragma once

#include "kernels/kernel_api.hpp"
#include "model/excited_modes.hpp"

#include <vector>

namespace vs {

/// True when every start is 0 in the modes `keep` leaves out (no starts: rest).
bool starts_rest_outside(const std::vector<LaneStart>* starts, const ModeSubset& keep, int N);

/// Starts restricted to the modes of `keep`.
std::vector<LaneStart> restrict_starts(const std::vector<LaneStart>& starts, const ModeSubset& keep);

/// The results of a run on the kept modes with the dropped ones put back as 0 (final and stroboscopic states; no
/// tangent matrix).
void expand_results(LaneResults& r, const ModeSubset& keep, int N, const KernelConfig& cfg);

} // namespace vs
