#include "cli/provenance.hpp"

#include <cctype>
#include <cstdio>
#include <ctime>
#include <unistd.h>

namespace vs::cli {

namespace {
std::string g_command_line;

// A word as the shell reads it back: bare when safe, else in single quotes.
std::string quoted(const std::string& w) {
  bool safe = !w.empty();
  for (char c : w)
    safe &= std::isalnum(static_cast<unsigned char>(c)) || std::string("-_./:=,+@%").find(c) != std::string::npos;
  if (safe) return w;
  std::string q = "'";
  for (char c : w) {
    if (c == '\'')
      q += "'\\''";
    else
      q += c;
  }
  return q + "'";
}
} // namespace

void set_command_line(int argc, char** argv) {
  g_command_line.clear();
  for (int i = 0; i < argc; ++i) {
    if (i) g_command_line += ' ';
    g_command_line += quoted(argv[i]);
  }
}

const std::string& command_line() {
  return g_command_line;
}

std::vector<std::pair<std::string, std::string>> provenance(double seconds, bool resumed,
                                                            const std::vector<double>& rank_busy) {
  char host[256] = {};
  gethostname(host, sizeof host - 1);
  const std::time_t now = std::time(nullptr);
  char when[32] = {};
  std::strftime(when, sizeof when, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  char secs[32];
  std::snprintf(secs, sizeof secs, "%.3f", seconds);
  std::vector<std::pair<std::string, std::string>> attrs = {{"command_line", g_command_line},
                                                            {"host", host},
                                                            {"finished_utc", when},
                                                            {"seconds", secs},
                                                            {"resumed", resumed ? "1" : "0"}};
  if (!rank_busy.empty()) {
    std::string busy;
    for (double b : rank_busy) {
      if (!busy.empty()) busy += ' ';
      busy += std::to_string(b);
    }
    attrs.emplace_back("ranks", std::to_string(rank_busy.size()));
    attrs.emplace_back("rank_busy_seconds", busy);
  }
  return attrs;
}

} // namespace vs::cli
