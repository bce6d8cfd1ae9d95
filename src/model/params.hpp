// Typed parameter set of the beam-rigid body-contact model (SI units throughout).
#pragma once

#include <string>
#include <vector>

namespace vs {

/// One Euler-Bernoulli beam segment of rectangular cross-section.
struct Beam {
  double E = 0, rho = 0, b = 0, h = 0, L = 0;
  double area() const { return b * h; }                 ///< A = b h
  double inertia() const { return b * h * h * h / 12; } ///< I = b h^3 / 12
  double EI() const { return E * inertia(); }           ///< flexural rigidity
  double rhoA() const { return rho * area(); }          ///< mass per unit length
};

/// The rigid body between the beams.
struct Body {
  double Lm = 0, m = 0, J = 0;
};

/// The contact spring: stiffness k, location a from the body's beam-1 end, clearance c.
struct Contact {
  double k = 0, a = 0, c = 0;
};

/// Modal damping ratio per contact state.
struct Damping {
  double xi0 = 0, xi1 = 0;
};

/// How the base excitation amplitude is held constant across a sweep.
enum class AmplitudeKind { Acceleration, Displacement };

/// Base excitation amplitude: acceleration A = e0 omega^2 (m/s^2) or displacement e0 (m).
struct Excitation {
  AmplitudeKind kind = AmplitudeKind::Acceleration;
  double value = 0;
};

/// The whole model: both beams, the body, contact, damping, excitation and modes per state.
struct Params {
  Beam beam1, beam2;
  Body body;
  Contact contact;
  Damping damping;
  Excitation excitation;
  int modes = 0;

  double total_length() const { return beam1.L + body.Lm + beam2.L; } ///< L = L1 + Lm + L2
  double contact_offset() const { return contact.a - body.Lm / 2; }   ///< d = a - Lm/2
};

/// Largest number of modes per state the modal solver is verified for.
inline constexpr int kMaxModes = 100;

/// Table 1 of Ervin & Wickert (2007) with MODEL.md's corrections (J = 2.786e-6, k = 1.33e6, xi = 1%/1%, N = 8).
Params paper2007();

/// The names of the built-in presets.
std::vector<std::string> preset_names();

} // namespace vs
