#include "sweep/multistart.hpp"

#include <cmath>

namespace vs {

namespace {

uint64_t splitmix64(uint64_t& s) {
  uint64_t z = (s += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

double uniform(uint64_t& s) {
  return static_cast<double>(splitmix64(s) >> 11) * 0x1.0p-53 * 2 - 1;
}

// Distance between two stroboscopic states in the energy-like norm of state s.
double distance(const ModalModel& m, int s, const double* a, const double* b) {
  const int n = m.modes;
  double sum = 0;
  for (int i = 0; i < n; ++i) {
    const double w = m.state[s].omega[i] / m.omega1, d = a[i] - b[i], dv = a[n + i] - b[n + i];
    sum += w * w * d * d + dv * dv;
  }
  return std::sqrt(sum);
}

bool same_attractor(const ModalModel& m, const LaneResults& r, const std::vector<LaneAnalysis>& a, int x, int y,
                    int strobe, double tol) {
  if (a[x].label_code != a[y].label_code || a[x].period != a[y].period) return false;
  const int p = a[x].period, n2 = 2 * m.modes;
  if (p == 0) return true; // non-periodic classes are not told apart
  const double* zx = r.strobe.data() + (static_cast<size_t>(x) * strobe + strobe - 1) * n2;
  const int sx = r.strobe_state[static_cast<size_t>(x) * strobe + strobe - 1];
  const std::vector<double> zero(n2, 0.0);
  const double scale = distance(m, sx, zx, zero.data());
  for (int shift = 0; shift < p; ++shift) { // x's last state against each state of y's last cycle
    const int k = strobe - 1 - shift;
    const double* zy = r.strobe.data() + (static_cast<size_t>(y) * strobe + k) * n2;
    if (r.strobe_state[static_cast<size_t>(y) * strobe + k] == sx && distance(m, sx, zx, zy) <= tol * scale)
      return true;
  }
  return false;
}

} // namespace

LaneStart random_start(const ModalModel& model, const LaneSpec& lane, uint64_t seed, int64_t index, int k,
                       double spread) {
  const int n = model.modes;
  LaneStart s;
  s.eta.assign(n, 0);
  s.eta_dot.assign(n, 0);
  s.state = lane.c >= 0 ? 0 : 1;
  if (k == 0) return s;
  uint64_t state = seed ^ (static_cast<uint64_t>(index) * 0x100000001b3ULL) ^ (static_cast<uint64_t>(k) << 40);
  const double Om = lane.omega_star;
  double g = lane.c;
  for (int i = 0; i < n; ++i) {
    const double w = model.state[0].omega[i] / model.omega1, z = lane.xi0;
    const double F = model.state[0].gamma[i] * lane.accel / (model.omega1 * model.omega1);
    const double amp = std::abs(F) / std::hypot(w * w - Om * Om, 2 * z * w * Om);
    s.eta[i] = spread * amp * uniform(state);
    s.eta_dot[i] = spread * amp * w * uniform(state);
    g += model.state[0].psi[i] * s.eta[i];
  }
  if (g < 0) { // a penetrating start is in contact: express it in the S1 basis
    const Eigen::Map<const Eigen::VectorXd> e(s.eta.data(), n), ed(s.eta_dot.data(), n);
    const Eigen::VectorXd e1 = model.T01 * e, ed1 = model.T01 * ed;
    s.eta.assign(e1.data(), e1.data() + n);
    s.eta_dot.assign(ed1.data(), ed1.data() + n);
    s.state = 1;
  }
  return s;
}

MultiStart group_attractors(const ModalModel& model, const LaneResults& run, const std::vector<LaneAnalysis>& a,
                            const std::vector<std::vector<int>>& groups, int strobe, const AnalysisConfig& cfg) {
  MultiStart ms;
  ms.attractor.assign(a.size(), 0);
  ms.basin_fraction.assign(a.size(), 0);
  const double tol = std::max(100 * cfg.period_tol, 1e-6);
  for (const std::vector<int>& g : groups) {
    std::vector<int> reps; // first lane of each attractor
    for (int l : g) {
      int id = -1;
      for (size_t r = 0; r < reps.size() && id < 0; ++r)
        if (same_attractor(model, run, a, reps[r], l, strobe, tol)) id = static_cast<int>(r);
      if (id < 0) {
        id = static_cast<int>(reps.size());
        reps.push_back(l);
      }
      ms.attractor[l] = id;
    }
    ms.attractor_count.push_back(static_cast<int32_t>(reps.size()));
    for (int l : g) {
      int same = 0;
      for (int j : g) same += ms.attractor[j] == ms.attractor[l];
      ms.basin_fraction[l] = static_cast<double>(same) / static_cast<double>(g.size());
    }
  }
  return ms;
}

} // namespace vs
