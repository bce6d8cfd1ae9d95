// The Pareto front of the speed-accuracy chart: the settings no other setting beats in both cost and error.
#pragma once

#include "bench/tradeoff/study_point.hpp"

#include <string>
#include <vector>

namespace vs::tradeoff {

/// Sets `pareto` on every point of knobs not in `excluded` without count mismatches that no other such point
/// dominates (at least as fast and at most as large an impulse error, strictly better in one); clears it elsewhere.
void mark_pareto(std::vector<StudyPoint>& points, const std::vector<std::string>& excluded);

} // namespace vs::tradeoff
