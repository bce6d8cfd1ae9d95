// `vibrosweep sweep`: the impact response over a grid of excitation frequencies, written to HDF5.
#include "cli/commands.hpp"
#include "cli/param_options.hpp"
#include "cli/run_options.hpp"
#include "cli/terminal.hpp"
#include "io/h5file.hpp"
#include "io/sweep_h5.hpp"
#include "model/param_input.hpp"
#include "sweep/analysis.hpp"
#include "sweep/sweep.hpp"

#include <cstdio>
#include <memory>

namespace vs::cli {

namespace {

struct SweepOptions {
  ParamOptions params;
  RunOptions run;
  std::string omega, omega_list, out;
  bool quiet = false, analyze = false;
  AnalysisConfig analysis;
};

void print_bands(const std::vector<Band>& bands) {
  std::printf("%12s %12s %7s  %s\n", "omega* from", "to", "lanes", "response");
  int small = 0;
  for (const Band& b : bands) {
    if (b.lanes < 3 && bands.size() > 40) {
      ++small;
      continue;
    }
    std::printf("%12.6f %12.6f %7d  %s\n", b.omega_lo, b.omega_hi, b.lanes, b.label.c_str());
  }
  if (small) std::printf("(%d bands of fewer than 3 lanes not shown; all are in /bands)\n", small);
}

std::vector<double> frequencies(const SweepOptions& o) {
  if (o.omega.empty() == o.omega_list.empty()) throw UsageError("give exactly one of --omega MIN:MAX:COUNT and --omega-list");
  std::vector<double> w;
  try {
    w = o.omega.empty() ? parse_omega_list(o.omega_list) : parse_omega_grid(o.omega);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  if (w.empty()) throw UsageError("the frequency grid is empty");
  for (double x : w) check_omega(x, o.omega.empty() ? "--omega-list" : "--omega");
  return w;
}

} // namespace

Command add_sweep_command(CLI::App& app) {
  auto opt = std::make_shared<SweepOptions>();
  CLI::App* sub = app.add_subcommand("sweep", "impact response over a grid of excitation frequencies");
  opt->params.add_to(*sub);
  opt->run.add_to(*sub);
  sub->add_option("--omega", opt->omega, "frequency grid MIN:MAX:COUNT in omega* = omega / omega_1");
  sub->add_option("--omega-list", opt->omega_list, "frequencies a,b,c in omega*");
  sub->add_option("--out", opt->out, "output HDF5 file (docs/sweep-schema.md)")->required();
  sub->add_flag("--quiet", opt->quiet, "no progress bar");
  sub->add_flag("--analyze", opt->analyze, "classify every lane (period, Lyapunov, Floquet) and print the bands");
  sub->add_option("--pmax", opt->analysis.pmax, "longest period searched by --analyze (default 64)");
  sub->add_option("--period-tol", opt->analysis.period_tol, "relative repeat tolerance of --analyze (default 1e-6)");
  return {sub, [opt]() {
            const Params p = opt->params.load();
            SweepSpec spec = opt->run.spec();
            spec.omega_star = frequencies(*opt);
            if (opt->analysis.pmax < 1 || opt->analysis.pmax > 1024)
              throw UsageError("--pmax = " + std::to_string(opt->analysis.pmax) + ": must be in [1, 1024]");
            if (!(opt->analysis.period_tol > 0 && opt->analysis.period_tol < 1))
              throw UsageError("--period-tol must be in (0, 1)");
            if (opt->analyze) spec.kernel = analysis_kernel(spec.kernel, opt->analysis);
            check_writable(opt->out);
            const ModalSource src = opt->run.modal(p);
            const std::vector<LaneSpec> lanes = lanes_for(p, src.model.omega1, spec.omega_star);
            install_stop_handlers();
            ProgressBar bar(opt->quiet, spec.kernel.transient + spec.kernel.record, "lane-periods");
            const SweepResult r = run_sweep(src.model, lanes, spec, stop_requested(),
                                            [&](int64_t d, int64_t t, double s) { bar.update(d, t, s); });
            bar.finish();
            SweepMeta meta;
            meta.params_toml = to_toml(p);
            meta.modal_source = src.source;
            std::vector<LaneAnalysis> classes;
            std::vector<Band> bands;
            if (opt->analyze && r.complete) {
              classes = analyze_lanes(src.model, lanes, spec, r, opt->analysis);
              bands = band_summary(spec.omega_star, classes);
              meta.analysis = &classes;
              meta.bands = &bands;
              meta.analysis_config = opt->analysis;
            }
            write_sweep_h5(opt->out, src.model, spec, r, meta);
            if (meta.analysis) print_bands(bands);
            int64_t failed = 0;
            for (int32_t s : r.lanes.status) failed += s != kLaneOk && s != kLaneNotRun;
            if (!opt->quiet)
              std::fprintf(stderr, "%lld lanes, %lld impacts, %.2f s (%s, %s)%s\n",
                           static_cast<long long>(r.lanes_done), static_cast<long long>(r.lanes.impacts.size()),
                           r.seconds, target_name(spec.target).c_str(),
                           spec.precision == Precision::Double ? "double" : "float",
                           failed ? ", some lanes failed: see /lane_status" : "");
            if (!r.complete) {
              std::fprintf(stderr, "vibrosweep: interrupted; %lld of %zu lanes kept in %s (complete = 0)\n",
                           static_cast<long long>(r.lanes_done), lanes.size(), opt->out.c_str());
              return 128 + stop_signal();
            }
            return 0;
          }};
}

} // namespace vs::cli
