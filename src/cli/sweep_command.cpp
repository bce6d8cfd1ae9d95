// `vibrosweep sweep`: the impact response over a grid of excitation frequencies, written to HDF5.
#include "cli/auto_options.hpp"
#include "cli/commands.hpp"
#include "cli/mpi_world.hpp"
#include "cli/param_options.hpp"
#include "cli/provenance.hpp"
#include "cli/run_options.hpp"
#include "cli/terminal.hpp"
#include "io/auto_h5.hpp"
#include "io/h5file.hpp"
#include "io/sweep_h5.hpp"
#include "io/sweep_parts.hpp"
#include "kernels/cuda_backend.hpp"
#include "model/param_input.hpp"
#include "model/params.hpp"
#include "sweep/analysis.hpp"
#include "sweep/band_report.hpp"
#include "sweep/multistart.hpp"
#include "sweep/sweep.hpp"
#include "sweep/sweep_job.hpp"

#include <cstdio>
#include <memory>
#include <optional>

namespace vs::cli {

namespace {

struct SweepOptions {
  ParamOptions params;
  RunOptions run;
  std::string omega, omega_list, out;
  bool quiet = false, analyze = false;
  AnalysisConfig analysis;
  int starts = 1;
  int64_t seed = 1;
  double spread = 3;
  std::string continuation, chain;
  AutoOptions autos;
  std::string backend = "cpu";
  int compress = 1;  ///< gzip level of the impact arrays
  std::string lanes; ///< --lanes FIRST:LAST
  bool resume = false, full_bands = false;
  int64_t part_lanes = 0; ///< --part-lanes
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

/// --lanes FIRST:LAST as a column range of a grid of n frequencies.
ColumnRange parse_slice(const std::string& text, int64_t n) {
  if (text.empty()) return {0, n};
  const auto colon = text.find(':');
  long long a = -1, b = -1;
  int used = 0;
  if (colon == std::string::npos || std::sscanf(text.c_str(), "%lld:%lld%n", &a, &b, &used) != 2 ||
      used != static_cast<int>(text.size()))
    throw UsageError("--lanes = '" + text + "': expected FIRST:LAST (0-based frequencies, LAST excluded)");
  if (!(a >= 0 && a < b && b <= n))
    throw UsageError("--lanes = '" + text + "': must satisfy 0 <= FIRST < LAST <= " + std::to_string(n) +
                     " (the grid's frequencies)");
  return {a, b};
}

/// Validates the options and builds the job and what its file records; a return value is an early exit code.
std::optional<int> prepare_job(SweepOptions& o, SweepJob& job, SweepRunInfo& info) {
  Params p = o.params.load();
  SweepSpec spec = o.run.spec(true);
  job.auto_precision = o.run.precision == "auto";
  o.autos.check(o.params.auto_modes(), job.auto_precision);
  spec.omega_star = frequencies(o);
  spec.backend = parse_backend(o.backend);
  if (spec.backend == Backend::Cuda && o.analyze)
    throw UsageError("--backend cuda: --analyze needs tangent vectors and stroboscopic states, which the "
                     "GPU path does not compute; use --backend cpu");
  if (spec.backend == Backend::Cuda && job.auto_precision)
    throw UsageError("--backend cuda: --precision auto chooses per CPU SIMD block; give double or float");
  if (o.analysis.pmax < 1 || o.analysis.pmax > 1024)
    throw UsageError("--pmax = " + std::to_string(o.analysis.pmax) + ": must be in [1, 1024]");
  if (!(o.analysis.period_tol > 0 && o.analysis.period_tol < 1)) throw UsageError("--period-tol must be in (0, 1)");
  if (o.analyze) spec.kernel = analysis_kernel(spec.kernel, o.analysis);
  o.autos.precision.analysis = o.analysis; // the label rule of --precision auto uses --pmax etc.
  if (o.compress < 0 || o.compress > 9)
    throw UsageError("--compress = " + std::to_string(o.compress) + ": must be in [0, 9]");
  check_writable(o.out);
  check_output_is_no_input(o.out, {{"--config", o.params.config}, {"--modal", o.run.modal_file}});
  check_modal_overrides(o.params, o.run.modal_file);
  if (o.starts < 1 || o.starts > 4096)
    throw UsageError("--starts = " + std::to_string(o.starts) + ": must be in [1, 4096]");
  if (!(o.spread > 0 && o.spread <= 100)) throw UsageError("--spread must be in (0, 100]");
  if (o.seed < 0) throw UsageError("--seed = " + std::to_string(o.seed) + ": must be in [0, 9223372036854775807]");
  if (!o.continuation.empty() && o.continuation != "up" && o.continuation != "down")
    throw UsageError("--continuation = " + o.continuation + ": must be up or down");
  if (job.auto_precision && !o.continuation.empty())
    throw UsageError("--precision auto: not with --continuation (each step starts from the previous one)");
  const Chain chain = parse_chain(o.chain);
  const std::vector<double> chain_values = chain.values.empty() ? std::vector<double>{0} : chain.values;
  if (const double lanes = static_cast<double>(spec.omega_star.size()) * o.starts * chain_values.size();
      lanes > kMaxRunLanes)
    throw UsageError("frequencies x --starts x --chain values = " + std::to_string(spec.omega_star.size()) + " x " +
                     std::to_string(o.starts) + " x " + std::to_string(chain_values.size()) + " = " +
                     count_text(lanes) + " lanes: must be at most " + count_text(kMaxRunLanes));
  job.slice = parse_slice(o.lanes, static_cast<int64_t>(spec.omega_star.size()));
  if (job.auto_precision && !o.lanes.empty() &&
      (job.slice.first % 64 != 0 ||
       (job.slice.last % 64 != 0 && job.slice.last != static_cast<int64_t>(spec.omega_star.size()))))
    throw UsageError("--lanes = " + o.lanes +
                     " with --precision auto: FIRST and LAST must be multiples of 64 (LAST may be "
                     "the grid's end), so that its blocks of lanes decide as in one run");
  if (!o.continuation.empty() && !o.lanes.empty())
    throw UsageError("--lanes: not with --continuation (each frequency starts from the previous one's end)");
  ModalSource src;
  ModeSelection modes_auto;
  if (!o.params.auto_modes())
    src = o.run.modal(p, o.params.modes.empty() ? 0 : p.modes);
  else if (!choose_modes(o.run, p, spec.omega_star, spec, o.autos.modes, o.quiet, src, modes_auto))
    return 128 + stop_signal(); // interrupted in the pilot: nothing to keep
  for (double v : chain_values) job.chain_params.push_back(chain.key.empty() ? p : chain_params(p, chain, v));
  job.model = std::move(src.model);
  job.grid = std::move(spec.omega_star);
  spec.omega_star.clear();
  job.spec = spec;
  job.starts = o.starts;
  job.seed = static_cast<uint64_t>(o.seed);
  job.spread = o.spread;
  job.analyze = o.analyze;
  job.analysis = o.analysis;
  job.continuation = o.continuation;
  job.precision_cfg = o.autos.precision;
  if (o.part_lanes < 0 || o.part_lanes > (int64_t{1} << 24))
    throw UsageError("--part-lanes = " + std::to_string(o.part_lanes) + ": must be in [1, 16777216] (0: automatic)");
  job.part_lanes = o.part_lanes;
  info.params_toml = to_toml(p);
  info.modal_source = src.source;
  if (spec.backend == Backend::Cuda) info.device = cuda_device_name();
  info.chain_key = chain.key;
  info.chain_values = chain.values;
  if (o.params.auto_modes()) info.modes_auto = modes_auto;
  info.identity = job_identity(job, info);
  return std::nullopt;
}

/// An MPI rank other than 0: computes the parts rank 0 deals it, into rank 0's parts directory.
int run_worker(const SweepJob& job, const SweepRunInfo& info, const std::string& out) {
  if (const int status = share_status(0); status != 0) return status; // rank 0 refused the run and said why
  SweepPartsWriter writer(out, job, info.identity);
  PartRequester source(job.rows());
  const JobOutcome run = run_parts(job, writer, source, job.slice.width() * job.rows(), 0, stop_requested(), nullptr);
  gather_on_root(run.busy_seconds);
  return stop_requested().load() ? 128 + stop_signal() : 0;
}

/// Runs the job into OUT.parts (dealing parts to the other MPI ranks, if any), merges the finished parts into OUT
/// and prints the run's summary.
int run_sweep_job(const SweepJob& job, const SweepRunInfo& info, const std::string& out, bool resume, int compress,
                  bool quiet, bool full_bands) {
  if (world().rank != 0) return run_worker(job, info, out);
  if (stop_requested().load()) { // stopped before any work: nothing written
    share_status(128 + stop_signal());
    return 128 + stop_signal();
  }
  std::unique_ptr<SweepPartsDir> dir;
  try {
    dir = std::make_unique<SweepPartsDir>(out, job, info, resume);
  } catch (...) {
    share_status(2);
    throw;
  }
  share_status(0);
  SweepPartsDir& parts = *dir;
  ProgressBar bar(quiet, job.spec.kernel.transient + job.spec.kernel.record, "lane-periods");
  const ProgressFn progress = [&](int64_t d, int64_t t, double s) { bar.update(d, t, s); };
  const std::vector<ColumnRange> plan = plan_parts(job, parts);
  const int64_t total = job.slice.width() * job.rows();
  PartDealer dealer(tickets(plan), job.rows(), !job.continuation.empty(), stop_requested());
  const JobOutcome run =
      run_parts(job, parts, dealer, total, total - lanes_in(plan, job.rows()), stop_requested(), progress);
  dealer.finish();
  const std::vector<double> busy = gather_on_root(run.busy_seconds);
  bar.finish();
  MergeOptions mo;
  mo.columns = job.slice;
  mo.allow_gaps = true;
  mo.compress = compress;
  mo.provenance = provenance(run.seconds, resume, busy);
  const MergeResult r = parts.merge_into(out, mo);
  if (r.complete) parts.remove();
  if (job.analyze && !quiet) std::fputs(band_report(r.bands, r.lanes / job.rows(), out, full_bands).c_str(), stdout);
  if (job.auto_precision && !quiet) print_precision_selection(read_precision_selection(H5Reader(out)));
  if (job.analyze && job.spec.precision == Precision::Float && r.class_lanes[kLabelChaotic]) // even with --quiet
    std::fprintf(stderr,
                 "vibrosweep: warning: %lld lanes are chaotic; in float their trajectories leave the double "
                 "ones after a few Lyapunov times, so impacts there are not reproducible: use "
                 "--precision double for chaotic bands\n",
                 static_cast<long long>(r.class_lanes[kLabelChaotic]));
  if (job.analyze && r.target_sensitive && !quiet)
    std::fprintf(stderr,
                 "vibrosweep: note: %lld lanes are chaotic, quasi-periodic, unresolved, grazing or near a bifurcation: "
                 "their impacts may differ between instruction sets (--target; docs/reliability.md)\n",
                 static_cast<long long>(r.target_sensitive));
  if (job.analyze && job.starts > 1 && !quiet)
    std::printf("%lld of %lld frequencies have coexisting attractors (/starts)\n",
                static_cast<long long>(r.groups_multi), static_cast<long long>(r.groups));
  if (!quiet)
    std::fprintf(stderr, "%lld lanes, %lld impacts, %.2f s (%s, %s)%s\n", static_cast<long long>(r.lanes_done),
                 static_cast<long long>(r.impacts), run.seconds,
                 job.spec.backend == Backend::Cuda ? "cuda" : target_name(job.spec.target).c_str(),
                 job.auto_precision                        ? "auto"
                 : job.spec.precision == Precision::Double ? "double"
                                                           : "float",
                 r.failed ? ", some lanes failed: see /lane_status" : "");
  if (!r.complete) {
    std::fprintf(stderr,
                 "vibrosweep: interrupted; %lld of %lld lanes kept in %s (complete = 0); the same command with "
                 "--resume continues from %s\n",
                 static_cast<long long>(r.lanes_done), static_cast<long long>(r.lanes), out.c_str(),
                 parts.path().c_str());
    return 128 + stop_signal();
  }
  return 0;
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
  sub->add_option("--lanes", opt->lanes,
                  "FIRST:LAST: compute only the frequencies [FIRST, LAST) of the grid, 0-based (merge joins slices)");
  sub->add_flag("--resume", opt->resume, "continue the interrupted run that was writing --out (OUT.parts)");
  sub->add_option("--part-lanes", opt->part_lanes,
                  "lanes per part written to OUT.parts (default: what 64 MB of kernel buffers hold; results are the "
                  "same for any value)");
  sub->add_flag("--bands", opt->full_bands, "with --analyze: print every band, not the summary");
  return {sub, [opt]() {
            SweepJob job;
            SweepRunInfo info;
            const std::optional<int> code = prepare_job(*opt, job, info);
            if (code) return *code;
            return run_sweep_job(job, info, opt->out, opt->resume, opt->compress, opt->quiet, opt->full_bands);
          }};
}

} // namespace vs::cli
