#include "io/sweep_h5.hpp"

#include "io/h5file.hpp"

namespace vs {

void write_sweep_h5(const std::string& path, const ModalModel& model, const SweepSpec& spec,
                    const SweepResult& result, const SweepMeta& meta) {
  H5Writer w(path);
  const Chunking big{1 << 16, 4};
  const auto& imp = result.lanes.impacts;
  std::vector<double> t(imp.size()), I(imp.size()), d(imp.size());
  for (size_t i = 0; i < imp.size(); ++i) t[i] = imp[i].time_star, I[i] = imp[i].impulse_star, d[i] = imp[i].duration_star;
  w.write_vector("/omega_star", std::span<const double>(spec.omega_star));
  w.write_vector("/impacts/offsets", std::span<const int64_t>(result.lanes.offsets));
  w.write_vector("/impacts/time_star", std::span<const double>(t), big);
  w.write_vector("/impacts/impulse_star", std::span<const double>(I), big);
  w.write_vector("/impacts/duration_star", std::span<const double>(d), big);
  w.write_vector("/lane_status", std::span<const int32_t>(result.lanes.status));
  w.write_vector("/switches", std::span<const int64_t>(result.lanes.switches));
  w.set_double_attr("/", "omega1_rad_s", model.omega1);
  w.set_double_attr("/", "k_b", model.k_b);
  w.set_double_attr("/", "L", model.L);
  w.set_double_attr("/", "contact_k", model.k);
  w.set_int_attr("/", "modes", model.modes);
  w.set_string_attr("/", "precision", spec.precision == Precision::Double ? "double" : "float");
  w.set_string_attr("/", "target", target_name(spec.target));
  w.set_int_attr("/", "transient", spec.kernel.transient);
  w.set_int_attr("/", "record", spec.kernel.record);
  w.set_int_attr("/", "steps_per_period", spec.kernel.steps_per_period);
  w.set_double_attr("/", "graze_resolution", spec.kernel.graze_resolution);
  w.set_int_attr("/", "lanes_done", result.lanes_done);
  w.set_double_attr("/", "seconds", result.seconds);
  w.set_string_attr("/", "params_toml", meta.params_toml);
  w.set_string_attr("/", "modal_source", meta.modal_source);
  w.set_string_attr("/", "schema", "vibrosweep-sweep-1");
  w.set_string_attr("/", "program", "vibrosweep");
  w.set_string_attr("/", "program_version", VIBROSWEEP_VERSION);
  if (result.complete)
    w.commit();
  else
    w.commit_incomplete();
}

} // namespace vs
