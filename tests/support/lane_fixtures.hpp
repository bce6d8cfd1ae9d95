// Small helpers shared by the kernel tests: the free gap response used to size clearances, and per-lane impacts.
#pragma once

#include "kernels/kernel_api.hpp"
#include "model/modal_model.hpp"

#include <vector>

namespace vs::test {

/// Amplitude (m) of the gap's steady linear response without contact (S0 throughout, c = 0), from the modal sum.
double free_gap_amplitude(const ModalModel& m, double omega_star, double accel, double xi);

/// The recorded impacts of lane l of a results set.
std::vector<ImpactRecord> lane_impacts(const LaneResults& r, size_t l);

/// gtest expectations that two results sets are the same bit for bit: impacts, status, switches, final states,
/// grazing approach.
void expect_results_identical(const LaneResults& got, const LaneResults& ref);

} // namespace vs::test
