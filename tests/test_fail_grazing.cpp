// Where methods fail, grazing: lanes swept through the paper set's grazing bifurcation, where the P-2 orbit's two
// contacts per cycle merge into one and the separation between them lasts a vanishing fraction of a step. A step-end
// sign check (safety = 0) misses contacts there at every step density; vibrosweep's detector misses none.
#include "kernels/kernel_api.hpp"
#include "model/modes.hpp"
#include "model/params.hpp"

#include "support/lane_fixtures.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

namespace vs::test {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr int kTransient = 400, kRecord = 20;
// Grazing frequency of the paper set (N = 8) at this transient, bisected by vibrosweep_failstudy on the long double
// reference path: two contacts per cycle below, one above. The test checks the lanes below it do graze.
constexpr double kGrazeOmega = 2.3912714477;

// 13 lanes at omega_g - d, d = 1e-3 .. 1e-8 (geometric): separations from a tenth of a period down to ~1e-5 of one.
std::vector<LaneSpec> grazing_lanes() {
  std::vector<LaneSpec> lanes;
  for (int l = 0; l < 13; ++l)
    lanes.push_back(LaneSpec{.omega_star = kGrazeOmega - std::pow(10.0, -3.0 - 5.0 * l / 12)});
  return lanes;
}

// kTransient + kRecord periods of the lanes at a step density, detector safety factor, precision and target.
LaneResults run(const ModalModel& m, const std::vector<LaneSpec>& lanes, int steps, double safety, Precision prec,
                Target target) {
  KernelConfig cfg;
  cfg.transient = kTransient;
  cfg.record = kRecord;
  cfg.steps_per_period = steps;
  cfg.safety = safety;
  LaneResults out;
  run_lanes(m, lanes, cfg, prec, target, out);
  return out;
}

// The paper set with N = 8, solved once.
const ModalModel& model() {
  static const ModalModel m = [] {
    Params p = paper2007();
    p.modes = 8;
    return solve_modes(p).modal();
  }();
  return m;
}

// The reference for grazing_lanes(): long double, scalar, 512 steps per period, twice the rigorous curvature margin.
const LaneResults& reference() {
  static const LaneResults ref = run(model(), grazing_lanes(), 512, 2, Precision::LongDouble, Target::Scalar);
  return ref;
}

// Shortest separation (release to next impact) between recorded contacts, in periods.
double shortest_separation(const std::vector<ImpactRecord>& imp, double period) {
  double s = 1e300;
  for (size_t k = 0; k + 1 < imp.size(); ++k)
    s = std::min(s, imp[k + 1].time_star - imp[k].time_star - imp[k].duration_star);
  return s / period;
}

// Whether `got` lacks a contact of `want`: a different count, or a contact more than 1e-9 periods off.
bool misses(const std::vector<ImpactRecord>& got, const std::vector<ImpactRecord>& want, double period) {
  if (got.size() != want.size()) return true;
  for (size_t k = 0; k < want.size(); ++k)
    if (std::abs(got[k].time_star - want[k].time_star) > 1e-9 * period) return true;
  return false;
}

TEST(FailGrazing, ReferenceLanesGraze) {
  // The independent side: every lane has two contacts per two-period cycle (one per period, less one or two cut by
  // the ends of the record), and the separations between them span the step sizes of the densities tested
  // (shortest below 1/512 period, longest above 1/64).
  const std::vector<LaneSpec> lanes = grazing_lanes();
  const LaneResults& ref = reference();
  double shortest = 1e300, longest = 0;
  for (size_t l = 0; l < lanes.size(); ++l) {
    ASSERT_EQ(ref.status[l], kLaneOk);
    const auto imp = lane_impacts(ref, l);
    EXPECT_GE(imp.size(), static_cast<size_t>(kRecord - 2)) << "omega* = " << lanes[l].omega_star;
    const double s = shortest_separation(imp, 2 * kPi / lanes[l].omega_star);
    shortest = std::min(shortest, s);
    longest = std::max(longest, s);
  }
  std::printf("[grazing] separations %.2e .. %.2e periods\n", shortest, longest);
  EXPECT_LT(shortest, 1.0 / 512);
  EXPECT_GT(longest, 1.0 / 64);
}

TEST(FailGrazing, StepEndSignCheckMissesContactsAtEveryDensity) {
  const std::vector<LaneSpec> lanes = grazing_lanes();
  const LaneResults& ref = reference();
  for (int steps : {8, 16, 32, 64, 128, 256}) {
    const LaneResults got = run(model(), lanes, steps, 0, Precision::Double, Target::Best);
    int missed = 0;
    int64_t found = 0;
    for (size_t l = 0; l < lanes.size(); ++l) {
      missed += misses(lane_impacts(got, l), lane_impacts(ref, l), 2 * kPi / lanes[l].omega_star);
      found += got.offsets[l + 1] - got.offsets[l];
    }
    std::printf("[grazing] sign check, %3d steps/period: %d of %zu lanes miss; %lld of %zu contacts\n", steps, missed,
                lanes.size(), static_cast<long long>(found), ref.impacts.size());
    EXPECT_GT(missed, 0) << steps << " steps per period";
    EXPECT_LT(found, static_cast<int64_t>(ref.impacts.size())) << steps << " steps per period";
  }
}

TEST(FailGrazing, DetectorMissesNoneAtDefaultAndCoarserSteps) {
  // vibrosweep's detector (safety 1) at 8, 16 and the default 32 steps per period, double, on the best target
  // (13 lanes: full SIMD batches and a tail) and the scalar one: the reference's contacts exactly.
  const std::vector<LaneSpec> lanes = grazing_lanes();
  const LaneResults& ref = reference();
  for (Target t : {Target::Scalar, Target::Best})
    for (int steps : {8, 16, 32}) {
      const LaneResults got = run(model(), lanes, steps, 1, Precision::Double, t);
      for (size_t l = 0; l < lanes.size(); ++l) {
        SCOPED_TRACE(testing::Message() << target_name(t) << ", " << steps
                                        << " steps, omega* = " << lanes[l].omega_star);
        EXPECT_EQ(got.status[l], kLaneOk);
        const auto a = lane_impacts(got, l), b = lane_impacts(ref, l);
        ASSERT_EQ(a.size(), b.size());
        EXPECT_FALSE(misses(a, b, 2 * kPi / lanes[l].omega_star));
      }
    }
}

} // namespace
} // namespace vs::test
