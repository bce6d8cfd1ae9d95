#include "io/auto_h5.hpp"

#include <numeric>

namespace vs {

namespace {
std::vector<double> as_doubles(const auto& v) {
  return std::vector<double>(v.begin(), v.end());
}
} // namespace

void write_mode_selection(H5Writer& w, const ModeSelection& s) {
  const std::string g = "/modes_auto";
  w.set_int_attr(g, "chosen", s.chosen);
  w.set_int_attr(g, "reference", s.reference);
  w.set_double_attr(g, "tol", s.tol);
  w.set_int_attr(g, "converged", s.converged);
  w.set_double_attr(g, "seconds", s.seconds);
  w.set_string_attr(g, "metric",
                    "max over used pilot lanes of |peak I*(N) - peak I*(reference)| / max peak I*(reference)");
  w.set_doubles_attr(g, "candidates", as_doubles(s.candidates));
  w.set_doubles_attr(g, "error", s.error);
  w.set_doubles_attr(g, "worst_omega", s.worst_omega);
  w.set_doubles_attr(g, "top_omega_state0", s.top_omega0);
  w.set_doubles_attr(g, "top_omega_state1", s.top_omega1);
  w.set_doubles_attr(g, "pilot_omega", s.pilot_omega);
  w.set_doubles_attr(g, "pilot_used", as_doubles(s.pilot_used));
  w.set_doubles_attr(g, "pilot_peak", s.pilot_peak);
}

void write_precision_selection(H5Writer& w, const PrecisionSelection& s) {
  w.write_vector("/precision_used", std::span<const int32_t>(s.lane_float));
  const std::string g = "/precision_auto";
  w.write_vector(g + "/sample_lane", std::span<const int64_t>(s.sample_lane));
  w.write_vector(g + "/sample_error", std::span<const double>(s.sample_error));
  w.write_vector(g + "/block_float", std::span<const int32_t>(s.block_float));
  w.set_double_attr(g, "accuracy", s.accuracy);
  w.set_double_attr(g, "margin", s.margin);
  w.set_int_attr(g, "block", s.block);
  w.set_int_attr(g, "blocks", static_cast<int64_t>(s.block_float.size()));
  w.set_int_attr(g, "blocks_float", std::accumulate(s.block_float.begin(), s.block_float.end(), int64_t{0}));
  w.set_int_attr(g, "blocks_forced", s.blocks_forced);
}

PrecisionSelection read_precision_selection(const H5Reader& f) {
  const std::string g = "/precision_auto";
  PrecisionSelection s;
  s.lane_float = f.read_vector<int32_t>("/precision_used");
  s.sample_lane = f.read_vector<int64_t>(g + "/sample_lane");
  s.sample_error = f.read_vector<double>(g + "/sample_error");
  s.block_float = f.read_vector<int32_t>(g + "/block_float");
  s.accuracy = f.read_double_attr(g, "accuracy");
  s.margin = f.read_double_attr(g, "margin");
  s.block = static_cast<int>(f.read_int_attr(g, "block"));
  s.blocks_forced = f.read_int_attr(g, "blocks_forced");
  return s;
}

} // namespace vs
