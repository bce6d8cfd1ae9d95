#include "sweep/band_report.hpp"

#include <algorithm>
#include <array>
#include <cstdarg>
#include <cstdio>
#include <numeric>

namespace vs {

namespace {

constexpr int kClasses = kLabelFailed + 1; ///< label codes 0 .. kLabelFailed; any other code counts as "other"
constexpr size_t kWidest = 10;             ///< bands listed in the summary

/// printf into a std::string (arguments checked as printf's).
[[gnu::format(printf, 1, 2)]] std::string format(const char* fmt, ...) {
  std::va_list args, again;
  va_start(args, fmt);
  va_copy(again, args);
  const int n = std::vsnprintf(nullptr, 0, fmt, args);
  va_end(args);
  std::string s(n > 0 ? static_cast<size_t>(n) : 0, '\0');
  if (n > 0) std::vsnprintf(s.data(), s.size() + 1, fmt, again);
  va_end(again);
  return s;
}

/// The header and one line per band, as print_bands wrote them.
std::string table_header() {
  return format("%12s %12s %7s  %s\n", "omega* from", "to", "lanes", "response");
}
std::string table_row(const Band& b) {
  return format("%12.6f %12.6f %7d  %s\n", b.omega_lo, b.omega_hi, b.lanes, b.label.c_str());
}

/// "60.0%" of lanes in `part` of `whole`.
std::string share(int64_t part, int64_t whole) {
  return whole > 0 ? format("%.1f%%", 100.0 * static_cast<double>(part) / static_cast<double>(whole)) : "-";
}

} // namespace

std::string label_class_text(int32_t code) {
  switch (code) {
  case kLabelNoContact: return "no contact (P-n)";
  case kLabelHarmonic: return "harmonic (P-n, 1 impact)";
  case kLabelFractional: return "fractional harmonic (P-m, m-1 impacts)";
  case kLabelPeriodic: return "other periodic (P-p, q impacts)";
  case kLabelQuasiPeriodic: return "quasi-periodic";
  case kLabelChaotic: return "chaotic";
  case kLabelUnresolved: return "unresolved";
  case kLabelFailed: return "failed";
  default: return "other (unknown label code)";
  }
}

std::string band_report(const std::vector<Band>& bands, int64_t lanes, const std::string& file, bool full) {
  std::string out;
  if (full) {
    out = table_header();
    for (const Band& b : bands) out += table_row(b);
    return out;
  }
  // Per class: lanes and bands.
  std::array<int64_t, kClasses + 1> class_lanes{}, class_bands{};
  int64_t in_bands = 0;
  double lo = 0, hi = 0;
  for (size_t i = 0; i < bands.size(); ++i) {
    const Band& b = bands[i];
    const int c = b.label_code >= 0 && b.label_code < kClasses ? b.label_code : kClasses;
    class_lanes[c] += b.lanes;
    ++class_bands[c];
    in_bands += b.lanes;
    lo = i == 0 ? std::min(b.omega_lo, b.omega_hi) : std::min({lo, b.omega_lo, b.omega_hi});
    hi = i == 0 ? std::max(b.omega_lo, b.omega_hi) : std::max({hi, b.omega_lo, b.omega_hi});
  }
  if (bands.empty()) return format("%lld lanes, no bands\n", static_cast<long long>(lanes));
  out +=
      format("%lld lanes in %zu bands over omega* %.6f to %.6f\n", static_cast<long long>(lanes), bands.size(), lo, hi);
  int width = 5;
  for (int c = 0; c <= kClasses; ++c)
    if (class_bands[c]) width = std::max(width, static_cast<int>(label_class_text(c).size()));
  const std::string rest_name = "not in any band";
  if (in_bands < lanes) width = std::max(width, static_cast<int>(rest_name.size()));
  out += format("%-*s %9s %7s %7s\n", width, "class", "lanes", "share", "bands");
  for (int c = 0; c <= kClasses; ++c)
    if (class_bands[c])
      out +=
          format("%-*s %9lld %7s %7lld\n", width, label_class_text(c).c_str(), static_cast<long long>(class_lanes[c]),
                 share(class_lanes[c], lanes).c_str(), static_cast<long long>(class_bands[c]));
  if (in_bands < lanes)
    out += format("%-*s %9lld %7s %7s\n", width, rest_name.c_str(), static_cast<long long>(lanes - in_bands),
                  share(lanes - in_bands, lanes).c_str(), "-");
  else if (in_bands > lanes)
    out += format("(the bands hold %lld lanes, more than the sweep's %lld)\n", static_cast<long long>(in_bands),
                  static_cast<long long>(lanes));
  // The widest bands: most lanes first (the earlier band on a tie), then listed in frequency order.
  std::vector<size_t> order(bands.size());
  std::iota(order.begin(), order.end(), size_t{0});
  const size_t shown = std::min(kWidest, bands.size());
  std::partial_sort(
      order.begin(), order.begin() + static_cast<std::ptrdiff_t>(shown), order.end(),
      [&](size_t a, size_t b) { return bands[a].lanes != bands[b].lanes ? bands[a].lanes > bands[b].lanes : a < b; });
  order.resize(shown);
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    return bands[a].omega_lo != bands[b].omega_lo ? bands[a].omega_lo < bands[b].omega_lo : a < b;
  });
  out += shown == bands.size() ? format("all %zu bands, in frequency order:\n", shown)
                               : format("the %zu widest of %zu bands, in frequency order:\n", shown, bands.size());
  out += table_header();
  for (size_t i : order) out += table_row(bands[i]);
  out += format("full table (%zu bands): /bands in %s (--bands prints it)\n", bands.size(), file.c_str());
  return out;
}

} // namespace vs
