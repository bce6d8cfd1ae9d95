// The Pareto front of the speed-accuracy chart: the settings no other setting beats in both cost and error.
#pragma once

#include "bench/tradeoff/study_point.hpp"

#include <vector>

namespace vs::tradeoff {

/// Sets `pareto` on every point of knobs other than `excluded` without count mismatches that no other such point
/// dominates (at least as fast and at most as large an impulse error, strictly better in one); clears it elsewhere.
void mark_pareto(std::vector<StudyPoint>& points, const std::string& excluded);

} // namespace vs::tradeoff
