// Coexisting attractors: K initial conditions per frequency, grouped into distinct attractors with basin fractions.
#pragma once

#include "sweep/analysis.hpp"

#include <cstdint>
#include <vector>

namespace vs {

/// Attractors found at each frequency: per (frequency, start) the attractor id, label and basin fraction.
struct MultiStart {
  std::vector<int32_t> attractor;       ///< per lane: id of its attractor within its group (0, 1, ...)
  std::vector<double> basin_fraction;   ///< per lane: share of its group's starts that reach the same attractor
  std::vector<int32_t> attractor_count; ///< per group: distinct attractors
};

/// Start k of a frequency's lane: k = 0 is rest; k > 0 a reproducible random state of up to `spread` times the
/// linear free response per mode, seeded by (seed, frequency index, k).
LaneStart random_start(const ModalModel& model, const LaneSpec& lane, uint64_t seed, int64_t index, int k,
                       double spread);

/// Groups the starts of each frequency (groups[g] = its lanes) of an analyzed run into attractors: periodic lanes are
/// the same attractor when their stroboscopic cycles coincide up to a shift; non-periodic lanes when their class is.
MultiStart group_attractors(const ModalModel& model, const LaneResults& run, const std::vector<LaneAnalysis>& a,
                            const std::vector<std::vector<int>>& groups, int strobe, const AnalysisConfig& cfg);

} // namespace vs
