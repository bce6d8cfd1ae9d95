#include "kernels/lane_block.hpp"

#include "model/params.hpp"

#include <cmath>
#include <limits>
#include <numbers>
#include <type_traits>

namespace vs::kernel {

template <class T>
T curvature_bound(const KernelModel<T>& km, int s, const T* x, const T* v, int stride, T xi, T omega, T gs, T gc) {
  T m = 0;
  for (int i = 0; i < km.n; ++i) {
    const T w = km.w[s][i], xv = x[i * stride], vv = v[i * stride];
    m += std::abs(km.psi[s][i]) * w * (1 + 2 * xi) * std::sqrt(vv * vv + w * w * xv * xv);
  }
  return m + omega * omega * std::sqrt(gs * gs + gc * gc);
}

template <class T>
void LaneBlock<T>::init(const KernelModel<T>& km, const LaneSpec* lanes, const LaneStart* starts, int valid,
                        int width, const KernelConfig& cfg) {
  W = width;
  n = km.n;
  const size_t nm = static_cast<size_t>(n) * W;
  for (auto* a : {&xa, &va, &xb, &vb, &psi_cur}) a->assign(nm, T(0));
  phi_cur.assign(4 * nm, T(0));
  for (int s = 0; s < 2; ++s) {
    phi[s].assign(4 * nm, T(0));
    for (auto* a : {&P[s], &Q[s], &eta_c[s], &F[s], &zw[s], &wd[s], &zw_wd[s], &inv_wd[s], &w2_wd[s], &two_zw[s], &w2[s]})
      a->assign(nm, T(0));
    for (auto* a : {&gs[s], &gc[s], &g0[s], &xi[s]}) a->assign(W, T(0));
  }
  approach.assign(W, std::numeric_limits<T>::infinity());
  for (auto* a : {&gs_cur, &gc_cur, &g0_cur, &sigma_cur, &margin, &fprev, &curvature, &noise, &omega, &h, &sin_in, &cos_in,
                  &q_in})
    a->assign(W, T(0));
  h_exact.assign(W, 0);
  state.assign(W, 0);
  status.assign(W, kLaneOk);
  count.assign(W, 0);
  switches.assign(W, 0);
  tau_in.assign(W, 0);
  period_in.assign(W, 0);
  capacity = cfg.max_impacts_per_period * cfg.record;
  safety = cfg.safety;
  resolution = cfg.graze_resolution;
  root_tolerance = cfg.root_tolerance;
  impacts.assign(static_cast<size_t>(capacity) * W, ImpactRecord{});
  nt = cfg.tangents;
  for (auto* a : {&txa, &tva, &txb, &tvb}) a->assign(static_cast<size_t>(nt) * nm, T(0));
  tx_scratch.assign(static_cast<size_t>(nt) * n, T(0));
  tv_scratch.assign(static_cast<size_t>(nt) * n, T(0));
  transient = cfg.transient;
  record = cfg.record;
  periods = cfg.transient + cfg.record;
  strobe = cfg.strobe;
  lyap_blocks.assign(static_cast<size_t>(kLyapunovBlocks) * W, 0.0);
  strobe_ring.assign(static_cast<size_t>(W) * strobe * 2 * n, 0.0);
  strobe_ring_state.assign(static_cast<size_t>(W) * strobe, 0);

  // Lane constants in double (long double for the long double reference), then rounded to T.
  using R = std::conditional_t<(sizeof(T) > sizeof(double)), long double, double>;
  for (int l = 0; l < W; ++l) {
    const LaneSpec& ls = lanes[l < valid ? l : valid - 1];
    const R Om = ls.omega_star, step = 2 * std::numbers::pi_v<R> / (Om * cfg.steps_per_period);
    omega[l] = static_cast<T>(Om);
    h[l] = static_cast<T>(step);
    h_exact[l] = static_cast<double>(step);
    const R xis[2] = {ls.xi0, ls.xi1};
    for (int s = 0; s < 2; ++s) {
      xi[s][l] = static_cast<T>(xis[s]);
      R gsum_s = 0, gsum_c = 0, gsum_0 = ls.c;
      for (int i = 0; i < n; ++i) {
        const size_t at = static_cast<size_t>(i) * W + l;
        const R w = static_cast<R>(km.w[s][i]), z = xis[s], psi = static_cast<R>(km.psi[s][i]);
        // Particular solution of eta'' + 2 z w eta' + w^2 eta = force sin(Om tau) - [s = 1] k c psi / omega_i^2.
        const R force = static_cast<R>(km.gamma[s][i]) * ls.accel * km.force_scale;
        const R a = w * w - Om * Om, b = 2 * z * w * Om, den = a * a + b * b;
        const R Pi = force * a / den, Qi = -force * b / den;
        const R ec = s == 1 ? -km.k * ls.c * psi * km.force_scale / (w * w) : R(0);
        P[s][at] = static_cast<T>(Pi);
        F[s][at] = static_cast<T>(force);
        Q[s][at] = static_cast<T>(Qi);
        eta_c[s][at] = static_cast<T>(ec);
        gsum_s += psi * Pi;
        gsum_c += psi * Qi;
        gsum_0 += psi * ec;
        // Free damped oscillator over one step, and its constants for any interval.
        const R zw = z * w, wd = w * std::sqrt(1 - z * z), e = std::exp(-zw * step);
        this->zw[s][at] = static_cast<T>(zw);
        this->wd[s][at] = static_cast<T>(wd);
        zw_wd[s][at] = static_cast<T>(zw / wd);
        inv_wd[s][at] = static_cast<T>(1 / wd);
        w2_wd[s][at] = static_cast<T>(w * w / wd);
        two_zw[s][at] = static_cast<T>(2 * zw);
        w2[s][at] = static_cast<T>(w * w);
        const R cs = std::cos(wd * step), sn = std::sin(wd * step);
        phi[s][(0 * n + i) * W + l] = static_cast<T>(e * (cs + zw / wd * sn));
        phi[s][(1 * n + i) * W + l] = static_cast<T>(e * sn / wd);
        phi[s][(2 * n + i) * W + l] = static_cast<T>(-e * w * w / wd * sn);
        phi[s][(3 * n + i) * W + l] = static_cast<T>(e * (cs - zw / wd * sn));
      }
      gs[s][l] = static_cast<T>(gsum_s);
      gc[s][l] = static_cast<T>(gsum_c);
      g0[s][l] = static_cast<T>(gsum_0);
    }
    // Start: at rest relative to the base (eta = eta' = 0), or the given state; x = eta - particular at tau = 0.
    const LaneStart* st = starts ? &starts[l < valid ? l : valid - 1] : nullptr;
    const int s0 = st ? st->state : (ls.c >= 0 ? 0 : 1);
    for (int i = 0; i < n; ++i) {
      const size_t at = static_cast<size_t>(i) * W + l;
      const T eta = st ? static_cast<T>(st->eta[i]) : T(0), etad = st ? static_cast<T>(st->eta_dot[i]) : T(0);
      xa[at] = eta - (Q[s0][at] + eta_c[s0][at]);
      va[at] = etad - omega[l] * P[s0][at];
    }
    // Tangents: one fixed unit vector (Benettin), or the identity (state-transition matrix).
    for (int j = 0; j < nt; ++j)
      for (int i = 0; i < n; ++i) {
        const size_t at = (static_cast<size_t>(j) * n + i) * W + l;
        if (nt == 1) {
          txa[at] = static_cast<T>(1 / std::sqrt(2.0 * n) / km.w[s0][i]);
          tva[at] = static_cast<T>(1 / std::sqrt(2.0 * n));
        } else {
          txa[at] = j == i ? T(1) : T(0);
          tva[at] = j == n + i ? T(1) : T(0);
        }
      }
    period_in[l] = -1; // a contact open at the start began before any recorded period
    enter_state(km, l, s0, xa.data() + l, va.data() + l, W);
    fprev[l] = sigma_cur[l] * (g0_cur[l] + gc_cur[l]);
    for (int i = 0; i < n; ++i) fprev[l] += sigma_cur[l] * psi_cur[static_cast<size_t>(i) * W + l] * xa[i * W + l];
  }
}

template <class T>
void LaneBlock<T>::enter_state(const KernelModel<T>& km, int l, int s, const T* x, const T* v, int stride) {
  state[l] = s;
  for (int e = 0; e < 4; ++e)
    for (int i = 0; i < n; ++i) phi_cur[(e * n + i) * W + l] = phi[s][(e * n + i) * W + l];
  for (int i = 0; i < n; ++i) psi_cur[static_cast<size_t>(i) * W + l] = km.psi[s][i];
  gs_cur[l] = gs[s][l];
  gc_cur[l] = gc[s][l];
  g0_cur[l] = g0[s][l];
  sigma_cur[l] = s == 0 ? T(-1) : T(1);
  refresh_bound(km, l, x, v, stride);
}

template <class T>
void LaneBlock<T>::refresh_bound(const KernelModel<T>& km, int l, const T* x, const T* v, int stride) {
  const int s = state[l];
  curvature[l] = curvature_bound(km, s, x, v, stride, xi[s][l], omega[l], gs[s][l], gc[s][l]);
  margin[l] = static_cast<T>(safety) * curvature[l] * h[l] * h[l] / 8;
  T scale = std::sqrt(gs[s][l] * gs[s][l] + gc[s][l] * gc[s][l]) + std::abs(g0[s][l]);
  for (int i = 0; i < n; ++i) {
    const T xv = x[i * stride], vv = v[i * stride] / km.w[s][i];
    scale += std::abs(km.psi[s][i]) * std::sqrt(xv * xv + vv * vv);
  }
  noise[l] = std::max(static_cast<T>(resolution), 32 * std::numeric_limits<T>::epsilon()) * scale;
}

template float curvature_bound(const KernelModel<float>&, int, const float*, const float*, int, float, float, float,
                               float);
template double curvature_bound(const KernelModel<double>&, int, const double*, const double*, int, double, double,
                                double, double);
template long double curvature_bound(const KernelModel<long double>&, int, const long double*, const long double*, int,
                                     long double, long double, long double, long double);
template <class T> void LaneBlock<T>::physical(int l, const T* x, const T* v, T sp, T cp, T* eta, T* eta_dot) const {
  const int s = state[l];
  for (int i = 0; i < n; ++i) {
    const size_t at = static_cast<size_t>(i) * W + l;
    eta[i] = x[i * W] + P[s][at] * sp + Q[s][at] * cp + eta_c[s][at];
    eta_dot[i] = v[i * W] + omega[l] * (P[s][at] * cp - Q[s][at] * sp);
  }
}

template <class T> void LaneBlock<T>::period_boundary(const KernelModel<T>& km, int m, bool flip) {
  const T* x = flip ? xb.data() : xa.data();
  const T* v = flip ? vb.data() : va.data();
  T* tx = flip ? txb.data() : txa.data();
  T* tv = flip ? tvb.data() : tva.data();
  for (int l = 0; l < W; ++l) {
    if (nt == 1 && m > 0) { // renormalize the Benettin vector in the norm sum w^2 dx^2 + dv^2
      const int s = state[l];
      double norm2 = 0;
      for (int i = 0; i < n; ++i) {
        const double w = km.w[s][i], a = tx[i * W + l], b = tv[i * W + l];
        norm2 += w * w * a * a + b * b;
      }
      const double norm = std::sqrt(norm2);
      if (m - 1 >= transient && norm > 0 && std::isfinite(norm)) {
        const int blk = static_cast<int>(static_cast<int64_t>(m - 1 - transient) * kLyapunovBlocks / record);
        lyap_blocks[static_cast<size_t>(blk) * W + l] += std::log(norm);
      }
      const T inv = norm > 0 && std::isfinite(norm) ? static_cast<T>(1 / norm) : T(1);
      for (int i = 0; i < n; ++i) tx[i * W + l] *= inv, tv[i * W + l] *= inv;
    }
    if (strobe > 0 && m > periods - strobe) { // phase 0: sin = 0, cos = 1
      const int k = m % strobe;
      T eta[kMaxModes], etad[kMaxModes];
      physical(l, x + l, v + l, T(0), T(1), eta, etad);
      double* dst = strobe_ring.data() + (static_cast<size_t>(l) * strobe + k) * 2 * n;
      for (int i = 0; i < n; ++i) dst[i] = eta[i], dst[n + i] = etad[i];
      strobe_ring_state[static_cast<size_t>(l) * strobe + k] = state[l];
    }
    if (m < periods) refresh_bound(km, l, x + l, v + l, W);
  }
}

template struct LaneBlock<double>;
template struct LaneBlock<float>;
template struct LaneBlock<long double>;

} // namespace vs::kernel
