// Structure-of-arrays state and per-lane tables of one block of lanes (one SIMD batch wide).
#pragma once

#include "kernels/kernel_api.hpp"
#include "kernels/kernel_model.hpp"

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
  aligned_vector<T> gs_cur, gc_cur, g0_cur, sigma_cur, margin, fprev, curvature;
  aligned_vector<T> noise; ///< rounding level of f: crossings by less than this are not events
  aligned_vector<T> approach; ///< smallest |g| at a turning point without a switch, over the record (grazing)
  // Per lane, per state.
  aligned_vector<T> gs[2], gc[2], g0[2], xi[2];
  // Per lane scalars.
  aligned_vector<T> omega, h;
  std::vector<double> h_exact;  ///< step in double for event times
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
  std::vector<double> lyap_blocks;             ///< [block][lane] sum of log growth
  std::vector<double> strobe_ring;             ///< [lane][k][2N], k = period boundary modulo strobe
  std::vector<int32_t> strobe_ring_state;      ///< [lane][k]
  std::vector<SwitchRecord>* switch_log = nullptr; ///< if set, every switch of lane 0 is appended (traces)
  double safety = 1;        ///< KernelConfig::safety
  double resolution = 0;    ///< KernelConfig::graze_resolution
  double root_tolerance = 0; ///< KernelConfig::root_tolerance

  /// Number of Lyapunov blocks of the record.
  static constexpr int kLyapunovBlocks = 8;

  /// Sets up W lanes from `lanes[0, valid)` (and their starts, if given); lanes beyond `valid` repeat the last.
  void init(const KernelModel<T>& km, const LaneSpec* lanes, const LaneStart* starts, int valid, int width,
            const KernelConfig& cfg);

  /// Work at the boundary before period m (m = periods: the end): Lyapunov renormalization of the period
  /// that ended, stroboscopic sample, detector bound refresh.
  void period_boundary(const KernelModel<T>& km, int m, bool flip);

  /// eta and eta' of lane l at the excitation phase (sin, cos) from its homogeneous state x, v (stride W).
  void physical(int l, const T* x, const T* v, T sp, T cp, T* eta, T* eta_dot) const;

  /// Makes state s the current state of lane l (copies its tables); x, v: the lane's mode 0, then every stride.
  void enter_state(const KernelModel<T>& km, int l, int s, const T* x, const T* v, int stride);

  /// Recomputes lane l's curvature bound and detector margin from its state x, v (mode 0, then every stride).
  void refresh_bound(const KernelModel<T>& km, int l, const T* x, const T* v, int stride);

  const T* x_written(bool flip) const { return flip ? xa.data() : xb.data(); } ///< state after a step
  const T* v_written(bool flip) const { return flip ? va.data() : vb.data(); }
  T* x_read(bool flip) { return flip ? xb.data() : xa.data(); }
  T* tx_read(bool flip) { return flip ? txb.data() : txa.data(); }
  T* tv_read(bool flip) { return flip ? tvb.data() : tva.data(); }
  T* tx_write(bool flip) { return flip ? txa.data() : txb.data(); }
  T* tv_write(bool flip) { return flip ? tva.data() : tvb.data(); }
  T* v_read(bool flip) { return flip ? vb.data() : va.data(); }
  T* x_write(bool flip) { return flip ? xa.data() : xb.data(); }
  T* v_write(bool flip) { return flip ? va.data() : vb.data(); }
};

/// Rigorous bound on |g''| for all later times of a segment in state s: sum |psi| w (1 + 2 xi) sqrt(x'^2 + w^2 x^2)
/// (the free damped oscillator's energy never grows) plus Omega^2 times the forcing amplitude of g.
template <class T>
T curvature_bound(const KernelModel<T>& km, int s, const T* x, const T* v, int stride, T xi, T omega, T gs, T gc);

} // namespace vs::kernel
