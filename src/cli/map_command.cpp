// `vibrosweep map`: a 2-D chart of period, impacts per cycle and largest Lyapunov exponent over
// (excitation frequency, one parameter), with the modal data recomputed per row where the structure changes.
#include "cli/commands.hpp"
#include "cli/mpi_world.hpp"
#include "cli/param_options.hpp"
#include "cli/provenance.hpp"
#include "cli/run_options.hpp"
#include "cli/terminal.hpp"
#include "io/h5file.hpp"
#include "io/map_h5.hpp"
#include "io/sweep_h5.hpp"
#include "sweep/analysis.hpp"
#include "sweep/job_setup.hpp"
#include "sweep/sweep.hpp"
#include "sweep/sweep_job.hpp"

#include <chrono>
#include <cstdio>
#include <memory>
#include <optional>

namespace vs::cli {

Command add_map_command(CLI::App& app) {
  struct MapOptions {
    ParamOptions params;
    RunOptions run;
    std::string x, y, out;
    bool quiet = false, resume = false;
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
  sub->add_flag("--resume", opt->resume, "continue the interrupted map that was writing --out (OUT.parts)");
  return {sub, [opt]() {
            const MapJob map = prepare_map(opt->params, opt->run, opt->x, opt->y, opt->analysis.pmax, [&] {
              check_writable(opt->out);
              check_output_is_no_input(opt->out, {{"--config", opt->params.config}, {"--modal", opt->run.modal_file}});
            });
            const MapRunInfo& info = map.info;
            const SweepSpec& spec = map.spec;
            const size_t nx = info.x.size(), ny = info.y.size();
            // The job of the row being computed (for a structural key with its own modes); rows are dealt in order,
            // so one is kept at a time: memory does not grow with the rows.
            std::optional<SweepJob> job;
            int64_t job_row = -1;
            auto job_of = [&](int64_t r) -> const SweepJob& {
              if (job_row != r) job = map.row(static_cast<size_t>(r)), job_row = r;
              return *job;
            };
            const SweepJob row_shape = map.row_job(0, map.src.model); // the rows' kernel and grid: their parts
            if (world().rank != 0) { // an MPI worker: the cells rank 0 deals, into its parts directory
              if (const int status = share_status(0); status != 0) return status;
              PartRequester source(1);
              double busy = 0;
              while (const std::optional<Ticket> t = source.next_ticket()) {
                const auto started = std::chrono::steady_clock::now();
                const PartResult part = run_part(job_of(t->row), t->columns, nullptr, stop_requested(), nullptr);
                if (part.columns.width() > 0) write_map_part(opt->out, static_cast<int>(t->row), part, info.identity);
                busy += std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
              }
              gather_on_root(busy);
              return stop_requested().load() ? 128 + stop_signal() : 0;
            }
            if (stop_requested().load()) { // stopped before any work: nothing written
              share_status(128 + stop_signal());
              return 128 + stop_signal();
            }
            std::unique_ptr<MapPartsDir> dir;
            try {
              dir = std::make_unique<MapPartsDir>(opt->out, info, opt->resume);
            } catch (...) {
              share_status(2);
              throw;
            }
            share_status(0);
            MapPartsDir& parts = *dir;
            std::vector<Ticket> plan; // every row's missing columns, in parts as a sweep of the row cuts them
            int64_t done = static_cast<int64_t>(nx * ny);
            for (size_t r = 0; r < ny; ++r)
              for (const ColumnRange& c : plan_parts(row_shape, parts.row(static_cast<int>(r)))) {
                plan.push_back({static_cast<int64_t>(r), c});
                done -= c.width();
              }
            ProgressBar bar(opt->quiet, spec.kernel.transient + spec.kernel.record, "lane-periods");
            const auto t0 = std::chrono::steady_clock::now();
            auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
            PartDealer dealer(plan, 1, false, stop_requested());
            double busy = 0;
            while (const std::optional<Ticket> t = dealer.next_ticket()) {
              const auto started = std::chrono::steady_clock::now();
              const PartResult part = run_part(job_of(t->row), t->columns, nullptr, stop_requested(), [&](int64_t d) {
                dealer.poll();
                bar.update(done + d + dealer.lanes_elsewhere(), static_cast<int64_t>(nx * ny), elapsed());
              });
              if (part.columns.width() > 0) parts.row(static_cast<int>(t->row)).put(part);
              busy += std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
              done += part.columns.width();
              bar.update(done + dealer.lanes_elsewhere(), static_cast<int64_t>(nx * ny), elapsed());
              if (part.columns.width() < t->columns.width()) break;
            }
            dealer.finish();
            const std::vector<double> busy_all = gather_on_root(busy);
            bar.finish();
            const auto prov = provenance(elapsed(), opt->resume, busy_all);
            if (parts.merge_into(opt->out, prov)) {
              parts.remove();
              return 0;
            }
            std::fprintf(stderr,
                         "vibrosweep: interrupted; the finished cells are kept in %s (complete = 0); the same command "
                         "with --resume continues from %s\n",
                         opt->out.c_str(), parts.path().c_str());
            return 128 + stop_signal();
          }};
}

} // namespace vs::cli
