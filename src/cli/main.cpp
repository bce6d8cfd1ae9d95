// vibrosweep: repetitive-impact response of a beam-rigid body structure, swept over excitation frequency.
#include "cli/commands.hpp"
#include "cli/mpi_world.hpp"
#include "cli/param_options.hpp"
#include "cli/provenance.hpp"
#include "cli/terminal.hpp"
#include "io/h5file.hpp"
#include "model/param_input.hpp"

#include <iostream>
#include <new>
#include <vector>

namespace {

// An error's exit code after printing it (on rank 0 only for errors every rank meets alike: parameters, usage).
int report(const char* what, int code, bool same_on_every_rank) {
  const vs::cli::World& w = vs::cli::world();
  if (w.rank == 0)
    std::cerr << "vibrosweep: " << what << "\n";
  else if (!same_on_every_rank)
    std::cerr << "vibrosweep: rank " << w.rank << ": " << what << "\n";
  if (w.mpi && w.size > 1) vs::cli::abort_world(code); // the other ranks must not wait for this one
  return code;
}

int run_program(int argc, char** argv) {
  vs::cli::set_command_line(argc, argv);
  CLI::App app{"vibrosweep: impact response of a beam-rigid body structure against a compliant stop"};
  app.require_subcommand(1);
  app.set_version_flag("--version", VIBROSWEEP_VERSION);
  const std::vector<vs::cli::Command> commands = {vs::cli::add_modes_command(app), vs::cli::add_sweep_command(app),
                                                  vs::cli::add_trace_command(app), vs::cli::add_map_command(app),
                                                  vs::cli::add_merge_command(app)};
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  try {
    for (const auto& [sub, run] : commands)
      if (sub->parsed()) return run();
  } catch (const vs::ParamError& e) {
    return report(e.what(), 2, true);
  } catch (const vs::IoError& e) {
    return report(e.what(), 2, false);
  } catch (const vs::cli::UsageError& e) {
    return report(e.what(), 2, true);
  } catch (const std::bad_alloc&) { // the limits keep inputs inside memory; this is a machine with less than that
    return report("out of memory: the run needs more memory than this process can get (lower the lanes per part "
                  "with --part-lanes, --record or --threads)",
                  1, false);
  } catch (const std::exception& e) {
    return report((std::string("error: ") + e.what()).c_str(), 1, false);
  }
  return 0;
}

} // namespace

int main(int argc, char** argv) {
  vs::cli::install_stop_handlers(); // first: a signal at any later moment stops the run cleanly (exit 128 + signal)
  vs::cli::start_world(argc, argv);
  vs::cli::install_stop_handlers(); // again, in case MPI_Init replaced them
  const int code = run_program(argc, argv);
  vs::cli::end_world();
  return code;
}
