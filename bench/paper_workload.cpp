#include "bench/paper_workload.hpp"

#include "model/modes.hpp"
#include "model/params.hpp"
#include "sweep/sweep.hpp"

#include <algorithm>
#include <cstdint>
#include <map>

namespace vs::bench {

const ModalModel& paper_model(int modes) {
  static std::map<int, ModalModel> cache; // benchmarks are set up from one thread
  auto it = cache.find(modes);
  if (it == cache.end()) {
    Params p = paper2007();
    p.modes = modes;
    it = cache.emplace(modes, solve_modes(p).modal()).first;
  }
  return it->second;
}

std::vector<LaneSpec> paper_lanes(const ModalModel& model, int count) {
  std::vector<double> omega(count);
  for (int i = 0; i < count; ++i)
    omega[i] = count == 1 ? kOmegaMin : kOmegaMin + (kOmegaMax - kOmegaMin) * i / (count - 1);
  return lanes_for(paper2007(), model.omega1, omega);
}

KernelConfig sweep_config(int periods) {
  KernelConfig cfg;
  cfg.transient = periods / 2;
  cfg.record = periods - cfg.transient;
  cfg.drop_unexcited = false; // the kernel's cost at N modes, as Odeint integrates them (BM_SweepDropped: default)
  return cfg;
}

int periods_for(int lanes, int modes) {
  constexpr int64_t kLaneModePeriods = int64_t{4096} * 8 * 40; // about 0.7 s of one core at N = 8
  const int64_t cost = int64_t{std::max(lanes, 1)} * std::max(modes, 8);
  return static_cast<int>(std::clamp<int64_t>(kLaneModePeriods / cost, 10, 40));
}

} // namespace vs::bench
