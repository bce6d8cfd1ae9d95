// Terminal-side services of long runs: a progress bar on stderr and SIGINT/SIGTERM turned into a stop flag.
#pragma once

#include <atomic>
#include <cstdint>

namespace vs::cli {

/// Set by SIGINT/SIGTERM once install_stop_handlers() ran; long runs poll it between chunks.
std::atomic<bool>& stop_requested();

/// The signal that set the stop flag (0 if none).
int stop_signal();

/// Installs the SIGINT/SIGTERM handlers.
void install_stop_handlers();

/// A one-line progress bar with rate and ETA, drawn only when stderr is a terminal and not quiet.
class ProgressBar {
public:
  ProgressBar(bool quiet, double work_per_item, const char* unit);
  void update(int64_t done, int64_t total, double seconds); ///< redraws the line (at most every 0.1 s, and at the end)
  void finish();                                            ///< ends the line

private:
  bool active_;
  double work_per_item_;
  const char* unit_;
  double drawn_ = -1; ///< seconds of the last redraw
};

} // namespace vs::cli
