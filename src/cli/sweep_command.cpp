// `vibrosweep sweep`: the impact response over a grid of excitation frequencies, written to HDF5.
#include "cli/auto_options.hpp"
#include "cli/commands.hpp"
#include "cli/param_options.hpp"
#include "cli/run_options.hpp"
#include "cli/terminal.hpp"
#include "io/h5file.hpp"
#include "io/sweep_h5.hpp"
#include "kernels/cuda_backend.hpp"
#include "model/param_input.hpp"
#include "model/params.hpp"
#include "sweep/analysis.hpp"
#include "sweep/multistart.hpp"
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
  int starts = 1;
  uint64_t seed = 1;
  double spread = 3;
  std::string continuation, chain;
  AutoOptions autos;
  std::string backend = "cpu";
  int compress = 1; ///< gzip level of the impact arrays
};

/// Lane-level parameter that --chain varies, and its values.
struct Chain {
  std::string key;
  std::vector<double> values;
};

Chain parse_chain(const std::string& text) {
  Chain c;
  if (text.empty()) return c;
  const auto eq = text.find('=');
  if (eq == std::string::npos) throw UsageError("--chain = '" + text + "': expected KEY=v1,v2,...");
  c.key = text.substr(0, eq);
  static const char* keys[] = {"damping.xi0", "damping.xi1", "contact.c", "excitation.accel", "excitation.disp"};
  bool known = false;
  for (const char* k : keys) known |= c.key == k;
  if (!known)
    throw UsageError("--chain key '" + c.key +
                     "': must be one of damping.xi0, damping.xi1, contact.c, excitation.accel, excitation.disp");
  try {
    c.values = parse_number_list(text.substr(eq + 1), "--chain " + c.key);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  return c;
}

/// The parameter set of chain value v (validated like any other input).
Params chain_params(Params p, const Chain& c, double v) {
  if (c.key == "damping.xi0") p.damping.xi0 = v;
  if (c.key == "damping.xi1") p.damping.xi1 = v;
  if (c.key == "contact.c") p.contact.c = v;
  if (c.key == "excitation.accel") p.excitation = {AmplitudeKind::Acceleration, v};
  if (c.key == "excitation.disp") p.excitation = {AmplitudeKind::Displacement, v};
  validate(p);
  return p;
}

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
  if (o.omega.empty() == o.omega_list.empty())
    throw UsageError("give exactly one of --omega MIN:MAX:COUNT and --omega-list");
  std::vector<double> w;
  try {
    w = o.omega.empty() ? parse_number_list(o.omega_list, "--omega-list") : parse_omega_grid(o.omega);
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
  opt->params.allow_auto_modes = true;
  opt->params.add_to(*sub);
  opt->run.add_to(*sub);
  sub->add_flag("--all-modes", opt->run.all_modes,
                "propagate the modes nothing excites too (default: dropped, exact; docs/model-selection.md)");
  opt->autos.add_to(*sub);
  sub->add_option("--omega", opt->omega, "frequency grid MIN:MAX:COUNT in omega* = omega / omega_1");
  sub->add_option("--omega-list", opt->omega_list, "frequencies a,b,c in omega*");
  sub->add_option("--out", opt->out, "output HDF5 file (docs/sweep-schema.md)")->required();
  sub->add_flag("--quiet", opt->quiet, "no progress bar");
  sub->add_option("--compress", opt->compress,
                  "gzip level of the impact arrays, byte-shuffled: 0 (none, fastest) .. 9 (default 1)");
  sub->add_option("--backend", opt->backend, "cpu (default) or cuda: one lane per GPU thread (docs/gpu.md)");
  sub->add_flag("--analyze", opt->analyze, "classify every lane (period, Lyapunov, Floquet) and print the bands");
  sub->add_option("--pmax", opt->analysis.pmax, "longest period searched by --analyze (default 64)");
  sub->add_option("--period-tol", opt->analysis.period_tol, "relative repeat tolerance of --analyze (default 1e-6)");
  sub->add_option("--starts", opt->starts, "initial conditions per frequency: rest plus seeded random states");
  sub->add_option("--seed", opt->seed, "seed of the random starts (default 1)");
  sub->add_option("--spread", opt->spread, "random starts up to this many times the linear response (default 3)");
  sub->add_option("--continuation", opt->continuation, "up or down: each frequency starts from the previous one's end");
  sub->add_option("--chain", opt->chain,
                  "KEY=v1,v2,...: one set of lanes per value of damping.xi0|xi1, contact.c, excitation.accel|disp");
  return {sub, [opt]() {
            Params p = opt->params.load();
            SweepSpec spec = opt->run.spec(true);
            const bool auto_precision = opt->run.precision == "auto";
            opt->autos.check(opt->params.auto_modes(), auto_precision);
            spec.omega_star = frequencies(*opt);
            spec.backend = parse_backend(opt->backend);
            if (spec.backend == Backend::Cuda && opt->analyze)
              throw UsageError("--backend cuda: --analyze needs tangent vectors and stroboscopic states, which the "
                               "GPU path does not compute; use --backend cpu");
            if (spec.backend == Backend::Cuda && auto_precision)
              throw UsageError("--backend cuda: --precision auto chooses per CPU SIMD block; give double or float");
            if (opt->analysis.pmax < 1 || opt->analysis.pmax > 1024)
              throw UsageError("--pmax = " + std::to_string(opt->analysis.pmax) + ": must be in [1, 1024]");
            if (!(opt->analysis.period_tol > 0 && opt->analysis.period_tol < 1))
              throw UsageError("--period-tol must be in (0, 1)");
            if (opt->analyze) spec.kernel = analysis_kernel(spec.kernel, opt->analysis);
            opt->autos.precision.analysis = opt->analysis; // the label rule of --precision auto uses --pmax etc.
            if (opt->compress < 0 || opt->compress > 9)
              throw UsageError("--compress = " + std::to_string(opt->compress) + ": must be in [0, 9]");
            check_writable(opt->out);
            if (opt->starts < 1 || opt->starts > 4096)
              throw UsageError("--starts = " + std::to_string(opt->starts) + ": must be in [1, 4096]");
            if (!(opt->spread > 0 && opt->spread <= 100)) throw UsageError("--spread must be in (0, 100]");
            if (!opt->continuation.empty() && opt->continuation != "up" && opt->continuation != "down")
              throw UsageError("--continuation = " + opt->continuation + ": must be up or down");
            if (auto_precision && !opt->continuation.empty())
              throw UsageError("--precision auto: not with --continuation (each step starts from the previous one)");
            const Chain chain = parse_chain(opt->chain);
            const std::vector<double> chain_values = chain.values.empty() ? std::vector<double>{0} : chain.values;
            std::vector<Params> chain_sets;
            for (double v : chain_values) chain_sets.push_back(chain.key.empty() ? p : chain_params(p, chain, v));
            ModalSource src;
            ModeSelection modes_auto;
            if (!opt->params.auto_modes())
              src = opt->run.modal(p);
            else if (!choose_modes(opt->run, p, spec.omega_star, spec, opt->autos.modes, opt->quiet, src, modes_auto))
              return 128 + stop_signal(); // interrupted in the pilot: nothing to keep
            // Lane (c, k, i) = chain value c, start k, frequency i is lane (c * K + k) * n + i.
            const std::vector<double> grid = spec.omega_star;
            const int n = static_cast<int>(grid.size()), K = opt->starts, C = static_cast<int>(chain_sets.size());
            std::vector<LaneSpec> lanes;
            std::vector<LaneStart> starts;
            std::vector<int32_t> chain_index, start_index, freq_index;
            spec.omega_star.clear();
            for (int c = 0; c < C; ++c)
              for (int k = 0; k < K; ++k) {
                const std::vector<LaneSpec> row = lanes_for(chain_sets[c], src.model.omega1, grid);
                for (int i = 0; i < n; ++i) {
                  lanes.push_back(row[i]);
                  starts.push_back(random_start(src.model, row[i], opt->seed, i, k, opt->spread));
                  spec.omega_star.push_back(grid[i]);
                  chain_index.push_back(c), start_index.push_back(k), freq_index.push_back(i);
                }
              }
            install_stop_handlers();
            ProgressBar bar(opt->quiet, spec.kernel.transient + spec.kernel.record, "lane-periods");
            const ProgressFn progress = [&](int64_t d, int64_t t, double s) { bar.update(d, t, s); };
            PrecisionSelection precision_auto;
            const SweepResult r =
                auto_precision
                    ? run_sweep_auto_precision(src.model, lanes, spec, opt->autos.precision, stop_requested(), progress,
                                               K > 1 ? &starts : nullptr, precision_auto)
                : opt->continuation.empty()
                    ? run_sweep(src.model, lanes, spec, stop_requested(), progress, K > 1 ? &starts : nullptr)
                    : run_continuation(src.model, lanes, C * K, opt->continuation == "up", spec, stop_requested(),
                                       progress, K > 1 ? &starts : nullptr);
            bar.finish();
            SweepMeta meta;
            meta.params_toml = to_toml(p);
            meta.modal_source = src.source;
            meta.compress = opt->compress;
            if (spec.backend == Backend::Cuda) meta.device = cuda_device_name();
            meta.layout = {C, K, n, chain.key, chain.values, chain_index, start_index, freq_index, opt->continuation};
            if (opt->params.auto_modes()) meta.modes_auto = &modes_auto;
            if (auto_precision) meta.precision_auto = &precision_auto;
            std::vector<LaneAnalysis> classes;
            std::vector<Band> bands;
            MultiStart multi;
            if (opt->analyze && r.complete) {
              classes = analyze_lanes(src.model, lanes, spec, r, opt->analysis);
              bands = band_summary(grid, std::vector<LaneAnalysis>(classes.begin(), classes.begin() + n));
              meta.analysis = &classes;
              meta.bands = &bands;
              meta.analysis_config = opt->analysis;
              if (K > 1) {
                std::vector<std::vector<int>> groups;
                for (int c = 0; c < C; ++c)
                  for (int i = 0; i < n; ++i) {
                    groups.emplace_back();
                    for (int k = 0; k < K; ++k) groups.back().push_back((c * K + k) * n + i);
                  }
                multi = group_attractors(src.model, r.lanes, classes, groups, spec.kernel.strobe, opt->analysis);
                meta.multistart = &multi;
              }
            }
            write_sweep_h5(opt->out, src.model, spec, r, meta);
            if (meta.analysis) print_bands(bands);
            if (auto_precision && !opt->quiet) print_precision_selection(precision_auto);
            if (meta.analysis && spec.precision == Precision::Float) {
              int chaotic = 0;
              for (const LaneAnalysis& x : classes) chaotic += x.label_code == kLabelChaotic;
              if (chaotic)
                std::fprintf(stderr,
                             "vibrosweep: warning: %d lanes are chaotic; in float their trajectories leave the double "
                             "ones after a few Lyapunov times, so impacts there are not reproducible: use "
                             "--precision double for chaotic bands\n",
                             chaotic);
            }
            if (meta.multistart) {
              int multi_count = 0;
              for (int32_t a : multi.attractor_count) multi_count += a > 1;
              std::printf("%d of %zu frequencies have coexisting attractors (/starts)\n", multi_count,
                          multi.attractor_count.size());
            }
            int64_t failed = 0;
            for (int32_t s : r.lanes.status) failed += s != kLaneOk && s != kLaneNotRun;
            if (!opt->quiet)
              std::fprintf(stderr, "%lld lanes, %lld impacts, %.2f s (%s, %s)%s\n",
                           static_cast<long long>(r.lanes_done), static_cast<long long>(r.lanes.impacts.size()),
                           r.seconds, spec.backend == Backend::Cuda ? "cuda" : target_name(spec.target).c_str(),
                           auto_precision                        ? "auto"
                           : spec.precision == Precision::Double ? "double"
                                                                 : "float",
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
