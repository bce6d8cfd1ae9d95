#include "bench/tradeoff/settle.hpp"

#include "model/modal_model.hpp"

namespace vs::tradeoff {

std::vector<LaneStart> settle(const ModalModel& model, const std::vector<LaneSpec>& lanes, int periods,
                              Precision precision, Target target) {
  KernelConfig cfg;
  cfg.transient = periods - 1;
  cfg.record = 1;
  cfg.drop_unexcited = false;
  LaneResults r;
  run_lanes(model, lanes, cfg, precision, target, r);
  const size_t N = model.modes;
  std::vector<LaneStart> starts(lanes.size());
  for (size_t l = 0; l < lanes.size(); ++l) {
    starts[l].state = r.final_state[l];
    starts[l].eta.assign(r.final_eta.begin() + l * N, r.final_eta.begin() + (l + 1) * N);
    starts[l].eta_dot.assign(r.final_eta_dot.begin() + l * N, r.final_eta_dot.begin() + (l + 1) * N);
  }
  return starts;
}

} // namespace vs::tradeoff
