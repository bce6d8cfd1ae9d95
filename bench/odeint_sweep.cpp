#include "bench/odeint_sweep.hpp"

#include "support/odeint_oracle.hpp"

namespace vs::bench {

Impacts odeint_sweep(const ModalModel& model, const std::vector<LaneSpec>& lanes, const KernelConfig& cfg, double tol) {
  Impacts out(lanes.size());
  const int n = static_cast<int>(lanes.size());
#pragma omp parallel for schedule(dynamic, 1)
  for (int l = 0; l < n; ++l) out[l] = test::odeint_impacts(model, lanes[l], cfg.transient, cfg.record, tol);
  return out;
}

} // namespace vs::bench
