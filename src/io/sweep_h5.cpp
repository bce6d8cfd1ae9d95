#include "io/sweep_h5.hpp"

#include "io/auto_h5.hpp"
#include "io/h5file.hpp"

namespace vs {

namespace {

void write_analysis(H5Writer& w, const std::vector<LaneAnalysis>& a, const std::vector<Band>& bands,
                    const AnalysisConfig& cfg) {
  std::vector<int32_t> period, q, code, bif;
  std::vector<double> lyap, lerr, fmax, farg, lben, graze;
  std::vector<int32_t> grazing;
  std::vector<std::string> label;
  for (const LaneAnalysis& x : a) {
    period.push_back(x.period), q.push_back(x.impacts_per_cycle), code.push_back(x.label_code);
    bif.push_back(x.bifurcation), lyap.push_back(x.lyapunov), lerr.push_back(x.lyapunov_err);
    fmax.push_back(x.floquet_max), farg.push_back(x.floquet_arg), label.push_back(x.label);
    lben.push_back(x.lyapunov_benettin), graze.push_back(x.graze_approach), grazing.push_back(x.grazing);
  }
  w.write_vector("/period", std::span<const int32_t>(period));
  w.write_vector("/impacts_per_cycle", std::span<const int32_t>(q));
  w.write_vector("/label_code", std::span<const int32_t>(code));
  w.write_strings("/label", label);
  w.write_vector("/lyapunov_max", std::span<const double>(lyap));
  w.write_vector("/lyapunov_err", std::span<const double>(lerr));
  w.write_vector("/lyapunov_benettin", std::span<const double>(lben));
  w.write_vector("/floquet_max", std::span<const double>(fmax));
  w.write_vector("/floquet_arg", std::span<const double>(farg));
  w.write_vector("/bifurcation_flag", std::span<const int32_t>(bif));
  w.write_vector("/graze_approach", std::span<const double>(graze));
  w.write_vector("/grazing_flag", std::span<const int32_t>(grazing));
  std::vector<double> lo, hi;
  std::vector<int32_t> bcode, bp, bq, bn;
  std::vector<std::string> blabel;
  for (const Band& b : bands) {
    lo.push_back(b.omega_lo), hi.push_back(b.omega_hi), bcode.push_back(b.label_code), bp.push_back(b.period);
    bq.push_back(b.impacts), bn.push_back(b.lanes), blabel.push_back(b.label);
  }
  w.write_vector("/bands/omega_lo", std::span<const double>(lo));
  w.write_vector("/bands/omega_hi", std::span<const double>(hi));
  w.write_vector("/bands/label_code", std::span<const int32_t>(bcode));
  w.write_vector("/bands/period", std::span<const int32_t>(bp));
  w.write_vector("/bands/impacts_per_cycle", std::span<const int32_t>(bq));
  w.write_vector("/bands/lanes", std::span<const int32_t>(bn));
  w.write_strings("/bands/label", blabel);
  w.set_int_attr("/", "analysis_pmax", cfg.pmax);
  w.set_double_attr("/", "analysis_period_tol", cfg.period_tol);
  w.set_double_attr("/", "analysis_chaos_sigma", cfg.chaos_sigma);
  w.set_double_attr("/", "analysis_chaos_floor", cfg.chaos_floor);
  w.set_double_attr("/", "analysis_graze_tol", cfg.graze_tol);
}

} // namespace

void write_sweep_h5(const std::string& path, const ModalModel& model, const SweepSpec& spec, const SweepResult& result,
                    const SweepMeta& meta) {
  H5Writer w(path);
  const Chunking big{.chunk = 1 << 16, .deflate = meta.compress, .shuffle = true};
  const auto& imp = result.lanes.impacts;
  std::vector<double> t(imp.size()), I(imp.size()), d(imp.size());
  for (size_t i = 0; i < imp.size(); ++i)
    t[i] = imp[i].time_star, I[i] = imp[i].impulse_star, d[i] = imp[i].duration_star;
  w.write_vector("/omega_star", std::span<const double>(spec.omega_star));
  w.write_vector("/impacts/offsets", std::span<const int64_t>(result.lanes.offsets));
  w.write_vector("/impacts/time_star", std::span<const double>(t), big);
  w.write_vector("/impacts/impulse_star", std::span<const double>(I), big);
  w.write_vector("/impacts/duration_star", std::span<const double>(d), big);
  w.write_vector("/lane_status", std::span<const int32_t>(result.lanes.status));
  w.write_vector("/switches", std::span<const int64_t>(result.lanes.switches));
  if (meta.analysis) write_analysis(w, *meta.analysis, *meta.bands, meta.analysis_config);
  if (meta.modes_auto) write_mode_selection(w, *meta.modes_auto);
  if (meta.precision_auto) write_precision_selection(w, *meta.precision_auto);
  const LaneLayout& lay = meta.layout;
  if (!lay.chain_index.empty()) {
    w.write_vector("/lanes/chain_index", std::span<const int32_t>(lay.chain_index));
    w.write_vector("/lanes/start_index", std::span<const int32_t>(lay.start_index));
    w.write_vector("/lanes/frequency_index", std::span<const int32_t>(lay.frequency_index));
  }
  w.set_int_attr("/", "chains", lay.chains);
  w.set_int_attr("/", "starts", lay.starts);
  w.set_int_attr("/", "frequencies", lay.frequencies);
  w.set_string_attr("/", "continuation", lay.continuation);
  if (!lay.chain_key.empty()) {
    w.set_string_attr("/", "chain_key", lay.chain_key);
    w.write_vector("/lanes/chain_values", std::span<const double>(lay.chain_values));
  }
  if (meta.multistart) {
    w.write_vector("/starts/attractor", std::span<const int32_t>(meta.multistart->attractor));
    w.write_vector("/starts/basin_fraction", std::span<const double>(meta.multistart->basin_fraction));
    w.write_vector("/starts/attractor_count", std::span<const int32_t>(meta.multistart->attractor_count));
  }
  w.set_double_attr("/", "omega1_rad_s", model.omega1);
  w.set_double_attr("/", "k_b", model.k_b);
  w.set_double_attr("/", "L", model.L);
  w.set_double_attr("/", "contact_k", model.k);
  w.set_int_attr("/", "modes", model.modes);
  w.set_int_attr("/", "modes_propagated", result.lanes.modes_propagated);
  w.set_string_attr("/", "precision",
                    meta.precision_auto                   ? "auto"
                    : spec.precision == Precision::Double ? "double"
                                                          : "float");
  w.set_string_attr("/", "target", target_name(spec.target));
  w.set_string_attr("/", "backend", spec.backend == Backend::Cuda ? "cuda" : "cpu");
  if (!meta.device.empty()) w.set_string_attr("/", "device", meta.device);
  w.set_int_attr("/", "transient", spec.kernel.transient);
  w.set_int_attr("/", "record", spec.kernel.record);
  w.set_int_attr("/", "steps_per_period", spec.kernel.steps_per_period);
  w.set_double_attr("/", "graze_resolution", spec.kernel.graze_resolution);
  w.set_int_attr("/", "lanes_done", result.lanes_done);
  w.set_double_attr("/", "seconds", result.seconds);
  w.set_string_attr("/", "params_toml", meta.params_toml);
  w.set_string_attr("/", "modal_source", meta.modal_source);
  w.set_provenance("vibrosweep-sweep-1");
  if (result.complete)
    w.commit();
  else
    w.commit_incomplete();
}

} // namespace vs
