#include "kernels/lane_block.hpp"

#include "kernels/batch_events.hpp"
#include "kernels/exp_sincos_host.hpp"
#include "kernels/kernel_api.hpp"
#include "kernels/lane_state.hpp"

#include "model/params.hpp"

#include <cmath>
#include <limits>
#include <numbers>
#include <type_traits>

namespace vs::kernel {

namespace {

// exp and sincos of the lane tables' arguments: the widest batch version this CPU runs (the tables are the same
// whichever target then runs the block); the long double reference keeps libm.
template <class R> void table_exp_sincos(R* decay, R* angle, int n, R* e, R* s, R* c) {
  if constexpr (std::is_same_v<R, long double>) {
    exp_sincos_host(decay, angle, n, e, s, c);
  } else {
    static const ExpSincosFn<R> best = [] {
      switch (best_target()) {
      case Target::AVX512: return &exp_sincos_avx512<R>;
      case Target::AVX2: return &exp_sincos_avx2<R>;
      default: return &exp_sincos_sse2<R>;
      }
    }();
    best(decay, angle, n, e, s, c);
  }
}

} // namespace

template <class T>
void LaneBlock<T>::init(const KernelModel<T>& km, const LaneSpec* lanes, const LaneStart* starts, int valid, int width,
                        const KernelConfig& cfg, bool with_impacts) {
  W = width;
  n = km.n;
  const size_t nm = static_cast<size_t>(n) * W;
  for (auto* a : {&xa, &va, &xb, &vb, &psi_cur}) a->assign(nm, T(0));
  phi_cur.assign(4 * nm, T(0));
  for (int s = 0; s < 2; ++s) {
    phi[s].assign(4 * nm, T(0));
    for (auto* a :
         {&P[s], &Q[s], &eta_c[s], &F[s], &zw[s], &wd[s], &zw_wd[s], &inv_wd[s], &w2_wd[s], &two_zw[s], &w2[s]})
      a->assign(nm, T(0));
    for (auto* a : {&gs[s], &gc[s], &g0[s], &xi[s]}) a->assign(W, T(0));
  }
  approach.assign(W, std::numeric_limits<T>::infinity());
  for (auto* a : {&gs_cur, &gc_cur, &g0_cur, &sigma_cur, &margin, &fprev, &curvature, &jerk, &noise, &omega, &h,
                  &sin_in, &cos_in, &q_in})
    a->assign(W, T(0));
  h_exact.assign(W, 0);
  state.assign(W, 0);
  status.assign(W, kLaneOk);
  count.assign(W, 0);
  switches.assign(W, 0);
  batch_calls = 0;
  tau_in.assign(W, 0);
  period_in.assign(W, 0);
  capacity = cfg.max_impacts_per_period * cfg.record;
  safety = cfg.safety;
  resolution = cfg.graze_resolution;
  root_tolerance = cfg.root_tolerance;
  // Only the first count[l] records of a lane are ever read, so a reused block keeps its buffer without clearing it.
  impacts.resize(with_impacts ? static_cast<size_t>(capacity) * W : 0);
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
  event_scratch.assign(BatchEventBuffers<T>::size(n, W), T(0));

  const LaneView<T> bv = view();
  const ModalView<T> mv = km.view();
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
      alignas(64) R decay[kModeSlots], angle[kModeSlots], ex[kModeSlots], sn[kModeSlots], cs[kModeSlots];
      for (int i = 0; i < n; ++i) { // the free damped oscillator over one step: exp(-zw h), sin and cos(wd h)
        const R w = static_cast<R>(km.w[s][i]), z = xis[s];
        decay[i] = -(z * w) * step;
        angle[i] = w * std::sqrt(1 - z * z) * step;
      }
      table_exp_sincos(decay, angle, n, ex, sn, cs);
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
        // The one-step propagator and the constants of the free oscillator for any interval.
        const R zw = z * w, wd = w * std::sqrt(1 - z * z), e = ex[i];
        this->zw[s][at] = static_cast<T>(zw);
        this->wd[s][at] = static_cast<T>(wd);
        zw_wd[s][at] = static_cast<T>(zw / wd);
        inv_wd[s][at] = static_cast<T>(1 / wd);
        w2_wd[s][at] = static_cast<T>(w * w / wd);
        two_zw[s][at] = static_cast<T>(2 * zw);
        w2[s][at] = static_cast<T>(w * w);
        const R c = cs[i], sv = sn[i];
        phi[s][(0 * n + i) * W + l] = static_cast<T>(e * (c + zw / wd * sv));
        phi[s][(1 * n + i) * W + l] = static_cast<T>(e * sv / wd);
        phi[s][(2 * n + i) * W + l] = static_cast<T>(-e * w * w / wd * sv);
        phi[s][(3 * n + i) * W + l] = static_cast<T>(e * (c - zw / wd * sv));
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
    enter_state(mv, bv, l, s0, xa.data() + l, va.data() + l, W);
    fprev[l] = sigma_cur[l] * (g0_cur[l] + gc_cur[l]);
    for (int i = 0; i < n; ++i) fprev[l] += sigma_cur[l] * psi_cur[static_cast<size_t>(i) * W + l] * xa[i * W + l];
  }
}

