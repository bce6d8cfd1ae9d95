// `vibrosweep map`: a 2-D chart of period, impacts per cycle and largest Lyapunov exponent over
// (excitation frequency, one parameter), with the modal data recomputed per row where the structure changes.
#include "cli/commands.hpp"
#include "cli/param_options.hpp"
#include "cli/run_options.hpp"
#include "cli/terminal.hpp"
#include "io/h5file.hpp"
#include "io/map_scales.hpp"
#include "model/modes.hpp"
#include "model/param_input.hpp"
#include "sweep/analysis.hpp"
#include "sweep/sweep.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>

namespace vs::cli {

namespace {

/// The y axis of a map: the parameter, its grid, and whether changing it changes the modes.
struct Axis {
  std::string key;
  std::vector<double> values;
  bool structural = false;
};

const char* const kMapKeys[] = {"contact.k", "contact.kstar",    "damping.xi1",     "contact.a",
                                "beam1.h",   "excitation.accel", "excitation.disp", "contact.c"};

Axis parse_axis(const std::string& text, const char* option, const char* expect_key) {
  const auto colon = text.find(':');
  if (colon == std::string::npos)
    throw UsageError(std::string(option) + " = '" + text + "': expected KEY:MIN:MAX:COUNT");
  Axis a;
  a.key = text.substr(0, colon);
  if (expect_key && a.key != expect_key)
    throw UsageError(std::string(option) + ": the x axis must be " + expect_key + ", got '" + a.key + "'");
  if (!expect_key) {
    bool known = false;
    for (const char* k : kMapKeys) known |= a.key == k;
    if (!known)
      throw UsageError(std::string(option) + " key '" + a.key +
                       "': must be one of contact.k, contact.kstar, damping.xi1, contact.a, beam1.h, "
                       "excitation.accel, excitation.disp, contact.c");
  }
  try {
    a.values = parse_omega_grid(text.substr(colon + 1));
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string(option) + ": " + e.what());
  }
  a.structural = a.key == "contact.k" || a.key == "contact.kstar" || a.key == "contact.a" || a.key == "beam1.h";
  return a;
}

Params with_value(Params p, const std::string& key, double v, double k_b) {
  if (key == "contact.k") p.contact.k = v;
  if (key == "contact.kstar") p.contact.k = v * k_b;
  if (key == "damping.xi1") p.damping.xi1 = v;
  if (key == "contact.a") p.contact.a = v;
  if (key == "beam1.h") p.beam1.h = v;
  if (key == "excitation.accel") p.excitation = {AmplitudeKind::Acceleration, v};
  if (key == "excitation.disp") p.excitation = {AmplitudeKind::Displacement, v};
  if (key == "contact.c") p.contact.c = v;
  validate(p);
  return p;
}

} // namespace

