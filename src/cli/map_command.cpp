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
            if (world().size > 1)
              throw UsageError("map: runs under mpirun are not supported yet (sweep is); run map as one process");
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
            const size_t nx = x.values.size(), ny = y.values.size();
            ModalSource src = opt->run.modal(p);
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
            MapPartsDir parts(opt->out, info, opt->resume);
            install_stop_handlers();
            ProgressBar bar(opt->quiet, spec.kernel.transient + spec.kernel.record, "lane-periods");
            const auto t0 = std::chrono::steady_clock::now();
            for (size_t r = 0; r < ny && !stop_requested().load(); ++r) {
              if (missing_columns({0, static_cast<int64_t>(nx)}, parts.row(static_cast<int>(r)).finished()).empty())
                continue;
              const SweepJob job = row_job(r, y.structural ? solve_modes(rows[r]).modal() : src.model);
              run_job(job, parts.row(static_cast<int>(r)), stop_requested(), [&](int64_t d, int64_t, double) {
                const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
                bar.update(static_cast<int64_t>(r * nx) + d, static_cast<int64_t>(nx * ny), s);
              });
            }
            bar.finish();
            const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
            if (parts.merge_into(opt->out, provenance(seconds, opt->resume))) {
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
