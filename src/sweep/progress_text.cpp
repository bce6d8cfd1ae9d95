#include "sweep/progress_text.hpp"

#include <cmath>
#include <utility>

namespace vs {

namespace {

/// "12288/100000 lanes (12.2%) in 30 s, 4.1e+05 lane-periods/s": the part every line shares.
std::string counts_text(int64_t done, int64_t total, double seconds, double work_per_item, const std::string& unit) {
  // Rounded down, so that 99999 of 100000 reads 99.9% and only a finished run reads 100.0%.
  const double percent =
      total > 0 ? std::floor(1000.0 * static_cast<double>(done) / static_cast<double>(total)) / 10 : 0;
  char buf[160];
  std::snprintf(buf, sizeof buf, "%lld/%lld lanes (%.1f%%) in %s, ", static_cast<long long>(done),
                static_cast<long long>(total), percent, duration_text(seconds).c_str());
  std::string s = buf;
  if (seconds > 0) {
    std::snprintf(buf, sizeof buf, "%.3g %s/s", static_cast<double>(done) * work_per_item / seconds, unit.c_str());
    s += buf;
  } else {
    s += "rate unknown";
  }
  return s;
}

} // namespace

std::string duration_text(double seconds) {
  const long long s = seconds > 0 ? std::llround(seconds) : 0;
  char buf[64];
  if (s < 60)
    std::snprintf(buf, sizeof buf, "%lld s", s);
  else if (s < 3600)
    std::snprintf(buf, sizeof buf, "%lld min %lld s", s / 60, s % 60);
  else
    std::snprintf(buf, sizeof buf, "%lld h %lld min", s / 3600, s % 3600 / 60);
  return buf;
}

std::string progress_line(int64_t done, int64_t total, double seconds, double work_per_item, const std::string& unit) {
  std::string s = counts_text(done, total, seconds, work_per_item, unit) + ", ETA ";
  if (done >= total) return s + "0 s";
  if (done <= 0 || seconds <= 0) return s + "unknown";
  // The mean rate so far, rounded up: a run with lanes left never reads "ETA 0 s".
  return s + duration_text(std::ceil(seconds * static_cast<double>(total - done) / static_cast<double>(done)));
}

std::string progress_final_line(int64_t done, int64_t total, double seconds, double work_per_item,
                                const std::string& unit) {
  return counts_text(done, total, seconds, work_per_item, unit) + (done >= total ? ", done" : ", stopped");
}

bool ProgressThrottle::due(int64_t done, int64_t total, double seconds) {
  if (done >= total || seconds < next_) return false;
  next_ = seconds + interval_;
  ++lines_;
  return true;
}

ProgressLog::ProgressLog(double work_per_item, std::string unit, double interval, std::FILE* out)
    : work_per_item_(work_per_item), unit_(std::move(unit)), throttle_(interval), out_(out) {}

void ProgressLog::update(int64_t done, int64_t total, double seconds) {
  done_ = done;
  total_ = total;
  seconds_ = seconds;
  updated_ = true;
  if (total <= 0 || !throttle_.due(done, total, seconds)) return;
  std::fprintf(out_, "progress: %s\n", progress_line(done, total, seconds, work_per_item_, unit_).c_str());
  std::fflush(out_);
  ++written_;
}

void ProgressLog::finish() {
  if (finished_ || !updated_ || total_ <= 0 || !throttle_.final_due(seconds_)) return;
  finished_ = true;
  std::fprintf(out_, "progress: %s\n", progress_final_line(done_, total_, seconds_, work_per_item_, unit_).c_str());
  std::fflush(out_);
  ++written_;
}

} // namespace vs