Command add_map_command(CLI::App& app) {
  struct MapOptions {
    ParamOptions params;
    RunOptions run;
    std::string x, y, out;
    bool quiet = false;
    AnalysisConfig analysis;
  };
  auto opt = std::make_shared<MapOptions>();
  CLI::App* sub =
      app.add_subcommand("map", "2-D chart of period, impacts and Lyapunov exponent over (omega*, parameter)");
  opt->params.add_to(*sub);
  opt->run.add_to(*sub);
  sub->add_flag("--all-modes", opt->run.all_modes,
                "propagate and analyze the modes nothing excites too (default: dropped; docs/model-selection.md)");
  sub->add_option("--x", opt->x, "omega:MIN:MAX:NX")->required();
  sub->add_option("--y", opt->y, "PARAM:MIN:MAX:NY")->required();
  sub->add_option("--out", opt->out, "output HDF5 file (docs/sweep-schema.md)")->required();
  sub->add_option("--pmax", opt->analysis.pmax, "longest period searched (default 64)");
  sub->add_flag("--quiet", opt->quiet, "no progress bar");
  return {sub, [opt]() {
            const Params p = opt->params.load();
            SweepSpec spec = opt->run.spec();
            const Axis x = parse_axis(opt->x, "--x", "omega");
            const Axis y = parse_axis(opt->y, "--y", nullptr);
            for (double w : x.values) check_omega(w, "--x");
            if (opt->analysis.pmax < 1 || opt->analysis.pmax > 1024)
              throw UsageError("--pmax = " + std::to_string(opt->analysis.pmax) + ": must be in [1, 1024]");
            if (!opt->run.modal_file.empty() && y.structural)
              throw UsageError("--modal cannot be combined with a structural --y (" + y.key + ")");
            const double k_b = static_centroid_stiffness(p);
            std::vector<Params> rows;
            for (double v : y.values) rows.push_back(with_value(p, y.key, v, k_b)); // all rows valid before work
            check_writable(opt->out);
            spec.kernel = analysis_kernel(spec.kernel, opt->analysis);
            spec.omega_star = x.values;
            const size_t nx = x.values.size(), ny = y.values.size();
            std::vector<int32_t> period(nx * ny, 0), impacts(nx * ny, 0), code(nx * ny, kLabelFailed);
            std::vector<double> lyap(nx * ny, 0), imax(nx * ny, 0), fmax(nx * ny, 0);
            std::vector<int32_t> modes_propagated(ny, 0);
            install_stop_handlers();
            ProgressBar bar(opt->quiet, spec.kernel.transient + spec.kernel.record, "lane-periods");
            ModalSource src = opt->run.modal(p);
            size_t rows_done = 0;
            for (size_t r = 0; r < ny && !stop_requested().load(); ++r) {
              if (y.structural) src.model = solve_modes(rows[r]).modal();
              const std::vector<LaneSpec> lanes = lanes_for(rows[r], src.model.omega1, x.values);
              const std::atomic<bool> never{false};
              const SweepResult res = run_sweep(src.model, lanes, spec, never, nullptr);
              const std::vector<LaneAnalysis> a = analyze_lanes(src.model, lanes, spec, res, opt->analysis);
              modes_propagated[r] = res.lanes.modes_propagated;
              for (size_t c = 0; c < nx; ++c) {
                const size_t at = r * nx + c;
                period[at] = a[c].period;
                impacts[at] = a[c].impacts_per_cycle;
                code[at] = a[c].label_code;
                lyap[at] = a[c].lyapunov;
                fmax[at] = a[c].floquet_max;
                for (int64_t i = res.lanes.offsets[c]; i < res.lanes.offsets[c + 1]; ++i)
                  imax[at] = std::max(imax[at], res.lanes.impacts[i].impulse_star);
              }
              ++rows_done;
              bar.update(static_cast<int64_t>((r + 1) * nx), static_cast<int64_t>(nx * ny), 0);
            }
            bar.finish();
            H5Writer w(opt->out);
            w.write_vector("/x", std::span<const double>(x.values));
            w.write_vector("/y", std::span<const double>(y.values));
            w.write_matrix("/period", std::span<const int32_t>(period), ny, nx);
            w.write_matrix("/impacts_per_cycle", std::span<const int32_t>(impacts), ny, nx);
            w.write_matrix("/label_code", std::span<const int32_t>(code), ny, nx);
            w.write_matrix("/lyapunov_max", std::span<const double>(lyap), ny, nx);
            w.write_matrix("/floquet_max", std::span<const double>(fmax), ny, nx);
            w.write_matrix("/impulse_max", std::span<const double>(imax), ny, nx);
            w.write_vector("/modes_propagated", std::span<const int32_t>(modes_propagated));
            annotate_map_scales(w, y.key);
            w.set_string_attr("/", "x_key", "omega_star");
            w.set_string_attr("/", "y_key", y.key);
            w.set_int_attr("/", "rows_done", static_cast<int64_t>(rows_done));
            w.set_int_attr("/", "transient", spec.kernel.transient);
            w.set_int_attr("/", "record", spec.kernel.record);
            w.set_int_attr("/", "analysis_pmax", opt->analysis.pmax);
            w.set_string_attr("/", "params_toml", to_toml(p));
            w.set_provenance("vibrosweep-map-1");
            if (rows_done == ny) {
              w.commit();
              return 0;
            }
            w.commit_incomplete();
            std::fprintf(stderr, "vibrosweep: interrupted; %zu of %zu rows kept in %s (complete = 0)\n", rows_done, ny,
                         opt->out.c_str());
            return 128 + stop_signal();
          }};
}

} // namespace vs::cli
