#include "io/trace_h5.hpp"

#include "io/h5file.hpp"

namespace vs {

void write_trace_h5(const std::string& path, const ModalModel& model, const LaneSpec& lane, const KernelConfig& cfg,
                    const Trace& tr, const std::string& params_toml) {
  H5Writer w(path);
  const size_t n = tr.time_star.size(), N = static_cast<size_t>(model.modes);
  w.write_vector("/time_star", std::span<const double>(tr.time_star));
  w.write_vector("/y_star", std::span<const double>(tr.y_star));
  w.write_vector("/theta", std::span<const double>(tr.theta));
  w.write_vector("/gap_star", std::span<const double>(tr.gap_star));
  w.write_vector("/base_star", std::span<const double>(tr.base_star));
  w.write_vector("/state", std::span<const int32_t>(tr.state));
  w.write_matrix("/eta", std::span<const double>(tr.eta), n, N);
  w.write_matrix("/eta_dot", std::span<const double>(tr.eta_dot), n, N);
  w.write_vector("/events/time_star", std::span<const double>(tr.switch_time_star));
  w.write_vector("/events/to_state", std::span<const int32_t>(tr.switch_to));
  std::vector<double> t, I, d;
  for (const auto& r : tr.impacts.impacts)
    t.push_back(r.time_star), I.push_back(r.impulse_star), d.push_back(r.duration_star);
  w.write_vector("/impacts/time_star", std::span<const double>(t));
  w.write_vector("/impacts/impulse_star", std::span<const double>(I));
  w.write_vector("/impacts/duration_star", std::span<const double>(d));
  w.set_double_attr("/", "omega_star", lane.omega_star);
  w.set_double_attr("/", "omega1_rad_s", model.omega1);
  w.set_double_attr("/", "k_b", model.k_b);
  w.set_double_attr("/", "L", model.L);
  w.set_int_attr("/", "modes", model.modes);
  w.set_int_attr("/", "transient", cfg.transient);
  w.set_int_attr("/", "record", cfg.record);
  w.set_int_attr("/", "samples_per_period", cfg.steps_per_period);
  w.set_int_attr("/", "lane_status", tr.impacts.status[0]);
  w.set_string_attr("/", "params_toml", params_toml);
  w.set_provenance("vibrosweep-trace-1");
  w.commit();
}

} // namespace vs
