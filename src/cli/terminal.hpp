// Terminal-side services of long runs: progress on stderr (a bar on a terminal, plain lines in a log) and
// SIGINT/SIGTERM turned into a stop flag.
#pragma once

#include "sweep/progress_text.hpp"

#include <atomic>
#include <cstdint>
#include <cstdio>

namespace vs::cli {

/// Set by SIGINT/SIGTERM once install_stop_handlers() ran; long runs poll it between chunks.
std::atomic<bool>& stop_requested();

/// The signal that set the stop flag (0 if none).
int stop_signal();

/// Installs the SIGINT/SIGTERM handlers.
void install_stop_handlers();

/// Progress with rate and ETA on `out`, nothing when quiet. On a terminal: a one-line bar redrawn in place. In a
/// log (out not a terminal: a batch job): a plain line "progress: 12288/100000 lanes (12.2%) in 30 s, 8.19e+05
/// lane-periods/s, ETA 3 min 35 s" every `log_interval` seconds, the first after one interval (none at t = 0),
/// and at finish() one line "progress: ... in 4 min 2 s, ..., done" ("stopped" if interrupted) when a line was
/// written or the run lasted one interval or more; a shorter run writes nothing (vs::ProgressLog).
class ProgressBar {
public:
  /// Progress of items of work_per_item units each (the rate's unit), on `out` (not owned).
  ProgressBar(bool quiet, double work_per_item, const char* unit, double log_interval = 30, std::FILE* out = stderr);
  /// Redraws the bar (every 0.1 s at most, and at the end), or hands the state to the log.
  void update(int64_t done, int64_t total, double seconds);
  /// Ends the bar's line, or writes the log's final line.
  void finish();

private:
  bool active_; ///< drawing the terminal bar
  bool log_;    ///< writing plain lines
  double work_per_item_;
  const char* unit_;
  std::FILE* out_;
  vs::ProgressLog plain_;
  double drawn_ = -1; ///< seconds of the last redraw
};

} // namespace vs::cli
