// Per-lane state bookkeeping shared by the CPU blocks and the GPU: entering a state, the detector's curvature bound,
// physical coordinates and the work at a period boundary.
#pragma once

#include "kernels/lane_view.hpp"
#include "model/params.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

namespace vs::kernel {

/// Recomputes lane l's detector data from its state x, v (mode 0, then every stride): the rigorous bounds on |g''|
/// and |g'''| for all later times of the segment, sum |psi| w (1 + 2 xi) r + Omega^2 |forcing of g| and
/// sum |psi| w^2 (1 + 2 xi + 4 xi^2) r + Omega^3 |forcing| with r = sqrt(x'^2 + w^2 x^2) (the free damped
/// oscillator's energy never grows), the margin the first gives the batch test, and the rounding level of f from the
/// gap's scale sum |psi| r / w + |forcing| + |g0| (one square root per mode serves all three).
template <class T>
VS_HD void refresh_bound(const ModalView<T>& km, const LaneView<T>& b, int l, const T* x, const T* v, int stride) {
  const int s = b.state[l];
  const T xi = b.xi[s][l], forcing = std::sqrt(b.gs[s][l] * b.gs[s][l] + b.gc[s][l] * b.gc[s][l]);
  T curvature = 0, jerk = 0, scale = forcing + std::abs(b.g0[s][l]);
  for (int i = 0; i < b.n; ++i) {
    const T w = km.w(s, i), xv = x[i * stride], vv = v[i * stride], psi = std::abs(km.psi(s, i));
    const T r = std::sqrt(vv * vv + w * w * xv * xv);
    curvature += psi * w * (1 + 2 * xi) * r;
    jerk += psi * w * w * (1 + 2 * xi + 4 * xi * xi) * r;
    scale += psi * r / w;
  }
  const T om = b.omega[l];
  b.curvature[l] = curvature + om * om * forcing;
  b.jerk[l] = jerk + om * om * om * forcing;
  b.margin[l] = static_cast<T>(b.safety) * b.curvature[l] * b.h[l] * b.h[l] / 8;
  b.noise[l] = std::max(static_cast<T>(b.resolution), 32 * std::numeric_limits<T>::epsilon()) * scale;
}

/// Makes state s the current state of lane l (copies its tables); x, v: the lane's mode 0, then every stride.
/// refresh: the detector bounds too (false: the caller refreshes them).
template <class T>
VS_HD void enter_state(const ModalView<T>& km, const LaneView<T>& b, int l, int s, const T* x, const T* v, int stride,
                       bool refresh = true) {
  const int n = b.n, W = b.W;
  b.state[l] = s;
  for (int e = 0; e < 4; ++e)
    for (int i = 0; i < n; ++i) b.phi_cur[(e * n + i) * W + l] = b.phi[s][(e * n + i) * W + l];
  for (int i = 0; i < n; ++i) b.psi_cur[static_cast<size_t>(i) * W + l] = km.psi(s, i);
  b.gs_cur[l] = b.gs[s][l];
  b.gc_cur[l] = b.gc[s][l];
  b.g0_cur[l] = b.g0[s][l];
  b.sigma_cur[l] = s == 0 ? T(-1) : T(1);
  if (refresh) refresh_bound(km, b, l, x, v, stride);
}

/// eta and eta' of lane l at the excitation phase (sin, cos) from its homogeneous state x, v (mode 0, stride W).
template <class T>
VS_HD void physical(const LaneView<T>& b, int l, const T* x, const T* v, T sp, T cp, T* eta, T* eta_dot) {
  const int s = b.state[l], W = b.W;
  for (int i = 0; i < b.n; ++i) {
    const size_t at = static_cast<size_t>(i) * W + l;
    eta[i] = x[i * W] + b.P[s][at] * sp + b.Q[s][at] * cp + b.eta_c[s][at];
    eta_dot[i] = v[i * W] + b.omega[l] * (b.P[s][at] * cp - b.Q[s][at] * sp);
  }
}

/// Lane l's work at the boundary before period m (m = periods: the end): Lyapunov renormalization of the period
/// that ended, stroboscopic sample, detector bound refresh (unless the caller does it for the block: refresh false).
template <class T>
VS_HD void period_boundary(const ModalView<T>& km, const LaneView<T>& b, int l, int m, bool flip, bool refresh = true) {
  const int n = b.n, W = b.W;
  const T* x = b.x_read(flip);
  const T* v = b.v_read(flip);
  T* tx = b.tx_read(flip);
  T* tv = b.tv_read(flip);
  if (b.nt == 1 && m > 0) { // renormalize the Benettin vector in the norm sum w^2 dx^2 + dv^2
    const int s = b.state[l];
    double norm2 = 0;
    for (int i = 0; i < n; ++i) {
      const double w = km.w(s, i), a = tx[i * W + l], c = tv[i * W + l];
      norm2 += w * w * a * a + c * c;
    }
    const double norm = std::sqrt(norm2);
    if (m - 1 >= b.transient && norm > 0 && std::isfinite(norm)) {
      const int blk =
          static_cast<int>(static_cast<int64_t>(m - 1 - b.transient) * LaneView<T>::kLyapunovBlocks / b.record);
      b.lyap_blocks[static_cast<size_t>(blk) * W + l] += std::log(norm);
    }
    const T inv = norm > 0 && std::isfinite(norm) ? static_cast<T>(1 / norm) : T(1);
    for (int i = 0; i < n; ++i) tx[i * W + l] *= inv, tv[i * W + l] *= inv;
  }
  if (b.strobe > 0 && m > b.periods - b.strobe) { // phase 0: sin = 0, cos = 1
    const int k = m % b.strobe;
    T eta[kMaxModes], etad[kMaxModes];
    physical(b, l, x + l, v + l, T(0), T(1), eta, etad);
    double* dst = b.strobe_ring + (static_cast<size_t>(l) * b.strobe + k) * 2 * n;
    for (int i = 0; i < n; ++i) dst[i] = eta[i], dst[n + i] = etad[i];
    b.strobe_ring_state[static_cast<size_t>(l) * b.strobe + k] = b.state[l];
  }
  if (refresh && m < b.periods) refresh_bound(km, b, l, x + l, v + l, W);
}

} // namespace vs::kernel
