#include "io/trace_h5.hpp"

#include "io/h5file.hpp"

namespace vs {

namespace {

// Dimensions, coordinates and CF attributes of the trace (docs/sweep-schema.md, "Reading with xarray").
void annotate_trace(H5Writer& w, std::size_t modes, std::size_t events, std::size_t impacts) {
  w.make_dimension_scale("/time_star", "time_star");
  w.set_cf_attrs("/time_star", "1", "sample time t* = omega_1 t");
  w.make_dimension("/mode", modes);
  w.make_dimension("/events/event", events);
  w.make_dimension("/impacts/impact", impacts);
  struct Var {
    const char *path, *units, *long_name;
  };
  const Var samples[] = {
      {"/y_star", "1", "centroid displacement relative to the base, y / L"},
      {"/theta", "rad", "body rotation"},
      {"/gap_star", "1", "gap g / L (g < 0: spring compressed)"},
      {"/base_star", "1", "base displacement e / L"},
      {"/state", "1", "contact state (0 free, 1 in contact)"},
      {"/eta", "kg^0.5 m", "modal coordinates in the sample's own state basis"},
      {"/eta_dot", "kg^0.5 m", "modal velocities d eta / d t* in the sample's own state basis"},
  };
  for (const Var& v : samples) {
    w.attach_dimension_scale(v.path, "/time_star", 0);
    w.set_cf_attrs(v.path, v.units, v.long_name);
  }
  w.attach_dimension_scale("/eta", "/mode", 1);
  w.attach_dimension_scale("/eta_dot", "/mode", 1);
  const Var per_event[] = {{"/events/time_star", "1", "time t* of the state switch, transient included"},
                           {"/events/to_state", "1", "state entered (1 impact, 0 rebound)"}};
  for (const Var& v : per_event) {
    w.attach_dimension_scale(v.path, "/events/event", 0);
    w.set_cf_attrs(v.path, v.units, v.long_name);
  }
  const Var per_impact[] = {{"/impacts/time_star", "1", "start of contact t*"},
                            {"/impacts/impulse_star", "1", "contact impulse I* = I omega_1 / (k_b L)"},
                            {"/impacts/duration_star", "1", "contact duration in t*"}};
  for (const Var& v : per_impact) {
    w.attach_dimension_scale(v.path, "/impacts/impact", 0);
    w.set_cf_attrs(v.path, v.units, v.long_name);
  }
}

} // namespace

void write_trace_h5(const std::string& path, const ModalModel& model, const LaneSpec& lane, const KernelConfig& cfg,
                    const Trace& tr, const std::string& params_toml,
                    const std::vector<std::pair<std::string, std::string>>& provenance) {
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
  annotate_trace(w, N, tr.switch_time_star.size(), t.size());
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
  for (const auto& [k, v] : provenance) w.set_string_attr("/provenance", k, v);
  w.set_provenance("vibrosweep-trace-1");
  w.commit();
}

} // namespace vs
