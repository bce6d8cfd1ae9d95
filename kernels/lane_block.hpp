// Structure-of-arrays state and per-lane tables of one block of lanes (one SIMD batch wide).
#pragma once

#include "kernels/kernel_api.hpp"
#include "kernels/kernel_model.hpp"
#include "kernels/lane_view.hpp"

#include <xsimd/xsimd.hpp>

#include <cstdint>
#include <vector>

namespace vs::kernel {

/// 64-byte aligned storage for unit-stride batch loads.
template <class T> using aligned_vector = std::vector<T, xsimd::aligned_allocator<T, 64>>;

/// One state switch: time t*, and the state entered (1: contact begins, 0: release).
struct SwitchRecord {
  double time_star;
  int to;
};

/// W lanes; arrays indexed [mode][lane] (or [entry][mode][lane]) so a batch loads W consecutive lanes.
template <class T> struct LaneBlock {
  int W = 0, n = 0;
  // Homogeneous modal state x, x' (deviation from the particular solution), double-buffered: step reads A, writes B.
  aligned_vector<T> xa, va, xb, vb;
  // Step propagator of the current state (p11, p12, p21, p22) and its contact influences.
  aligned_vector<T> phi_cur, psi_cur;
  // Per state: step propagator, particular solution P sin + Q cos + eta_c, modal force amplitude F.
  aligned_vector<T> phi[2], P[2], Q[2], eta_c[2], F[2];
  // Per state, per mode: constants of the exact propagator over any interval (zeta w, w_d, zeta w / w_d, 1 / w_d,
  // w^2 / w_d, 2 zeta w, w^2).
  aligned_vector<T> zw[2], wd[2], zw_wd[2], inv_wd[2], w2_wd[2], two_zw[2], w2[2];
  // Tangent vectors [j][mode][lane], double-buffered like x; scratch for the event code of one lane.
  int nt = 0;
  aligned_vector<T> txa, tva, txb, tvb;
  std::vector<T> tx_scratch, tv_scratch;
  // Per lane, current state: gap = psi.x + gs sin + gc cos + g0; f = sigma g must stay < 0.
  aligned_vector<T> gs_cur, gc_cur, g0_cur, sigma_cur, margin, fprev, curvature, jerk;
  aligned_vector<T> noise;    ///< rounding level of f: crossings by less than this are not events
  aligned_vector<T> approach; ///< smallest |g| at a turning point without a switch, over the record (grazing)
  // Per lane, per state.
  aligned_vector<T> gs[2], gc[2], g0[2], xi[2];
  // Per lane scalars.
  aligned_vector<T> omega, h;
  std::vector<double> h_exact; ///< step in double for event times
  std::vector<int32_t> state, status, count;
  std::vector<int64_t> switches;
  // Open contact: start time, period index, forcing phase and q = sum psi (x' + 2 xi w x) / w^2 at its start.
  std::vector<double> tau_in;
  std::vector<int32_t> period_in;
  aligned_vector<T> sin_in, cos_in, q_in;
  std::vector<ImpactRecord> impacts; ///< lane l: [l * capacity, l * capacity + count[l])
  int capacity = 0;
  // Analysis: Lyapunov block sums, stroboscopic ring, final state.
  int periods = 0, transient = 0, record = 0, strobe = 0;
  std::vector<double> lyap_blocks;        ///< [block][lane] sum of log growth
  std::vector<double> strobe_ring;        ///< [lane][k][2N], k = period boundary modulo strobe
  std::vector<int32_t> strobe_ring_state; ///< [lane][k]
  SwitchHook on_switch = nullptr;         ///< if set, called on every switch of lane 0 (traces)
  ExpSincosFn<T> exp_sincos = nullptr;    ///< the batch exp/sincos of the event code (null: the SSE2 reference)
  void* switch_ctx = nullptr;
  aligned_vector<T> event_scratch; ///< buffers of the batch event handler (kernels/batch_events.hpp)
  int64_t batch_calls = 0;         ///< calls of the batch event handler since init (diagnostic)
  double safety = 1;               ///< KernelConfig::safety
  double resolution = 0;           ///< KernelConfig::graze_resolution
  double root_tolerance = 0;       ///< KernelConfig::root_tolerance

  /// Number of Lyapunov blocks of the record.
  static constexpr int kLyapunovBlocks = LaneView<T>::kLyapunovBlocks;

  /// Sets up W lanes from `lanes[0, valid)` (and their starts, if given); lanes beyond `valid` repeat the last.
  /// Without `impacts`, the impact records are not allocated (the GPU keeps them on the device).
  void init(const KernelModel<T>& km, const LaneSpec* lanes, const LaneStart* starts, int valid, int width,
            const KernelConfig& cfg, bool impacts = true);

  /// Raw-pointer view of every array, what the shared per-lane code operates on (invalidated by init and swaps).
  LaneView<T> view();

  /// Work at the boundary before period m for every lane (kernels/lane_state.hpp); refresh: the detector bound too.
  void period_boundary(const KernelModel<T>& km, int m, bool flip, bool refresh = true);

  const T* x_written(bool flip) const { return flip ? xa.data() : xb.data(); } ///< state after a step
  const T* v_written(bool flip) const { return flip ? va.data() : vb.data(); }
};

} // namespace vs::kernel
