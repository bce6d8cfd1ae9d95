#include "bench/tradeoff/pareto.hpp"

#include <algorithm>

namespace vs::tradeoff {

void mark_pareto(std::vector<StudyPoint>& points, const std::vector<std::string>& excluded) {
  auto eligible = [&](const StudyPoint& p) { return std::find(excluded.begin(), excluded.end(), p.knob) == excluded.end() && p.count_mismatches == 0; };
  for (StudyPoint& p : points) {
    p.pareto = eligible(p);
    for (const StudyPoint& q : points) {
      if (!p.pareto) break;
      if (&q == &p || !eligible(q)) continue;
      const bool no_worse = q.lane_periods_per_s >= p.lane_periods_per_s && q.impulse_rel_err <= p.impulse_rel_err;
      const bool better = q.lane_periods_per_s > p.lane_periods_per_s || q.impulse_rel_err < p.impulse_rel_err;
      if (no_worse && better) p.pareto = false;
    }
  }
}

} // namespace vs::tradeoff
