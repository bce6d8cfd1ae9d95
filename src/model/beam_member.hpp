// One clamped beam segment at frequency omega: exact end stiffness, fixed-end mode count and shape coefficients.
#pragma once

#include "model/modes.hpp"
#include "model/params.hpp"

#include <Eigen/Dense>

namespace vs {

/// A beam clamped at s = 0 whose end s = ell moves with (w, dw/ds), vibrating at one frequency.
/// All formulas are written with eps = exp(-beta ell) in place of cosh and sinh, so every
/// quantity is O(1) and stays accurate for any beta ell.
class BeamMember {
public:
  BeamMember(const Beam& beam, double omega);

  /// End stiffness: [shear; moment] = D [w; dw/ds] at s = ell (symmetric 2x2).
  Eigen::Matrix2d end_stiffness() const;

  /// Number of clamped-clamped natural frequencies of the segment strictly below omega (saturating at 2^28).
  int fixed_end_count() const;

  /// Shape W(s) of the segment for end displacement w and end slope theta at s = ell.
  BeamShape shape(double w, double theta) const;

  double lambda() const { return lambda_; } ///< beta ell

private:
  Beam beam_;
  double omega_, beta_, lambda_;
};

} // namespace vs
