// The scalar propagate-and-check loop of one lane, shared by the CPU's scalar reference and the GPU (one lane per
// thread): a closed-form propagator step per mode, the gap at the step end, and the cheap no-crossing test.
#pragma once

#include "kernels/lane_event_code.hpp"

#include <algorithm>

namespace vs::kernel {

/// Lane l's step k of period m: x <- Phi(h) x per mode in the current state, then handle_lane_step when f at
/// either end plus the curvature margin is not below zero.
template <class T>
VS_HD inline void step_lane(const ModalView<T>& km, const LaneView<T>& b, const PhaseView<T>& ph, int l, int m, int k,
                            bool flip, const KernelConfig& cfg) {
  const int n = b.n, W = b.W, nt = b.nt;
  const size_t nw = static_cast<size_t>(n) * W;
  const T* xr = b.x_read(flip);
  const T* vr = b.v_read(flip);
  T* xw = b.x_write(flip);
  T* vw = b.v_write(flip);
  const T* txr = b.tx_read(flip);
  const T* tvr = b.tv_read(flip);
  T* txw = b.tx_write(flip);
  T* tvw = b.tv_write(flip);
  T acc[2] = {T(0), T(0)};
  for (int i = 0; i < n; ++i) {
    const size_t at = static_cast<size_t>(i) * W + l;
    const T p11 = b.phi_cur[at], p12 = b.phi_cur[nw + at], p21 = b.phi_cur[2 * nw + at], p22 = b.phi_cur[3 * nw + at];
    const T x = xr[at], v = vr[at];
    const T xn = p11 * x + p12 * v;
    xw[at] = xn;
    vw[at] = p21 * x + p22 * v;
    acc[i & 1] = b.psi_cur[at] * xn + acc[i & 1];
    for (int j = 0; j < nt; ++j) { // tangents: the same linear propagator
      const size_t tat = static_cast<size_t>(j) * nw + at;
      const T dx = txr[tat], dv = tvr[tat];
      txw[tat] = p11 * dx + p12 * dv;
      tvw[tat] = p21 * dx + p22 * dv;
    }
  }
  const T g = acc[0] + acc[1] + (b.gs_cur[l] * ph.sin(k + 1) + (b.gc_cur[l] * ph.cos(k + 1) + b.g0_cur[l]));
  const T f = b.sigma_cur[l] * g;
  const T fp = b.fprev[l], mg = b.margin[l];
  b.fprev[l] = f;
  if (!(f + mg < T(0) && fp + mg < T(0)) && !(std::max(fp, f) + mg < 0))
    handle_lane_step(km, b, ph, l, m, k, flip, cfg);
}

/// Runs lane l through every step of every period (transient + record) in one go; the final state is in the
/// x_read(flip) buffers of the returned flip.
template <class T>
VS_HD inline bool run_lane(const ModalView<T>& km, const LaneView<T>& b, const PhaseView<T>& ph, int l,
                           const KernelConfig& cfg) {
  bool flip = false;
  for (int m = 0; m < b.periods; ++m) {
    period_boundary(km, b, l, m, flip);
    for (int k = 0; k < cfg.steps_per_period; ++k) {
      step_lane(km, b, ph, l, m, k, flip, cfg);
      flip = !flip;
    }
  }
  period_boundary(km, b, l, b.periods, flip);
  return flip;
}

} // namespace vs::kernel
