#include "model/excited_modes.hpp"

#include <stdexcept>

namespace vs {

ModeSubset excited_modes(const ModalModel& m) {
  const int n = m.modes;
  std::vector<char> kept[2];
  for (int s = 0; s < 2; ++s) {
    kept[s].assign(n, 0);
    for (int i = 0; i < n; ++i) kept[s][i] = m.state[s].gamma[i] != 0 || m.state[s].psi[i] != 0;
  }
  // Close the set under the T-maps: T01 (S0 -> S1) and T10 = T01^T carry a kept mode's state into the other state.
  for (bool grew = true; grew;) {
    grew = false;
    for (int p = 0; p < n; ++p)
      for (int q = 0; q < n; ++q) {
        if (m.T01(p, q) == 0 || kept[0][q] == kept[1][p]) continue;
        kept[0][q] = kept[1][p] = 1;
        grew = true;
      }
  }
  ModeSubset r;
  for (int s = 0; s < 2; ++s)
    for (int i = 0; i < n; ++i)
      if (kept[s][i]) r.keep[s].push_back(i);
  if (r.keep[0].size() != r.keep[1].size())
    for (int s = 0; s < 2; ++s) {
      r.keep[s].resize(n);
      for (int i = 0; i < n; ++i) r.keep[s][i] = i;
    }
  return r;
}

ModalModel restrict_modes(const ModalModel& m, const ModeSubset& s) {
  if (s.keep[0].size() != s.keep[1].size()) throw std::invalid_argument("restrict_modes: unequal counts per state");
  const int n = static_cast<int>(s.keep[0].size());
  ModalModel r = m;
  r.modes = n;
  for (int st = 0; st < 2; ++st) {
    const StateModal& a = m.state[st];
    StateModal& b = r.state[st];
    b = StateModal{};
    for (int i : s.keep[st]) {
      b.omega.push_back(a.omega[i]);
      b.gamma.push_back(a.gamma[i]);
      b.psi.push_back(a.psi[i]);
      b.Y.push_back(a.Y[i]);
      b.Theta.push_back(a.Theta[i]);
    }
  }
  r.T01.resize(n, n);
  for (int p = 0; p < n; ++p)
    for (int q = 0; q < n; ++q) r.T01(p, q) = m.T01(s.keep[1][p], s.keep[0][q]);
  return r;
}

} // namespace vs
