// The modes the excitation can reach: a mode with no forcing, no contact influence and no T-map coupling to the
// other modes stays at rest from a start at rest, so a sweep need not propagate it.
#pragma once

#include "model/modal_model.hpp"

#include <vector>

namespace vs {

/// Indices of the modes kept per state, ascending (a subset of 0 .. N-1).
struct ModeSubset {
  std::vector<int> keep[2];
};

/// The smallest closed set of modes containing every mode with Gamma != 0 or psi != 0: a mode is dropped when its
/// Gamma and psi are exactly 0 and its T01 entries with every kept mode of the other state are exactly 0 (the
/// antisymmetric modes of a mirror-symmetric structure with the stop on its axis). Keeps all N modes of both states
/// when the two states would keep different counts.
ModeSubset excited_modes(const ModalModel& m);

/// `m` restricted to the modes of `s` (which keeps the same count in both states).
ModalModel restrict_modes(const ModalModel& m, const ModeSubset& s);

} // namespace vs
