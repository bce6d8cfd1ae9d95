#include "io/modes_json.hpp"

#include "model/excited_modes.hpp"

#include <nlohmann/json.hpp>

#include <vector>

namespace vs {

namespace {

// v scaled by `scale`, element by element.
std::vector<double> scaled(const std::vector<double>& v, double scale) {
  std::vector<double> out(v.size());
  for (size_t i = 0; i < v.size(); ++i) out[i] = v[i] * scale;
  return out;
}

} // namespace

std::string modes_json(const ModeSet& ms) {
  const ModeSubset keep = excited_modes(ms.modal());
  nlohmann::ordered_json j = {
      {"omega1_rad_s", ms.omega1}, {"k_b", ms.k_b}, {"L", ms.params.total_length()}, {"modes", ms.params.modes}};
  nlohmann::ordered_json states = nlohmann::ordered_json::array();
  for (int s = 0; s < 2; ++s) {
    const StateModes& st = ms.state[s];
    std::vector<bool> excited(ms.params.modes, false); // false: a sweep leaves the mode out (model/excited_modes.hpp)
    for (int i : keep.keep[s]) excited[i] = true;
    states.push_back({{"omega_star", scaled(st.omega, 1 / ms.omega1)},
                      {"omega_rad_s", st.omega},
                      {"gamma", st.gamma},
                      {"psi", st.psi},
                      {"excited", excited},
                      {"orthonormality_error", ms.orthonormality_error(s)}});
  }
  j["states"] = std::move(states);
  nlohmann::ordered_json t01 = nlohmann::ordered_json::array();
  for (int p = 0; p < ms.T01.rows(); ++p) {
    std::vector<double> row(ms.T01.cols());
    for (int q = 0; q < ms.T01.cols(); ++q) row[q] = ms.T01(p, q);
    t01.push_back(row);
  }
  j["T01"] = std::move(t01);
  return j.dump();
}

} // namespace vs
