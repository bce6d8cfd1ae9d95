// What differs between two runs with equal results: the command line, the host, the time, resumes; recorded in the
// attributes of /provenance so that files compare by everything else.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace vs::cli {

/// Remembers the program's arguments (main calls it first).
void set_command_line(int argc, char** argv);

/// The arguments as one shell-quoted line.
const std::string& command_line();

/// The attributes of /provenance for a run that took `seconds` (resumed: continued an interrupted run); with
/// `rank_busy` (each MPI rank's seconds computing parts) also `ranks` and `rank_busy_seconds`.
std::vector<std::pair<std::string, std::string>> provenance(double seconds, bool resumed,
                                                            const std::vector<double>& rank_busy = {});

} // namespace vs::cli
