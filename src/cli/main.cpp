// vibrosweep: repetitive-impact response of a beam-rigid body structure, swept over excitation frequency.
#include "cli/commands.hpp"
#include "cli/param_options.hpp"
#include "cli/provenance.hpp"
#include "io/h5file.hpp"
#include "model/param_input.hpp"

#include <iostream>
#include <vector>

int main(int argc, char** argv) {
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
    std::cerr << "vibrosweep: " << e.what() << "\n";
    return 2;
  } catch (const vs::IoError& e) {
    std::cerr << "vibrosweep: " << e.what() << "\n";
    return 2;
  } catch (const vs::cli::UsageError& e) {
    std::cerr << "vibrosweep: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "vibrosweep: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
