// `vibrosweep trace`: one frequency's time history (y*, gap, state, modal coordinates, base) and event times.
#include "cli/commands.hpp"
#include "cli/param_options.hpp"
#include "cli/provenance.hpp"
#include "cli/run_options.hpp"
#include "cli/terminal.hpp"
#include "io/h5file.hpp"
#include "io/output_claim.hpp"
#include "io/trace_h5.hpp"
#include "model/param_input.hpp"
#include "sweep/job_setup.hpp"

#include <chrono>
#include <optional>
#include <cstdio>
#include <memory>

namespace vs::cli {

Command add_trace_command(CLI::App& app) {
  struct TraceOptions {
    ParamOptions params;
    RunOptions run;
    double omega = 0;
    int samples = 64;
    std::string out;
  };
  auto opt = std::make_shared<TraceOptions>();
  CLI::App* sub = app.add_subcommand("trace", "time history of one excitation frequency");
  opt->params.add_to(*sub);
  opt->run.add_to(*sub);
  sub->add_option("--omega", opt->omega, "excitation frequency omega*")->required();
  sub->add_option("--samples-per-period", opt->samples, "samples per excitation period (default 64)");
  sub->add_option("--out", opt->out, "output HDF5 file (docs/sweep-schema.md)")->required();
  return {sub, [opt]() {
            std::optional<OutputClaim> claim; // a second trace on the same --out is refused
            const TraceJob t = prepare_trace(opt->params, opt->run, opt->omega, opt->samples, [&] {
              check_writable(opt->out);
              check_output_is_no_input(opt->out, {{"--config", opt->params.config}, {"--modal", opt->run.modal_file}});
              claim.emplace(opt->out);
            });
            const auto t0 = std::chrono::steady_clock::now();
            const Trace tr = run_trace(t.src.model, t.lane, t.kernel);
            const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
            if (stop_requested().load()) return 128 + stop_signal(); // nothing written
            write_trace_h5(opt->out, t.src.model, t.lane, t.kernel, tr, to_toml(t.params), provenance(seconds, false));
            std::fprintf(stderr, "%zu samples, %zu switches, %zu impacts recorded\n", tr.time_star.size(),
                         tr.switch_time_star.size(), tr.impacts.impacts.size());
            return 0;
          }};
}

} // namespace vs::cli
