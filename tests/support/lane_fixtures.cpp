#include "support/lane_fixtures.hpp"

#include <gtest/gtest.h>

#include <complex>
#include <cstring>

namespace vs::test {

double free_gap_amplitude(const ModalModel& m, double omega_star, double accel, double xi) {
  std::complex<double> g = 0;
  for (int i = 0; i < m.modes; ++i) {
    const double w = m.state[0].omega[i] / m.omega1;
    g += m.state[0].psi[i] * m.state[0].gamma[i] * accel / (m.omega1 * m.omega1) /
         std::complex<double>(w * w - omega_star * omega_star, 2 * xi * w * omega_star);
  }
  return std::abs(g);
}

std::vector<ImpactRecord> lane_impacts(const LaneResults& r, size_t l) {
  return {r.impacts.begin() + r.offsets[l], r.impacts.begin() + r.offsets[l + 1]};
}

void expect_results_identical(const LaneResults& got, const LaneResults& ref) {
  ASSERT_EQ(got.offsets, ref.offsets);
  EXPECT_EQ(got.status, ref.status);
  EXPECT_EQ(got.switches, ref.switches);
  EXPECT_EQ(got.final_state, ref.final_state);
  EXPECT_EQ(got.final_eta, ref.final_eta);
  EXPECT_EQ(got.final_eta_dot, ref.final_eta_dot);
  EXPECT_EQ(got.approach, ref.approach);
  ASSERT_EQ(got.impacts.size(), ref.impacts.size());
  if (!ref.impacts.empty()) { // memcmp of an empty vector's null data() is undefined
    EXPECT_EQ(std::memcmp(got.impacts.data(), ref.impacts.data(), ref.impacts.size() * sizeof(ImpactRecord)), 0);
  }
}

} // namespace vs::test
