#include "io/map_scales.hpp"

namespace vs {

ParamUnits param_units(const std::string& key) {
  struct Entry {
    const char *key, *units, *long_name;
  };
  static const Entry table[] = {
      {"contact.k", "N/m", "contact spring stiffness k"},
      {"contact.kstar", "1", "contact stiffness ratio k* = k / k_b"},
      {"contact.a", "m", "contact location a from the body's beam-1 end"},
      {"contact.c", "m", "clearance c"},
      {"damping.xi0", "1", "modal damping ratio of state S0 (free)"},
      {"damping.xi1", "1", "modal damping ratio of state S1 (in contact)"},
      {"beam1.h", "m", "thickness h of beam 1"},
      {"excitation.accel", "m/s^2", "base acceleration amplitude"},
      {"excitation.disp", "m", "base displacement amplitude"},
  };
  for (const Entry& e : table)
    if (key == e.key) return {e.units, e.long_name};
  return {"", key};
}

void annotate_map_scales(H5Writer& w, const std::string& y_key) {
  w.make_dimension_scale("/x", "x");
  w.set_cf_attrs("/x", "1", "excitation frequency omega* = omega / omega_1");
  w.make_dimension_scale("/y", "y");
  const ParamUnits y = param_units(y_key);
  if (!y.units.empty()) w.set_string_attr("/y", "units", y.units);
  w.set_string_attr("/y", "long_name", y.long_name == y_key ? y_key : y.long_name + " (" + y_key + ")");
  struct Var {
    const char *path, *long_name;
  };
  const Var cells[] = {
      {"/period", "period in excitation periods (0: none up to pmax)"},
      {"/impacts_per_cycle", "impacts per cycle of the period"},
      {"/label_code", "response class (docs/analysis.md)"},
      {"/lyapunov_max", "largest Lyapunov exponent per unit t*"},
      {"/floquet_max", "modulus of the largest Floquet multiplier"},
      {"/impulse_max", "largest recorded impulse I*"},
  };
  for (const Var& v : cells) {
    w.attach_dimension_scale(v.path, "/y", 0);
    w.attach_dimension_scale(v.path, "/x", 1);
    w.set_cf_attrs(v.path, "1", v.long_name);
  }
  w.attach_dimension_scale("/modes_propagated", "/y", 0);
  w.set_cf_attrs("/modes_propagated", "1", "modes per state propagated in the row's analysis");
}

} // namespace vs
