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
#include "model/modes.hpp"
#include "model/param_input.hpp"
#include "sweep/analysis.hpp"
#include "sweep/sweep.hpp"
#include "sweep/sweep_job.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>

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

// Largest --y COUNT: each row is at least one part file, and for a structural key a modal solve.
constexpr double kMaxMapRows = 1e5;

Axis parse_axis(const std::string& text, const char* option, const char* expect_key, double max_count) {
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
    a.values = parse_omega_grid(text.substr(colon + 1), option, max_count);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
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
            const Params p = opt->params.load();
            SweepSpec spec = opt->run.spec();
            const Axis x = parse_axis(opt->x, "--x", "omega", kMaxRunLanes);
            const Axis y = parse_axis(opt->y, "--y", nullptr, kMaxMapRows);
            if (static_cast<double>(x.values.size()) * static_cast<double>(y.values.size()) > kMaxRunLanes)
              throw UsageError("--x NX x --y NY = " + std::to_string(x.values.size()) + " x " +
                               std::to_string(y.values.size()) + " cells: must be at most " + count_text(kMaxRunLanes));
            for (double w : x.values) check_omega(w, "--x");
            if (opt->analysis.pmax < 1 || opt->analysis.pmax > 1024)
              throw UsageError("--pmax = " + std::to_string(opt->analysis.pmax) + ": must be in [1, 1024]");
            if (!opt->run.modal_file.empty() && y.structural)
              throw UsageError("--modal cannot be combined with a structural --y (" + y.key + ")");
            const double k_b = static_centroid_stiffness(p);
            std::vector<Params> rows;
            for (double v : y.values) rows.push_back(with_value(p, y.key, v, k_b)); // all rows valid before work
            check_writable(opt->out);
            check_output_is_no_input(opt->out, {{"--config", opt->params.config}, {"--modal", opt->run.modal_file}});
            spec.kernel = analysis_kernel(spec.kernel, opt->analysis);
            const size_t nx = x.values.size(), ny = y.values.size();
            check_modal_overrides(opt->params, opt->run.modal_file);
            ModalSource src = opt->run.modal(p, opt->params.modes.empty() ? 0 : p.modes);
            // Row r is a sweep of the x grid with row r's parameters (and, for a structural key, its own modes).
            auto row_job = [&](size_t r, ModalModel model) {
              SweepJob job;
              job.model = std::move(model);
              job.chain_params = {rows[r]};
              job.grid = x.values;
              job.spec = spec;
              job.analyze = true;
              job.analysis = opt->analysis;
              job.slice = {0, static_cast<int64_t>(nx)};
              return job;
            };
            MapRunInfo info;
            info.x = x.values, info.y = y.values, info.y_key = y.key, info.params_toml = to_toml(p);
            info.transient = spec.kernel.transient, info.record = spec.kernel.record, info.pmax = opt->analysis.pmax;
            {
              SweepRunInfo base;
              base.modal_source = src.source;
              char axis[96];
              std::snprintf(axis, sizeof axis, "map.y = %s %zu %a %a\n", y.key.c_str(), ny, y.values.front(),
                            y.values.back());
              info.identity = job_identity(row_job(0, src.model), base) + axis;
              for (double v : y.values) info.identity += std::to_string(v) + " ";
            }
            // The job of the row being computed (for a structural key with its own modes); rows are dealt in order,
            // so one is kept at a time: memory does not grow with the rows.
            std::optional<SweepJob> job;
            int64_t job_row = -1;
            auto job_of = [&](int64_t r) -> const SweepJob& {
              if (job_row != r) job = row_job(r, y.structural ? solve_modes(rows[r]).modal() : src.model), job_row = r;
              return *job;
            };
            const SweepJob row_shape = row_job(0, src.model); // the rows' kernel and grid: their parts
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
