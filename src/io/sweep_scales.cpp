#include "io/sweep_scales.hpp"

#include "io/map_scales.hpp"

#include <cstddef>
#include <initializer_list>
#include <vector>

namespace vs {

namespace {

// A dataset's name, its CF units (nullptr: none, for strings) and long name.
struct Var {
  const char *path, *units, *long_name;
};

// The datasets with one value per lane.
constexpr Var kPerLane[] = {
    {"/lane_status", "1", "lane status (0 ok; docs/sweep-schema.md)"},
    {"/switches", "1", "state switches over the whole run"},
    {"/period", "1", "period in excitation periods (0: none up to pmax)"},
    {"/impacts_per_cycle", "1", "impacts per cycle of the period"},
    {"/label_code", "1", "response class (docs/analysis.md)"},
    {"/label", nullptr, "response class in words"},
    {"/lyapunov_max", "1", "largest Lyapunov exponent per unit t*"},
    {"/lyapunov_err", "1", "standard error of the Benettin estimate"},
    {"/lyapunov_benettin", "1", "Benettin estimate of the largest Lyapunov exponent per unit t*"},
    {"/floquet_max", "1", "modulus of the largest Floquet multiplier"},
    {"/floquet_arg", "rad", "argument of the largest Floquet multiplier"},
    {"/bifurcation_flag", "1", "1 flip, 2 fold"},
    {"/graze_approach", "1", "closest approach of the gap to zero without a switch, over the linear gap amplitude"},
    {"/grazing_flag", "1", "1 if the lane grazes"},
    {"/precision_used", "1", "1: computed in float, 0: in double"},
    {"/lanes/chain_index", "1", "chain value index c of the lane"},
    {"/lanes/start_index", "1", "start index k of the lane"},
    {"/lanes/frequency_index", "1", "frequency index i of the lane"},
    {"/starts/attractor", "1", "attractor of the lane within its (chain, frequency) group"},
    {"/starts/basin_fraction", "1", "share of the group's starts that reach the lane's attractor"},
};

// Sets the CF attributes of v.
void describe(H5Writer& w, const Var& v) {
  if (v.units)
    w.set_cf_attrs(v.path, v.units, v.long_name);
  else
    w.set_string_attr(v.path, "long_name", v.long_name);
}

// Attaches the datasets of vars that exist to axis 0 of a new dimension at dim: of the given length, or (length < 0)
// of the first existing dataset's.
void along(H5Writer& w, const std::string& dim, std::ptrdiff_t length, std::initializer_list<Var> vars) {
  for (const Var& v : vars) {
    if (!w.has(v.path)) continue;
    if (!w.has(dim)) {
      const std::vector<std::size_t> shape = w.shape(v.path);
      w.make_dimension(dim, length >= 0 ? static_cast<std::size_t>(length) : shape.empty() ? 0 : shape[0]);
    }
    w.attach_dimension_scale(v.path, dim, 0);
    describe(w, v);
  }
}

} // namespace

void annotate_sweep_scales(H5Writer& w, const SweepScales& s) {
  const std::size_t lanes = s.rows * s.frequencies;
  const Var omega{"/omega_star", "1", "excitation frequency omega* = omega / omega_1"};
  std::string lane_dim = omega.path;
  bool omega_per_lane = false;
  if (s.rows == 1) {
    w.make_dimension_scale(omega.path, "omega_star");
  } else {
    lane_dim = "/lane";
    w.make_dimension(lane_dim, lanes);
    if (w.has(omega.path)) {
      const std::vector<std::size_t> shape = w.shape(omega.path);
      omega_per_lane = !(shape.size() == 1 && shape[0] == s.frequencies && s.frequencies != lanes);
      if (omega_per_lane)
        w.attach_dimension_scale(omega.path, lane_dim, 0);
      else
        w.make_dimension_scale(omega.path, "omega_star");
    }
  }
  if (w.has(omega.path)) describe(w, omega);
  for (const Var& v : kPerLane) {
    if (!w.has(v.path)) continue;
    w.attach_dimension_scale(v.path, lane_dim, 0);
    describe(w, v);
    if (omega_per_lane && std::string(v.path).find('/', 1) == std::string::npos)
      w.set_string_attr(v.path, "coordinates", "omega_star");
  }

  along(w, "/impacts/lane_edge", static_cast<std::ptrdiff_t>(lanes + 1),
        {{"/impacts/offsets", "1", "CSR offsets: lane i's impacts are [offsets[i], offsets[i + 1])"}});
  along(w, "/impacts/impact", -1,
        {{"/impacts/time_star", "1", "start of contact t* from t = 0"},
         {"/impacts/impulse_star", "1", "contact impulse I* = I omega_1 / (k_b L)"},
         {"/impacts/duration_star", "1", "contact duration in t*"}});
  along(w, "/bands/band", -1,
        {{"/bands/omega_lo", "1", "lowest frequency omega* of the band"},
         {"/bands/omega_hi", "1", "highest frequency omega* of the band"},
         {"/bands/label_code", "1", "response class of the band (docs/analysis.md)"},
         {"/bands/period", "1", "period of the band in excitation periods"},
         {"/bands/impacts_per_cycle", "1", "impacts per cycle of the band"},
         {"/bands/lanes", "1", "lanes in the band"},
         {"/bands/label", nullptr, "response class of the band in words"}});
  along(w, "/starts/chain_frequency", -1,
        {{"/starts/attractor_count", "1", "distinct attractors of the (chain, frequency) group c * n + i"}});
  along(w, "/precision_auto/block", -1,
        {{"/precision_auto/sample_lane", "1", "probe lane of the block"},
         {"/precision_auto/sample_error", "1", "float-against-double impulse error of the probe"},
         {"/precision_auto/block_float", "1", "1 if the block ran in float"}});
  if (w.has("/lanes/chain_values")) {
    w.make_dimension_scale("/lanes/chain_values", "chain_values");
    const ParamUnits u = param_units(s.chain_key);
    const std::string name = u.long_name == s.chain_key ? "value of the chain parameter " + s.chain_key
                                                        : u.long_name + " (" + s.chain_key + ")";
    describe(w, {"/lanes/chain_values", u.units.empty() ? nullptr : u.units.c_str(), name.c_str()});
  }
}

} // namespace vs
