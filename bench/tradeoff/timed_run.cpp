#include "bench/tradeoff/timed_run.hpp"

#include <algorithm>
#include <chrono>

namespace vs::tradeoff {

double TimedRun::lane_periods_per_s() const {
  std::vector<double> s = seconds;
  std::sort(s.begin(), s.end());
  const size_t n = s.size();
  if (n == 0) return 0;
  return lane_periods / (n % 2 ? s[n / 2] : (s[n / 2 - 1] + s[n / 2]) / 2);
}

void time_interleaved(const std::vector<TimedRun*>& runs) {
  for (bool more = true; more;) {
    more = false;
    for (TimedRun* r : runs) {
      if (static_cast<int>(r->seconds.size()) >= std::max(r->reps, 1)) continue;
      const auto t0 = std::chrono::steady_clock::now();
      r->last = r->once();
      r->seconds.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
      more = true;
    }
  }
}

TimedRun kernel_run(const ModalModel& model, std::vector<LaneSpec> lanes, std::vector<LaneStart> starts,
                    const KernelConfig& cfg, Precision precision, Target target, int reps) {
  TimedRun r;
  r.lane_periods = static_cast<double>(lanes.size()) * (cfg.transient + cfg.record);
  r.reps = reps;
  r.once = [&model, lanes = std::move(lanes), starts = std::move(starts), cfg, precision, target] {
    LaneResults out;
    run_lanes(model, lanes, cfg, precision, target, out, &starts);
    return Outcome{per_lane(out), out.status};
  };
  return r;
}

TimedRun odeint_run(const ModalModel& model, std::vector<LaneSpec> lanes, std::vector<int> subset,
                    const KernelConfig& cfg, double tol, int reps, test::SwitchMap map) {
  TimedRun r;
  r.lane_periods = static_cast<double>(subset.size()) * (cfg.transient + cfg.record);
  r.reps = reps;
  r.once = [&model, lanes = std::move(lanes), subset = std::move(subset), cfg, tol, map] {
    Outcome o{Impacts(lanes.size()), std::vector<int32_t>(lanes.size(), kLaneOk)};
    const int n = static_cast<int>(subset.size());
#pragma omp parallel for schedule(dynamic, 1)
    for (int i = 0; i < n; ++i)
      o.impacts[subset[i]] = test::odeint_impacts(model, lanes[subset[i]], cfg.transient, cfg.record, tol, nullptr, map);
    return o;
  };
  return r;
}

} // namespace vs::tradeoff
