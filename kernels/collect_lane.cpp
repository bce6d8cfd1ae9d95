#include "kernels/collect_lane.hpp"

#include "kernels/lane_state.hpp"
#include "model/params.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace vs::kernel {

void size_results(LaneResults& out, int n, int N, const KernelConfig& cfg) {
  const int nt = cfg.tangents, ns = cfg.strobe;
  out.status.assign(n, kLaneOk);
  out.switches.assign(n, 0);
  out.final_state.assign(n, 0);
  out.approach.assign(n, 0);
  out.gap_scale.assign(n, 0);
  out.final_eta.assign(static_cast<size_t>(n) * N, 0);
  out.final_eta_dot.assign(static_cast<size_t>(n) * N, 0);
  out.lyapunov.assign(nt == 1 ? n : 0, 0);
  out.lyapunov_err.assign(nt == 1 ? n : 0, 0);
  out.tangent.assign(nt > 1 ? static_cast<size_t>(n) * nt * 2 * N : 0, 0);
  out.strobe.assign(static_cast<size_t>(n) * ns * 2 * N, 0);
  out.strobe_state.assign(static_cast<size_t>(n) * ns, 0);
  out.modes_propagated = N;
}

void mark_not_run(LaneResults& out, int from, int N, const KernelConfig& cfg) {
  const int n = static_cast<int>(out.status.size());
  if (from >= n) return;
  const size_t nt = static_cast<size_t>(cfg.tangents), ns = static_cast<size_t>(cfg.strobe), f = from;
  auto zero = [](auto& v, size_t begin) { std::fill(v.begin() + static_cast<std::ptrdiff_t>(begin), v.end(), 0); };
  std::fill(out.status.begin() + from, out.status.end(), kLaneNotRun);
  zero(out.switches, f);
  zero(out.final_state, f);
  zero(out.approach, f);
  zero(out.gap_scale, f);
  zero(out.final_eta, f * N);
  zero(out.final_eta_dot, f * N);
  if (nt == 1) zero(out.lyapunov, f), zero(out.lyapunov_err, f);
  if (nt > 1) zero(out.tangent, f * nt * 2 * N);
  zero(out.strobe, f * ns * 2 * N);
  zero(out.strobe_state, f * ns);
}

template <class T>
void collect_lane(LaneBlock<T>& b, int l, int dst, int N, const KernelConfig& cfg, LaneResults& out) {
  const int W = b.W, nt = cfg.tangents, ns = cfg.strobe;
  out.status[dst] = b.status[l];
  out.switches[dst] = b.switches[l];
  out.final_state[dst] = b.state[l];
  out.approach[dst] = static_cast<double>(b.approach[l]);
  out.gap_scale[dst] = std::hypot(static_cast<double>(b.gs[0][l]), static_cast<double>(b.gc[0][l]));
  T eta[kMaxModes], etad[kMaxModes];
  physical(b.view(), l, b.xa.data() + l, b.va.data() + l, T(0), T(1), eta, etad);
  for (int i = 0; i < N; ++i) {
    out.final_eta[static_cast<size_t>(dst) * N + i] = eta[i];
    out.final_eta_dot[static_cast<size_t>(dst) * N + i] = etad[i];
  }
  if (nt == 1) {
    constexpr int nb = LaneBlock<T>::kLyapunovBlocks;
    const double T_star = 2 * std::numbers::pi / static_cast<double>(b.omega[l]);
    double sum = 0, blocks[nb];
    int used = 0;
    for (int k = 0; k < nb; ++k) {
      // Periods in block k: those m with floor(m * nb / record) == k.
      const int lo = (k * cfg.record + nb - 1) / nb, hi = ((k + 1) * cfg.record + nb - 1) / nb;
      sum += b.lyap_blocks[static_cast<size_t>(k) * W + l];
      if (hi > lo) blocks[used++] = b.lyap_blocks[static_cast<size_t>(k) * W + l] / ((hi - lo) * T_star);
    }
    const double mean = sum / (cfg.record * T_star);
    double var = 0;
    for (int k = 0; k < used; ++k) var += (blocks[k] - mean) * (blocks[k] - mean);
    out.lyapunov[dst] = mean;
    out.lyapunov_err[dst] = used > 1 ? std::sqrt(var / (used - 1) / used) : 0;
  }
  for (int j = 0; j < (nt > 1 ? nt : 0); ++j)
    for (int i = 0; i < N; ++i) {
      const size_t src = (static_cast<size_t>(j) * N + i) * W + l, row = (static_cast<size_t>(dst) * nt + j) * 2 * N;
      out.tangent[row + i] = b.txa[src];
      out.tangent[row + N + i] = b.tva[src];
    }
  for (int k = 0; k < ns; ++k) { // oldest first: boundaries periods - ns + 1 .. periods
    const int boundary = b.periods - ns + 1 + k, slot = ((boundary % ns) + ns) % ns;
    const double* src = b.strobe_ring.data() + (static_cast<size_t>(l) * ns + slot) * 2 * N;
    std::copy(src, src + 2 * N, out.strobe.begin() + (static_cast<size_t>(dst) * ns + k) * 2 * N);
    out.strobe_state[static_cast<size_t>(dst) * ns + k] = b.strobe_ring_state[static_cast<size_t>(l) * ns + slot];
  }
}

template void collect_lane(LaneBlock<double>&, int, int, int, const KernelConfig&, LaneResults&);
template void collect_lane(LaneBlock<float>&, int, int, int, const KernelConfig&, LaneResults&);
template void collect_lane(LaneBlock<long double>&, int, int, int, const KernelConfig&, LaneResults&);

} // namespace vs::kernel