template <class T> LaneView<T> LaneBlock<T>::view() {
  LaneView<T> v;
  v.W = W, v.n = n;
  v.xa = xa.data(), v.va = va.data(), v.xb = xb.data(), v.vb = vb.data();
  v.phi_cur = phi_cur.data(), v.psi_cur = psi_cur.data();
  for (int s = 0; s < 2; ++s) {
    v.phi[s] = phi[s].data(), v.P[s] = P[s].data(), v.Q[s] = Q[s].data(), v.eta_c[s] = eta_c[s].data();
    v.F[s] = F[s].data(), v.zw[s] = zw[s].data(), v.wd[s] = wd[s].data(), v.zw_wd[s] = zw_wd[s].data();
    v.inv_wd[s] = inv_wd[s].data(), v.w2_wd[s] = w2_wd[s].data(), v.two_zw[s] = two_zw[s].data();
    v.w2[s] = w2[s].data(), v.gs[s] = gs[s].data(), v.gc[s] = gc[s].data(), v.g0[s] = g0[s].data();
    v.xi[s] = xi[s].data();
  }
  v.nt = nt;
  v.txa = txa.data(), v.tva = tva.data(), v.txb = txb.data(), v.tvb = tvb.data();
  v.tx_scratch = tx_scratch.data(), v.tv_scratch = tv_scratch.data();
  v.gs_cur = gs_cur.data(), v.gc_cur = gc_cur.data(), v.g0_cur = g0_cur.data(), v.sigma_cur = sigma_cur.data();
  v.margin = margin.data(), v.fprev = fprev.data(), v.curvature = curvature.data(), v.noise = noise.data();
  v.jerk = jerk.data();
  v.approach = approach.data();
  v.omega = omega.data(), v.h = h.data(), v.h_exact = h_exact.data();
  v.state = state.data(), v.status = status.data(), v.count = count.data(), v.switches = switches.data();
  v.tau_in = tau_in.data(), v.period_in = period_in.data();
  v.sin_in = sin_in.data(), v.cos_in = cos_in.data(), v.q_in = q_in.data();
  v.impacts = impacts.data(), v.capacity = capacity;
  v.periods = periods, v.transient = transient, v.record = record, v.strobe = strobe;
  v.lyap_blocks = lyap_blocks.data(), v.strobe_ring = strobe_ring.data(),
  v.strobe_ring_state = strobe_ring_state.data();
  v.on_switch = on_switch, v.switch_ctx = switch_ctx, v.exp_sincos = exp_sincos;
  v.event_scratch = event_scratch.data(), v.batch_calls = &batch_calls;
  v.safety = safety, v.resolution = resolution, v.root_tolerance = root_tolerance;
  return v;
}

template <class T> void LaneBlock<T>::period_boundary(const KernelModel<T>& km, int m, bool flip, bool refresh) {
  // The per-lane work's three parts (kernels/lane_state.hpp): without any, the view is not worth building.
  const bool renormalize = nt == 1 && m > 0, sample = strobe > 0 && m > periods - strobe;
  if (!renormalize && !sample && !(refresh && m < periods)) return;
  const LaneView<T> v = view();
  const ModalView<T> mv = km.view();
  for (int l = 0; l < W; ++l) kernel::period_boundary(mv, v, l, m, flip, refresh);
}

template struct LaneBlock<double>;
template struct LaneBlock<float>;
template struct LaneBlock<long double>;

} // namespace vs::kernel
