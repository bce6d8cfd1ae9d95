// The CUDA backend against the CPU scalar reference (run by tools/gpu-check on a GPU machine; skipped without a
// device unless VIBROSWEEP_REQUIRE_GPU=1, which turns a missing device into a failure).
//
// Only the device's exp and sincos differ from the host's (about 1 ulp), so lanes agree to rounding, except lanes
// that amplify any 1-ulp perturbation toward 1e-12 within the run (chaotic or near-grazing). Those are found on the
// CPU by the same kind of perturbation: FMA contraction (the best SIMD target) against the scalar path, with a 5x
// margin (2e-13). They are excluded from the strict comparison, counted and printed, and must stay few. Measured on
// the CPU with glibc's exp and sincos in place of the host's (an emulation of the device's math): 73 of 999 and 22 of
// 517 lanes excluded, the others within 4.8e-13.
#include "io/h5file.hpp"
#include "kernels/cuda_backend.hpp"
#include "kernels/kernel_api.hpp"
#include "model/modes.hpp"
#include "model/param_input.hpp"
#include "model/params.hpp"
#include "sweep/sweep.hpp"

#include "support/cli_runner.hpp"
#include "support/lane_fixtures.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <string>
#include <vector>

namespace vs::test {
namespace {

// Skips without a device, or fails when the caller requires one.
#define REQUIRE_DEVICE()                                                                                               \
  do {                                                                                                                 \
    const std::string why = cuda_unavailable();                                                                        \
    if (!why.empty()) {                                                                                                \
      if (std::getenv("VIBROSWEEP_REQUIRE_GPU")) FAIL() << "VIBROSWEEP_REQUIRE_GPU is set but: " << why;               \
      GTEST_SKIP() << why;                                                                                             \
    }                                                                                                                  \
  } while (0)

constexpr double kImpulseRel = 1e-12;   ///< GPU against CPU scalar
constexpr double kSensitiveRel = 2e-13; ///< FMA against scalar beyond this: a rounding-sensitive lane

KernelConfig config() {
  KernelConfig cfg;
  cfg.transient = 40;
  cfg.record = 10;
  return cfg;
}

// n lanes of a parameter set over omega* in [0.5, 3.5], cycling its clearance, an open gap and a preload (S1 start)
// of 0.2 of the free gap amplitude.
std::vector<LaneSpec> lanes_of(const Params& p, const ModalModel& m, int n) {
  std::vector<double> grid;
  for (int l = 0; l < n; ++l) grid.push_back(0.5 + 3.0 * l / (n - 1));
  std::vector<LaneSpec> lanes = lanes_for(p, m.omega1, grid);
  for (int l = 0; l < n; ++l) {
    const double amp = free_gap_amplitude(m, grid[l], lanes[l].accel, p.damping.xi0);
    if (l % 3 != 0) lanes[l].c = (l % 3 == 1 ? 0.2 : -0.2) * amp;
  }
  return lanes;
}

// True when lane l of a and b has the same status, switches and impact count, and impulses and times within rel.
bool lane_agrees(const LaneResults& a, const LaneResults& b, size_t l, double rel, double period, std::string* why) {
  char buf[256];
  if (a.status[l] != b.status[l] || a.switches[l] != b.switches[l]) {
    std::snprintf(buf, sizeof buf, "status %d vs %d, switches %lld vs %lld", a.status[l], b.status[l],
                  static_cast<long long>(a.switches[l]), static_cast<long long>(b.switches[l]));
    if (why) *why = buf;
    return false;
  }
  const std::vector<ImpactRecord> x = lane_impacts(a, l), y = lane_impacts(b, l);
  if (x.size() != y.size()) {
    std::snprintf(buf, sizeof buf, "%zu vs %zu impacts", x.size(), y.size());
    if (why) *why = buf;
    return false;
  }
  for (size_t k = 0; k < x.size(); ++k) {
    const double di = std::abs(x[k].impulse_star - y[k].impulse_star);
    const double dt = std::abs(x[k].time_star - y[k].time_star);
    if (!(di <= rel * std::max(std::abs(x[k].impulse_star), std::abs(y[k].impulse_star))) || !(dt <= rel * period)) {
      std::snprintf(buf, sizeof buf, "impact %zu: impulse %.17g vs %.17g, t* %.17g vs %.17g", k, x[k].impulse_star,
                    y[k].impulse_star, x[k].time_star, y[k].time_star);
      if (why) *why = buf;
      return false;
    }
  }
  return true;
}

// GPU double against CPU scalar double on every lane the CPU does not find rounding-sensitive.
void expect_gpu_matches_scalar(const Params& p, int n, const char* name) {
  const ModalModel m = solve_modes(p).modal();
  const std::vector<LaneSpec> lanes = lanes_of(p, m, n);
  const KernelConfig cfg = config();
  LaneResults ref, fma, gpu;
  run_lanes(m, lanes, cfg, Precision::Double, Target::Scalar, ref);
  const Target best = best_target();
  const bool have_fma = best == Target::AVX2 || best == Target::AVX512;
  if (have_fma) run_lanes(m, lanes, cfg, Precision::Double, best, fma);
  run_lanes_cuda(m, lanes, cfg, Precision::Double, gpu);
  ASSERT_EQ(gpu.offsets.size(), ref.offsets.size());
  int sensitive = 0, compared = 0, failed = 0;
  int64_t impacts = 0;
  for (size_t l = 0; l < lanes.size(); ++l) {
    const double period = 2 * std::numbers::pi / lanes[l].omega_star;
    if (have_fma && !lane_agrees(fma, ref, l, kSensitiveRel, period, nullptr)) {
      ++sensitive;
      continue;
    }
    ++compared;
    impacts += ref.offsets[l + 1] - ref.offsets[l];
    std::string why;
    if (!lane_agrees(gpu, ref, l, kImpulseRel, period, &why)) {
      ++failed;
      ADD_FAILURE() << name << " lane " << l << " (omega* = " << lanes[l].omega_star << ", c = " << lanes[l].c
                    << "): GPU vs CPU scalar: " << why;
    }
  }
  std::printf("[gpu-check] %s double: %d lanes, %d compared (%lld impacts), %d rounding-sensitive on the CPU "
              "excluded, %d mismatches\n",
              name, n, compared, static_cast<long long>(impacts), sensitive, failed);
  EXPECT_LE(sensitive, n / 8) << "too many rounding-sensitive lanes for a meaningful check";
  EXPECT_GT(impacts, 5 * compared);
}

TEST(GpuBackend, PaperPresetDoubleEqualsScalar) {
  REQUIRE_DEVICE();
  expect_gpu_matches_scalar(paper2007(), 999, "paper2007");
}

TEST(GpuBackend, AsymmetricSetDoubleEqualsScalar) {
  REQUIRE_DEVICE();
  Params p = paper2007();
  p.contact.a = 0.3 * p.body.Lm; // off-centre stop
  p.beam2.h *= 1.25;             // stiffer second beam
  p.beam2.L *= 0.8;
  validate(p);
  expect_gpu_matches_scalar(p, 517, "asymmetric");
}

TEST(GpuBackend, FloatTracksScalarFloat) {
  // Float rounding (6e-8) is amplified on sensitive lanes: statuses must agree, counts on 90% of the lanes.
  REQUIRE_DEVICE();
  const Params p = paper2007();
  const ModalModel m = solve_modes(p).modal();
  const std::vector<LaneSpec> lanes = lanes_of(p, m, 333);
  LaneResults ref, gpu;
  run_lanes(m, lanes, config(), Precision::Float, Target::Scalar, ref);
  run_lanes_cuda(m, lanes, config(), Precision::Float, gpu);
  int same = 0;
  for (size_t l = 0; l < lanes.size(); ++l) {
    EXPECT_EQ(gpu.status[l], ref.status[l]) << "lane " << l;
    same += gpu.offsets[l + 1] - gpu.offsets[l] == ref.offsets[l + 1] - ref.offsets[l];
  }
  std::printf("[gpu-check] paper2007 float: %d of %zu lanes with the CPU's impact count\n", same, lanes.size());
  EXPECT_GE(same, static_cast<int>(lanes.size()) * 9 / 10);
}

TEST(GpuBackend, RefusesTangents) {
  REQUIRE_DEVICE();
  const ModalModel m = solve_modes(paper2007()).modal();
  KernelConfig cfg = config();
  cfg.tangents = 1;
  LaneResults out;
  EXPECT_THROW(run_lanes_cuda(m, {LaneSpec{}}, cfg, Precision::Double, out), std::invalid_argument);
}

TEST(GpuBackend, CliWritesTheCpuLayoutAndRecordsTheDevice) {
  REQUIRE_DEVICE();
  ScratchDir dir;
  const std::string gpu = dir.file("gpu.h5"), cpu = dir.file("cpu.h5");
  const std::vector<std::string> common = {"sweep",       "--preset", "paper2007", "--omega", "1.2:1.5:31",
                                           "--transient", "40",       "--record",  "10",      "--quiet"};
  std::vector<std::string> a = common, b = common;
  a.insert(a.end(), {"--backend", "cuda", "--out", gpu});
  b.insert(b.end(), {"--target", "scalar", "--out", cpu});
  const RunResult ra = run_cli(a), rb = run_cli(b);
  ASSERT_TRUE(ra.ok()) << ra;
  ASSERT_TRUE(rb.ok()) << rb;
  H5Reader hg(gpu), hc(cpu);
  EXPECT_EQ(hg.read_string_attr("/", "backend"), "cuda");
  EXPECT_FALSE(hg.read_string_attr("/", "device").empty());
  EXPECT_EQ(hg.read_vector<int64_t>("/impacts/offsets"), hc.read_vector<int64_t>("/impacts/offsets"));
  EXPECT_EQ(hg.read_vector<int32_t>("/lane_status"), hc.read_vector<int32_t>("/lane_status"));
  const auto ig = hg.read_vector<double>("/impacts/impulse_star"), ic = hc.read_vector<double>("/impacts/impulse_star");
  ASSERT_EQ(ig.size(), ic.size());
  for (size_t k = 0; k < ig.size(); ++k) EXPECT_NEAR(ig[k], ic[k], kImpulseRel * std::abs(ic[k])) << "impact " << k;
}

} // namespace
} // namespace vs::test
