#include "bench/tradeoff/lane_error.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace vs::tradeoff {

namespace {

// Largest impulse and time differences of one lane's contacts (time as a fraction of the period).
struct LaneDiff {
  double impulse = 0, time = 0;
  size_t compared = 0; ///< reference contacts that had a partner
};

// The differences with ref contact k paired with got contact k, or (shift) with the got contact nearest to its time
// + offset + m periods (reference contacts whose shifted time lies beyond got's record are skipped).
LaneDiff lane_diff(const std::vector<ImpactRecord>& got, const std::vector<ImpactRecord>& ref, double period,
                   double offset, bool shift, int m) {
  LaneDiff d;
  for (size_t k = 0; k < ref.size(); ++k) {
    size_t j = k;
    const double want = ref[k].time_star + offset + m * period;
    if (shift) {
      if (want < got.front().time_star - period / 2 || want > got.back().time_star + period / 2) continue;
      const auto it = std::lower_bound(got.begin(), got.end(), want,
                                       [](const ImpactRecord& r, double t) { return r.time_star < t; });
      j = static_cast<size_t>(it - got.begin());
      if (j == got.size() || (j > 0 && want - got[j - 1].time_star < got[j].time_star - want)) --j;
    }
    d.impulse = std::max(d.impulse, std::abs(got[j].impulse_star - ref[k].impulse_star));
    d.time = std::max(d.time, std::abs(got[j].time_star - want) / period);
    ++d.compared;
  }
  return d;
}

} // namespace

Impacts per_lane(const LaneResults& r) {
  Impacts out(r.status.size());
  for (size_t l = 0; l < out.size(); ++l)
    out[l].assign(r.impacts.begin() + r.offsets[l], r.impacts.begin() + r.offsets[l + 1]);
  return out;
}

RunError run_error(const Impacts& got, const Impacts& ref, const std::vector<int>& used,
                   const std::vector<LaneSpec>& lanes, const Pairing& pairing) {
  RunError e;
  for (int l : used) {
    if (got[l].size() != ref[l].size() || (pairing.status && (*pairing.status)[l] != kLaneOk)) {
      ++e.mismatched;
      continue;
    }
    if (ref[l].empty()) continue;
    const double period = 2 * std::numbers::pi / lanes[l].omega_star; // in t*
    double scale = 0;
    for (const ImpactRecord& r : ref[l]) scale = std::max(scale, std::abs(r.impulse_star));
    const int p = pairing.period ? std::max((*pairing.period)[l], 1) : 1;
    // The shift whose worse relative error is smallest, among those that pair at least half the contacts.
    LaneDiff best;
    double best_score = std::numeric_limits<double>::infinity();
    for (int m = 1 - p; m < p; ++m) {
      const LaneDiff d = lane_diff(got[l], ref[l], period, pairing.offset * period, pairing.period != nullptr, m);
      const double score = std::max(d.time, scale > 0 ? d.impulse / scale : 0.0);
      if (2 * d.compared >= ref[l].size() && score < best_score) best = d, best_score = score;
    }
    if (scale > 0) e.impulse_rel = std::max(e.impulse_rel, best.impulse / scale);
    e.time_rel = std::max(e.time_rel, best.time);
  }
  return e;
}

} // namespace vs::tradeoff
