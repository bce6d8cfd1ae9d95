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
#include "model/params.hpp"
#include "sweep/analysis.hpp"
#include "sweep/band_report.hpp"
#include "sweep/job_setup.hpp"
#include "sweep/multistart.hpp"
#include "sweep/sweep.hpp"
#include "sweep/sweep_job.hpp"

#include <cstdio>
#include <memory>
#include <optional>

namespace vs::cli {

namespace {

/// The sweep's inputs and what only the command line has: the output file, the console, resume.
struct SweepOptions : SweepInput {
  ParamOptions params;
  RunOptions run;
  std::string out;
  bool quiet = false;
  AutoOptions autos;
  int compress = 1; ///< gzip level of the impact arrays
  bool resume = false, full_bands = false;
};

/// Validates the options and builds the job and what its file records; a return value is an early exit code.
std::optional<int> prepare_job(SweepOptions& o, SweepJob& job, SweepRunInfo& info) {
  o.autos.check(o.params.auto_modes(), o.run.precision == "auto");
  o.modes_auto = o.autos.modes;
  o.precision_auto = o.autos.precision;
  const auto check_outputs = [&] {
    if (o.compress < 0 || o.compress > 9)
      throw UsageError("--compress = " + std::to_string(o.compress) + ": must be in [0, 9]");
    check_writable(o.out);
    check_output_is_no_input(o.out, {{"--config", o.params.config}, {"--modal", o.run.modal_file}});
  };
  if (!prepare_sweep(o.params, o.run, o, o.quiet, stop_requested(), check_outputs, job, info))
    return 128 + stop_signal(); // interrupted in the pilot: nothing to keep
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
