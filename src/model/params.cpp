// The built-in parameter presets.
#include "model/params.hpp"

namespace vs {

Params paper2007() {
  Params p;
  p.beam1 = Beam{.E = 69e9, .rho = 2690, .b = 2.54e-2, .h = 3.02e-3, .L = 6.35e-2};
  p.beam2 = p.beam1;
  p.body = Body{.Lm = 2.54e-2, .m = 3.30e-2, .J = 2.786e-6};
  p.contact = Contact{.k = 1.33e6, .a = 1.27e-2, .c = 0};
  p.damping = Damping{.xi0 = 0.01, .xi1 = 0.01};
  p.excitation = Excitation{.kind = AmplitudeKind::Acceleration, .value = 9.81};
  p.modes = 8;
  return p;
}

std::vector<std::string> preset_names() {
  return {"paper2007"};
}

} // namespace vs
