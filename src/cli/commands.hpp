// The subcommands of the vibrosweep program.
#pragma once

#include <CLI/CLI.hpp>

#include <functional>
#include <utility>

namespace vs::cli {

/// A registered subcommand and the function that runs it after parsing (returns the exit code).
using Command = std::pair<CLI::App*, std::function<int()>>;

/// `vibrosweep modes`: natural frequencies, participation factors, contact influences and T01 of both states.
Command add_modes_command(CLI::App& app);

/// `vibrosweep sweep`: impacts of every lane of a frequency grid, to HDF5.
Command add_sweep_command(CLI::App& app);

/// `vibrosweep map`: period, impacts and Lyapunov exponent over (omega*, one parameter), to HDF5.
Command add_map_command(CLI::App& app);

/// `vibrosweep merge`: slices of one sweep joined into one file, or a snapshot of a run in progress.
Command add_merge_command(CLI::App& app);

/// `vibrosweep trace`: one frequency's time history and exact event times, to HDF5.
Command add_trace_command(CLI::App& app);

} // namespace vs::cli
