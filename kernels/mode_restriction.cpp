#include "kernels/mode_restriction.hpp"

namespace vs {

bool starts_rest_outside(const std::vector<LaneStart>* starts, const ModeSubset& keep, int N) {
  if (!starts) return true;
  for (const LaneStart& st : *starts) {
    const std::vector<int>& k = keep.keep[st.state != 0];
    for (int i = 0, j = 0; i < N; ++i) {
      if (j < static_cast<int>(k.size()) && k[j] == i) {
        ++j;
        continue;
      }
      if (st.eta[i] != 0 || st.eta_dot[i] != 0) return false;
    }
  }
  return true;
}

std::vector<LaneStart> restrict_starts(const std::vector<LaneStart>& starts, const ModeSubset& keep) {
  std::vector<LaneStart> r(starts.size());
  for (size_t l = 0; l < starts.size(); ++l) {
    r[l].state = starts[l].state;
    for (int i : keep.keep[starts[l].state != 0])
      r[l].eta.push_back(starts[l].eta[i]), r[l].eta_dot.push_back(starts[l].eta_dot[i]);
  }
  return r;
}

void expand_results(LaneResults& r, const ModeSubset& keep, int N, const KernelConfig& cfg) {
  const int n = static_cast<int>(r.status.size()), m = static_cast<int>(keep.keep[0].size()), ns = cfg.strobe;
  auto widen = [&](const std::vector<double>& src, int rows, int width, const std::vector<int32_t>& state) {
    std::vector<double> dst(static_cast<size_t>(rows) * width / m * N, 0);
    const int per = width / m; // 1: eta only; 2: eta then eta'
    for (int row = 0; row < rows; ++row) {
      const std::vector<int>& k = keep.keep[state[row] != 0];
      for (int h = 0; h < per; ++h)
        for (int i = 0; i < m; ++i)
          dst[(static_cast<size_t>(row) * per + h) * N + k[i]] = src[(static_cast<size_t>(row) * per + h) * m + i];
    }
    return dst;
  };
  r.final_eta = widen(r.final_eta, n, m, r.final_state);
  r.final_eta_dot = widen(r.final_eta_dot, n, m, r.final_state);
  r.strobe = widen(r.strobe, n * ns, 2 * m, r.strobe_state);
}

} // namespace vs
