#include "kernels/trace.hpp"
#include "model/modal_model.hpp"

#include "kernels/batch_kernel.hpp"

#include <cmath>
#include <numbers>

namespace vs {

namespace {

struct Sampler {
  const ModalModel& model;
  const KernelConfig& cfg;
  Trace& tr;
  double e0_star; ///< base displacement amplitude / L
  double clearance;

  void after_step(const kernel::LaneBlock<double>& b, int m, int k, bool flip) {
    if (m < cfg.transient) return;
    const int s = b.state[0], n = b.n, spp = cfg.steps_per_period;
    const double tau = (static_cast<double>(m) * spp + k + 1) * b.h_exact[0];
    const double ph = 2 * std::numbers::pi * ((k + 1) % spp) / spp, sp = std::sin(ph), cp = std::cos(ph),
                 om = b.omega[0];
    const double* x = b.x_written(flip);
    const double* v = b.v_written(flip);
    double y = 0, th = 0, g = clearance;
    for (int i = 0; i < n; ++i) {
      const double eta = x[i] + b.P[s][i] * sp + b.Q[s][i] * cp + b.eta_c[s][i];
      const double etad = v[i] + om * (b.P[s][i] * cp - b.Q[s][i] * sp);
      y += model.state[s].Y[i] * eta;
      th += model.state[s].Theta[i] * eta;
      g += model.state[s].psi[i] * eta;
      tr.eta.push_back(eta);
      tr.eta_dot.push_back(etad);
    }
    tr.time_star.push_back(tau);
    tr.y_star.push_back(y / model.L);
    tr.theta.push_back(th);
    tr.gap_star.push_back(g / model.L);
    tr.base_star.push_back(e0_star * sp);
    tr.state.push_back(s);
  }
};

} // namespace

Trace run_trace(const ModalModel& model, const LaneSpec& lane, const KernelConfig& cfg) {
  const kernel::KernelModel<double> km = kernel::make_kernel_model<double>(model);
  const kernel::PhaseTable<double> ph(cfg.steps_per_period);
  kernel::LaneBlock<double> b;
  b.init(km, &lane, nullptr, 1, 1, cfg);
  std::vector<kernel::SwitchRecord> log;
  b.on_switch = [](void* ctx, double time_star, int to) {
    static_cast<std::vector<kernel::SwitchRecord>*>(ctx)->push_back({time_star, to});
  };
  b.switch_ctx = &log;
  Trace tr;
  const double w = lane.omega_star * model.omega1;
  kernel::run_block<double, kernel::ScalarArch>(km, b, cfg, ph,
                                                Sampler{model, cfg, tr, lane.accel / (w * w) / model.L, lane.c});
  for (const auto& s : log) {
    tr.switch_time_star.push_back(s.time_star);
    tr.switch_to.push_back(s.to);
  }
  tr.impacts.offsets = {0, b.count[0]};
  tr.impacts.impacts.assign(b.impacts.begin(), b.impacts.begin() + b.count[0]);
  tr.impacts.status = {b.status[0]};
  tr.impacts.switches = {b.switches[0]};
  return tr;
}

} // namespace vs
