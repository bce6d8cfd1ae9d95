#include "cli/terminal.hpp"

#include <csignal>
#include <cstdio>
#include <unistd.h>

namespace vs::cli {

namespace {
std::atomic<bool> g_stop{false};
volatile std::sig_atomic_t g_signal = 0;

extern "C" void on_stop_signal(int sig) {
  g_signal = sig;
  g_stop.store(true);
}
} // namespace

std::atomic<bool>& stop_requested() {
  return g_stop;
}

int stop_signal() {
  return g_signal;
}

void install_stop_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

ProgressBar::ProgressBar(bool quiet, double work_per_item, const char* unit, double log_interval, std::FILE* out)
    : active_(!quiet && isatty(fileno(out))), log_(!quiet && !active_), work_per_item_(work_per_item), unit_(unit),
      out_(out), plain_(work_per_item, unit, log_interval, out) {}

void ProgressBar::update(int64_t done, int64_t total, double seconds) {
  if (log_) plain_.update(done, total, seconds);
  if (!active_ || total <= 0 || (done < total && drawn_ >= 0 && seconds - drawn_ < 0.1)) return;
  drawn_ = seconds;
  constexpr int kWidth = 30;
  const double frac = static_cast<double>(done) / static_cast<double>(total);
  const int filled = static_cast<int>(frac * kWidth);
  char bar[kWidth + 1];
  for (int i = 0; i < kWidth; ++i) bar[i] = i < filled ? '#' : '.';
  bar[kWidth] = 0;
  const double rate = seconds > 0 ? static_cast<double>(done) * work_per_item_ / seconds : 0;
  const double eta = done > 0 ? seconds * static_cast<double>(total - done) / static_cast<double>(done) : 0;
  std::fprintf(out_, "\r[%s] %5.1f%% %lld/%lld lanes  %.3g %s/s  ETA %.0f s   ", bar, 100 * frac,
               static_cast<long long>(done), static_cast<long long>(total), rate, unit_, eta);
  std::fflush(out_);
}

void ProgressBar::finish() {
  if (active_) std::fprintf(out_, "\n");
  if (log_) plain_.finish();
}

} // namespace vs::cli
