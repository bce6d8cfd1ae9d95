// The shared per-lane loop as the GPU runs it (kernels/lane_loop.hpp: one lane at a time over a view of ALL lanes,
// lane stride = lane count) reproduces the CPU scalar reference bit for bit on the host: only the device's exp and
// sincos differ on a GPU.
#include "kernels/collect_lane.hpp"
#include "kernels/kernel_api.hpp"
#include "kernels/lane_block.hpp"
#include "kernels/lane_events.hpp"
#include "kernels/lane_loop.hpp"
#include "model/modes.hpp"
#include "model/params.hpp"

#include "support/lane_fixtures.hpp"

#include <gtest/gtest.h>

#include <utility>
#include <vector>

namespace vs::test {
namespace {

// Every lane of `lanes` through run_lane on one strided view, collected like the CUDA backend does.
template <class T>
LaneResults strided_run(const ModalModel& model, const std::vector<LaneSpec>& lanes, const KernelConfig& cfg) {
  const kernel::KernelModel<T> km = kernel::make_kernel_model<T>(model);
  const kernel::PhaseTable<T> ph(cfg.steps_per_period);
  const int n = static_cast<int>(lanes.size());
  kernel::LaneBlock<T> b;
  b.init(km, lanes.data(), nullptr, n, n, cfg);
  bool flip = false;
  for (int l = 0; l < n; ++l) flip = kernel::run_lane(km.view(), b.view(), ph.view(), l, cfg);
  if (flip) std::swap(b.xa, b.xb), std::swap(b.va, b.vb);
  LaneResults out;
  kernel::size_results(out, n, model.modes, cfg);
  out.offsets.assign(1, 0);
  for (int l = 0; l < n; ++l) {
    kernel::collect_lane(b, l, l, model.modes, cfg, out);
    const ImpactRecord* first = b.impacts.data() + static_cast<size_t>(l) * b.capacity;
    out.impacts.insert(out.impacts.end(), first, first + b.count[l]);
    out.offsets.push_back(static_cast<int64_t>(out.impacts.size()));
  }
  return out;
}

// 37 lanes over omega* in [0.5, 3.5] (no multiple of any batch width), cycling a touching, open and preloaded gap.
std::vector<LaneSpec> lanes_of(const ModalModel& m) {
  std::vector<LaneSpec> lanes;
  for (int l = 0; l < 37; ++l) {
    const double omega = 0.5 + 3.0 * l / 36, amp = free_gap_amplitude(m, omega, 9.81, 0.01);
    lanes.push_back(LaneSpec{.omega_star = omega, .c = (l % 3 == 0 ? 0.0 : (l % 3 == 1 ? 0.2 : -0.2)) * amp});
  }
  return lanes;
}

template <class T> void expect_strided_equals_scalar(Precision p) {
  const ModalModel m = solve_modes(paper2007()).modal();
  const std::vector<LaneSpec> lanes = lanes_of(m);
  KernelConfig cfg;
  cfg.transient = 40;
  cfg.record = 10;
  LaneResults ref;
  run_lanes(m, lanes, cfg, p, Target::Scalar, ref);
  const LaneResults got = strided_run<T>(m, lanes, cfg);
  EXPECT_GT(ref.offsets.back(), 300);
  expect_results_identical(got, ref);
}

TEST(SharedLaneLoop, StridedViewEqualsScalarReferenceDouble) {
  expect_strided_equals_scalar<double>(Precision::Double);
}

TEST(SharedLaneLoop, StridedViewEqualsScalarReferenceFloat) {
  expect_strided_equals_scalar<float>(Precision::Float);
}

} // namespace
} // namespace vs::test
