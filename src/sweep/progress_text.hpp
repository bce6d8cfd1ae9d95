// Progress of a long run as plain text lines for a log (a batch job's stderr): the lines, and when to write them.
// The CLI's ProgressBar (src/cli/terminal.hpp) draws a bar on a terminal and hands a log to ProgressLog.
#pragma once

#include <cstdint>
#include <cstdio>
#include <string>

namespace vs {

/// A duration for people: "42 s", "3 min 4 s", "2 h 13 min" (rounded to the nearest second).
std::string duration_text(double seconds);

/// One progress line, no newline: "12288/100000 lanes (12.2%) in 30 s, 8.19e+05 lane-periods/s, ETA 3 min 35 s";
/// the rate is done * work_per_item / seconds in unit/s and the ETA extrapolates the mean rate so far (rounded up,
/// so that it reads 0 only when every lane is done; "ETA unknown" before the first lane or the first second).
std::string progress_line(int64_t done, int64_t total, double seconds, double work_per_item, const std::string& unit);

/// The last line of a run, no newline: "100000/100000 lanes (100.0%) in 4 min 2 s, 4.1e+05 lane-periods/s, done"
/// ("stopped" in place of "done" when done < total).
std::string progress_final_line(int64_t done, int64_t total, double seconds, double work_per_item,
                                const std::string& unit);

/// When a log gets a progress line: the first once `interval` seconds have passed (none at t = 0), each next one
/// at least `interval` seconds after the previous one, none at the end (the final line covers it).
class ProgressThrottle {
public:
  explicit ProgressThrottle(double interval = 30) : interval_(interval), next_(interval) {}
  /// True, and counted as written, when a line is due for an update at `seconds` with `done` of `total` lanes.
  bool due(int64_t done, int64_t total, double seconds);
  /// True when the run's end deserves a final line: a line was written, or the run lasted `interval` or more.
  bool final_due(double seconds) const { return lines_ > 0 || seconds >= interval_; }
  /// Lines counted as written so far.
  int lines() const { return lines_; }
  /// Seconds between lines.
  double interval() const { return interval_; }

private:
  double interval_, next_;
  int lines_ = 0;
};

/// Plain progress lines for a log: "progress: <progress_line>" every ProgressThrottle interval and
/// "progress: <progress_final_line>" at finish() when ProgressThrottle::final_due (so a run shorter than the
/// interval leaves the log as it was). No carriage returns; each line is flushed.
class ProgressLog {
public:
  /// Lines on `out` (not owned); work_per_item and unit give the rate, as in progress_line.
  ProgressLog(double work_per_item, std::string unit, double interval = 30, std::FILE* out = stderr);
  /// Records the state and writes a line when one is due.
  void update(int64_t done, int64_t total, double seconds);
  /// Writes the final line (once) from the last update, when due.
  void finish();
  /// Lines written so far, the final one included.
  int lines() const { return written_; }

private:
  double work_per_item_;
  std::string unit_;
  ProgressThrottle throttle_;
  std::FILE* out_;
  int64_t done_ = 0, total_ = 0;
  double seconds_ = 0;
  bool updated_ = false, finished_ = false;
  int written_ = 0;
};

} // namespace vs
