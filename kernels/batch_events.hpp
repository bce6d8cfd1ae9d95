// The event handler of one SIMD block's flagged lanes in lock step: f at the step ends, the exact evaluations of the
// root search and of the step end, and the T-map switch run in SIMD across the lanes (one lane per slot); the
// decisions (interval classification, Hermite start, Halley step) and the bookkeeping stay per lane, in the shared
// per-lane code. Reference: handle_lane_step on each lane, bit for bit (the same operations in the same order).
#pragma once

#include "kernels/exp_sincos_host.hpp"
#include "kernels/lane_event_code.hpp"
#include "kernels/refresh_bound_batch.hpp"

#include <xsimd/xsimd.hpp>

#include <cstdint>
#include <limits>

namespace vs::kernel {

/// Scratch of the batch event handler for n modes and W lanes, carved from LaneView::event_scratch.
template <class T> struct BatchEventBuffers {
  T *ox, *ov;                     ///< [mode][lane] each lane's origin: the step start or its last switch
  T *ex, *ev;                     ///< [mode][lane] each lane's step-end state
  T *ax, *av;                     ///< [mode][lane] the state at the last evaluation
  T *rx, *rv;                     ///< [mode][lane] the state at each lane's root
  T *decay, *angle, *e, *sn, *cs; ///< [mode + 1][lane] exp and sincos arguments and results (slot n: the phase)
  T *pe, *psn, *pcs;              ///< the results of the active lanes packed: [active lane][mode + 1]
  T *os, *t, *f, *d, *dd, *q;     ///< [lane] origin offset, evaluation offset, samples, contact q
  T *sp, *cp, *esp, *ecp;         ///< [lane] excitation phase at the origin and at the last evaluation

  /// Number of T the buffers take.
  static size_t size(int n, int W) { return (8 * static_cast<size_t>(n) + 8 * static_cast<size_t>(n + 1) + 10) * W; }

  BatchEventBuffers(T* p, int n, int W) {
    const size_t nw = static_cast<size_t>(n) * W, n1w = nw + W;
    for (T** a : {&ox, &ov, &ex, &ev, &ax, &av, &rx, &rv}) *a = p, p += nw;
    for (T** a : {&decay, &angle, &e, &sn, &cs, &pe, &psn, &pcs}) *a = p, p += n1w;
    for (T** a : {&os, &t, &f, &d, &dd, &q, &sp, &cp, &esp, &ecp}) *a = p, p += W;
  }
};

namespace detail {

/// Where a lane of the batch handler stands.
enum class LanePhase : int8_t { Idle, Search, Root, Switch };

/// One lane's progress through its event step in the batch handler.
template <class T> struct LaneTask {
  Sample<T> f0, f1, lo, hi; ///< f at the origin and at the step end; the root bracket
  T len = 0, t = 0;         ///< initial bracket length; the next evaluation's offset
  int it = 0, events = 0;   ///< Halley iterations; switches so far in the step
  bool moved = false;
  LanePhase phase = LanePhase::Idle;
};

/// SIMD arithmetic on the lanes of one block, and the selections between the two states' per-lane tables.
template <class T, class Arch> struct LaneMath {
  using B = xsimd::batch<T, Arch>;
  using M = xsimd::batch_bool<T, Arch>;
  static constexpr int W = static_cast<int>(B::size);
  static B load(const T* p) { return B::load_aligned(p); }
  static void store(T* p, const B& v) { v.store_aligned(p); }
  /// The state-1 table where `in1`, the state-0 one elsewhere.
  static B pick(const M& in1, const T* const* a, size_t at) {
    return xsimd::select(in1, load(a[1] + at), load(a[0] + at));
  }
  /// Lanes whose value in `v` (0 or 1 per lane) is 1.
  static M ones(const int32_t* v) {
    alignas(64) T s[W];
    for (int l = 0; l < W; ++l) s[l] = static_cast<T>(v[l]);
    return load(s) > B(T(0.5));
  }
};

/// Packing of the active lanes' entries of a [mode][lane] row into consecutive slots and back: AVX-512's compress
/// and expand; other instruction sets have none (the caller packs lane by lane).
template <class T, class Arch> struct RowPacking { static constexpr bool available = false; };
#if defined(__AVX512F__)
template <> struct RowPacking<double, xsimd::avx512f> {
  static constexpr bool available = true;
  using B = xsimd::batch<double, xsimd::avx512f>;
  /// The lanes of mask k of v to out[0, popcount(k)); out[popcount(k), 8) is overwritten too.
  static void compress(double* out, uint32_t k, const B& v) {
    _mm512_storeu_pd(out, _mm512_maskz_compress_pd(static_cast<__mmask8>(k), v));
  }
  /// in[0, popcount(k)) to the lanes of mask k of row (the other lanes kept); reads in[0, 8).
  static void expand(double* row, uint32_t k, const double* in) {
    _mm512_store_pd(row, _mm512_mask_expand_pd(_mm512_load_pd(row), static_cast<__mmask8>(k), _mm512_loadu_pd(in)));
  }
};
template <> struct RowPacking<float, xsimd::avx512f> {
  static constexpr bool available = true;
  using B = xsimd::batch<float, xsimd::avx512f>;
  static void compress(float* out, uint32_t k, const B& v) {
    _mm512_storeu_ps(out, _mm512_maskz_compress_ps(static_cast<__mmask16>(k), v));
  }
  static void expand(float* row, uint32_t k, const float* in) {
    _mm512_store_ps(row, _mm512_mask_expand_ps(_mm512_load_ps(row), static_cast<__mmask16>(k), _mm512_loadu_ps(in)));
  }
};
#endif

// Lane l's state in buffers [mode][lane] (offset s) as the per-lane code's LaneState.
template <class T>
VS_HD void gather_lane(const T* x, const T* v, T s, T sp, T cp, int l, int n, int W, LaneState<T>& out) {
  for (int i = 0; i < n; ++i) out.x[i] = x[i * W + l], out.v[i] = v[i * W + l];
  out.s = s, out.sp = sp, out.cp = cp;
}

// EventLane::finish of every lane: f, f', f'' from the modal sums and the phase (sp, cp) into z.f, z.d, z.dd.
template <class T, class Arch>
void finish_lanes(const LaneView<T>& b, const BatchEventBuffers<T>& z, typename LaneMath<T, Arch>::B g,
                  typename LaneMath<T, Arch>::B gd, typename LaneMath<T, Arch>::B gdd, typename LaneMath<T, Arch>::B sp,
                  typename LaneMath<T, Arch>::B cp) {
  using L = LaneMath<T, Arch>;
  using B = typename L::B;
  const B gs = L::load(b.gs_cur), gc = L::load(b.gc_cur), om = L::load(b.omega), forcing = gs * sp + gc * cp;
  const B sigma = L::load(b.sigma_cur);
  g += forcing + L::load(b.g0_cur);
  gd += om * (gs * cp - gc * sp);
  gdd -= om * om * forcing;
  L::store(z.f, sigma * g);
  L::store(z.d, sigma * gd);
  L::store(z.dd, sigma * gdd);
}

// EventLane::at_origin of every lane for the state (x, v) at phase (sp, cp): samples into z.f, z.d, z.dd.
template <class T, class Arch>
void at_origin_lanes(const LaneView<T>& b, const BatchEventBuffers<T>& z, const T* x, const T* v,
                     typename LaneMath<T, Arch>::B sp, typename LaneMath<T, Arch>::B cp) {
  using L = LaneMath<T, Arch>;
  using B = typename L::B;
  constexpr int W = L::W;
  const auto in1 = L::ones(b.state);
  B g(T(0)), gd(T(0)), gdd(T(0));
  for (int i = 0; i < b.n; ++i) {
    const size_t at = static_cast<size_t>(i) * W;
    const B psi = L::load(b.psi_cur + at), xi = L::load(x + at), vi = L::load(v + at);
    g += psi * xi;
    gd += psi * vi;
    gdd -= psi * (L::pick(in1, b.two_zw, at) * vi + L::pick(in1, b.w2, at) * xi);
  }
  finish_lanes<T, Arch>(b, z, g, gd, gdd, sp, cp);
}

// exp and sincos of n entries as EventLane::evaluate takes them: the target's, or the SSE2 reference.
template <class T> void lane_exp_sincos(const LaneView<T>& b, T* decay, T* angle, int n, T* e, T* s, T* c) {
  if (b.exp_sincos)
    b.exp_sincos(decay, angle, n, e, s, c);
  else
    exp_sincos_host(decay, angle, n, e, s, c);
}

// EventLane::evaluate of the lanes with active[l]: the state at offset z.t propagated exactly from the origin
// (ox, ov at z.os) into (ax, av), f and its derivatives there into z.f, z.d, z.dd (phase at the step start: sk, ck).
// The exp and sincos arguments of fewer than W active lanes are packed, so that the batches carry no idle lanes;
// the other lanes compute with stale (finite) values and their results are not used.
template <class T, class Arch>
void evaluate_lanes(const LaneView<T>& b, const BatchEventBuffers<T>& z, const bool* active, T sk, T ck) {
  using L = LaneMath<T, Arch>;
  using B = typename L::B;
  constexpr int W = L::W;
  const int n = b.n, n1 = n + 1;
  const auto in1 = L::ones(b.state);
  const B t = L::load(z.t), dt = t - L::load(z.os);
  const size_t ph = static_cast<size_t>(n) * W;
  int lanes[W], count = 0;
  for (int l = 0; l < W; ++l)
    if (active[l]) lanes[count++] = l;
  if (count == W) {
    for (int i = 0; i < n; ++i) {
      const size_t at = static_cast<size_t>(i) * W;
      L::store(z.decay + at, -L::pick(in1, b.zw, at) * dt);
      L::store(z.angle + at, L::pick(in1, b.wd, at) * dt);
    }
    L::store(z.decay + ph, B(T(0)));
    L::store(z.angle + ph, L::load(b.omega) * t);
    lane_exp_sincos(b, z.decay, z.angle, n1 * W, z.e, z.sn, z.cs);
  } else if constexpr (RowPacking<T, Arch>::available) { // rows [mode][active lane], packed in SIMD
    using P = RowPacking<T, Arch>;
    uint32_t k = 0;
    for (int l = 0; l < W; ++l) k |= uint32_t{active[l]} << l;
    for (int i = 0; i < n; ++i) { // in increasing order: each row's overhang is overwritten by the next
      const size_t at = static_cast<size_t>(i) * W;
      P::compress(z.decay + i * count, k, -L::pick(in1, b.zw, at) * dt);
      P::compress(z.angle + i * count, k, L::pick(in1, b.wd, at) * dt);
    }
    P::compress(z.decay + n * count, k, B(T(0)));
    P::compress(z.angle + n * count, k, L::load(b.omega) * t);
    lane_exp_sincos(b, z.decay, z.angle, count * n1, z.pe, z.psn, z.pcs);
    for (int i = 0; i <= n; ++i) {
      const size_t at = static_cast<size_t>(i) * W;
      P::expand(z.e + at, k, z.pe + i * count);
      P::expand(z.sn + at, k, z.psn + i * count);
      P::expand(z.cs + at, k, z.pcs + i * count);
    }
  } else {
    for (int a = 0; a < count; ++a) { // the arguments as the per-lane code forms them, lane after lane
      const int l = lanes[a], s = b.state[l];
      const T d = z.t[l] - z.os[l];
      for (int i = 0; i < n; ++i) {
        const size_t at = static_cast<size_t>(i) * W + l;
        z.decay[a * n1 + i] = -b.zw[s][at] * d;
        z.angle[a * n1 + i] = b.wd[s][at] * d;
      }
      z.decay[a * n1 + n] = 0;
      z.angle[a * n1 + n] = b.omega[l] * z.t[l];
    }
    lane_exp_sincos(b, z.decay, z.angle, count * n1, z.pe, z.psn, z.pcs);
    for (int a = 0; a < count; ++a)
      for (int i = 0; i <= n; ++i) {
        const size_t at = static_cast<size_t>(i) * W + lanes[a];
        z.e[at] = z.pe[a * n1 + i], z.sn[at] = z.psn[a * n1 + i], z.cs[at] = z.pcs[a * n1 + i];
      }
  }
  B g(T(0)), gd(T(0)), gdd(T(0));
  for (int i = 0; i < n; ++i) {
    const size_t at = static_cast<size_t>(i) * W;
    const B e = L::load(z.e + at), c = L::load(z.cs + at), es = e * L::load(z.sn + at);
    const B ez = es * L::pick(in1, b.zw_wd, at);
    const B p11 = e * c + ez, p12 = es * L::pick(in1, b.inv_wd, at), p21 = -es * L::pick(in1, b.w2_wd, at);
    const B p22 = e * c - ez, ox = L::load(z.ox + at), ov = L::load(z.ov + at);
    const B x = p11 * ox + p12 * ov, v = p21 * ox + p22 * ov, psi = L::load(b.psi_cur + at);
    g += psi * x;
    gd += psi * v;
    gdd -= psi * (L::pick(in1, b.two_zw, at) * v + L::pick(in1, b.w2, at) * x);
    L::store(z.ax + at, x);
    L::store(z.av + at, v);
  }
  const B cn = L::load(z.cs + ph), snn = L::load(z.sn + ph), sp = B(sk) * cn + B(ck) * snn;
  const B cp = B(ck) * cn - B(sk) * snn;
  L::store(z.esp, sp);
  L::store(z.ecp, cp);
  finish_lanes<T, Arch>(b, z, g, gd, gdd, sp, cp);
}

// contact_q of every lane's state (x, v) into z.q.
template <class T, class Arch>
void contact_q_lanes(const ModalView<T>& km, const LaneView<T>& b, const BatchEventBuffers<T>& z, const T* x,
                     const T* v) {
  using L = LaneMath<T, Arch>;
  using B = typename L::B;
  const B zeta = L::load(b.xi[1]);
  B q(T(0));
  for (int i = 0; i < b.n; ++i) {
    const size_t at = static_cast<size_t>(i) * L::W;
    const B w(km.w(1, i));
    q += B(km.psi(1, i)) * (L::load(v + at) + B(T(2)) * zeta * w * L::load(x + at)) / (w * w);
  }
  L::store(z.q, q);
}

// The root states of the lanes with found[l] into (rx, rv): the evaluated state (ax, av) carried over steps[l] by
// taylor_advance where steps[l] != 0 (taylor_state of every such lane at once, without tangents).
template <class T, class Arch>
void taylor_lanes(const LaneView<T>& b, const BatchEventBuffers<T>& z, const T* steps, const bool* found) {
  using L = LaneMath<T, Arch>;
  using B = typename L::B;
  constexpr int W = L::W;
  const auto in1 = L::ones(b.state);
  const B d = L::load(steps);
  const auto move = d != B(T(0));
  int32_t keep[W];
  for (int l = 0; l < W; ++l) keep[l] = found[l];
  const auto put = L::ones(keep);
  const B half(T(0.5)), six(T(6)); // x * 0.5 rounds as x / 2 does
  for (int i = 0; i < b.n; ++i) {
    const size_t at = static_cast<size_t>(i) * W;
    const B tz = L::pick(in1, b.two_zw, at), w2 = L::pick(in1, b.w2, at), x = L::load(z.ax + at),
            v = L::load(z.av + at);
    const B a = -tz * v - w2 * x, j = -tz * a - w2 * v, q = -tz * j - w2 * a;
    const B xn = xsimd::select(move, x + d * (v + d * (a * half + d * j / six)), x);
    const B vn = xsimd::select(move, v + d * (a + d * (j * half + d * q / six)), v);
    L::store(z.rx + at, xsimd::select(put, xn, L::load(z.rx + at)));
    L::store(z.rv + at, xsimd::select(put, vn, L::load(z.rv + at)));
  }
}

// hermite_root of the bracket (lo, hi) of every lane with act[l], into its task's t: the same Newton iteration on
// the quintic, lane by lane in SIMD slots (each lane's iterates and stopping point as in the per-lane code).
template <class T, class Arch> void hermite_lanes(LaneTask<T>* task, const bool* act) {
  using L = LaneMath<T, Arch>;
  using B = typename L::B;
  using M = typename L::M;
  constexpr int W = L::W;
  alignas(64) T as[W], af[W], ad[W], add[W], bs[W], bf[W], bd[W], bdd[W], fin[W];
  for (int l = 0; l < W; ++l) {
    const Sample<T> a = act[l] ? task[l].lo : Sample<T>{0, -1, 1, 0}, b = act[l] ? task[l].hi : Sample<T>{1, 1, 1, 0};
    as[l] = a.s, af[l] = a.f, ad[l] = a.d, add[l] = a.dd, bs[l] = b.s, bf[l] = b.f, bd[l] = b.d, bdd[l] = b.dd;
    fin[l] = act[l] ? T(0) : T(1);
  }
  const B a_s = L::load(as), len = L::load(bs) - a_s, two(T(2)), half_div(T(2));
  const B f0 = L::load(af), d0 = L::load(ad) * len, c0 = L::load(add) * len * len / half_div;
  const B f1 = L::load(bf), d1 = L::load(bd) * len, c1 = L::load(bdd) * len * len / half_div;
  const B r0 = f1 - f0 - d0 - c0, r1 = d1 - d0 - two * c0, r2 = two * c1 - two * c0;
  const B k3 = B(T(10)) * r0 - B(T(4)) * r1 + r2 / two, k4 = B(T(-15)) * r0 + B(T(7)) * r1 - r2;
  const B k5 = B(T(6)) * r0 - B(T(3)) * r1 + r2 / two;
  const B eps4(4 * std::numeric_limits<T>::epsilon()), three(T(3)), four(T(4)), five(T(5));
  B lo(T(0)), hi(T(1)), u = f0 / (f0 - f1), root(T(0));
  M done = L::load(fin) > B(T(0.5));
  for (int it = 0; it < 60 && !xsimd::all(done); ++it) {
    const B p = f0 + u * (d0 + u * (c0 + u * (k3 + u * (k4 + u * k5))));
    const B dp = d0 + u * (two * c0 + u * (three * k3 + u * (four * k4 + u * five * k5)));
    const M pos = p > B(T(0));
    hi = xsimd::select(pos && !done, u, hi);
    lo = xsimd::select(!pos && !done, u, lo);
    B next = xsimd::select(dp != B(T(0)), u - p / dp, (lo + hi) / two);
    const M conv = xsimd::abs(next - u) <= eps4 && !done;
    root = xsimd::select(conv, a_s + len * next, root);
    done = done || conv;
    next = xsimd::select(!(next > lo && next < hi), (lo + hi) / two, next);
    u = xsimd::select(done, u, next);
  }
  root = xsimd::select(done && !(L::load(fin) > B(T(0.5))), root, a_s + len * u);
  alignas(64) T out[W];
  L::store(out, root);
  for (int l = 0; l < W; ++l)
    if (act[l]) task[l].t = out[l];
}

// enter_state (without the bound refresh) of every lane with sw[l] into the other state: the current tables
// selected from the two states' in SIMD rows instead of copied lane by lane at stride W.
template <class T, class Arch> void enter_other_states(const ModalView<T>& km, const LaneView<T>& b, const bool* sw) {
  using L = LaneMath<T, Arch>;
  using B = typename L::B;
  using M = typename L::M;
  constexpr int W = L::W;
  const int n = b.n;
  int32_t to1[W], to0[W];
  for (int l = 0; l < W; ++l) {
    to1[l] = sw[l] && b.state[l] == 0, to0[l] = sw[l] && b.state[l] == 1;
    if (sw[l]) b.state[l] = 1 - b.state[l];
  }
  const M in1 = L::ones(to1), in0 = L::ones(to0);
  auto pick = [&](const B& cur, const B& s0, const B& s1) {
    return xsimd::select(in1, s1, xsimd::select(in0, s0, cur));
  };
  for (size_t r = 0; r < static_cast<size_t>(4 * n) * W; r += W)
    L::store(b.phi_cur + r, pick(L::load(b.phi_cur + r), L::load(b.phi[0] + r), L::load(b.phi[1] + r)));
  for (int i = 0; i < n; ++i) {
    T* row = b.psi_cur + static_cast<size_t>(i) * W;
    L::store(row, pick(L::load(row), B(km.psi(0, i)), B(km.psi(1, i))));
  }
  L::store(b.gs_cur, pick(L::load(b.gs_cur), L::load(b.gs[0]), L::load(b.gs[1])));
  L::store(b.gc_cur, pick(L::load(b.gc_cur), L::load(b.gc[0]), L::load(b.gc[1])));
  L::store(b.g0_cur, pick(L::load(b.g0_cur), L::load(b.g0[0]), L::load(b.g0[1])));
  L::store(b.sigma_cur, pick(L::load(b.sigma_cur), B(T(-1)), B(T(1))));
}

// switch_state (without tangents or hook) of the lanes with sw[l] at their roots (state rx, rv at offset z.t, phase
// z.sp, z.cp): contacts closed and opened, the switched state into the origin (ox, ov, z.os) and the lane's tables
// (enter_state). Lanes without sw[l] are idle: their buffers are overwritten.
template <class T, class Arch>
void switch_lanes(const ModalView<T>& km, const LaneView<T>& b, const BatchEventBuffers<T>& z, const bool* sw, int m,
                  int k, const KernelConfig& cfg, const PhaseView<T>& ph) {
  using L = LaneMath<T, Arch>;
  using B = typename L::B;
  constexpr int W = L::W;
  const int n = b.n;
  contact_q_lanes<T, Arch>(km, b, z, z.rx, z.rv);
  alignas(64) T inv_to[W];
  int32_t from0[W];
  for (int l = 0; l < W; ++l) {
    const int to = 1 - b.state[l];
    from0[l] = b.state[l] == 0;
    inv_to[l] = km.psi_norm2[to] > 0 ? 1 / km.psi_norm2[to] : T(0);
    if (sw[l] && b.state[l] == 1) { // release: close the open contact
      const EventLane<T> lv{km, b, l, W, n, ph.sin(k), ph.cos(k), ph.sin(k + 1), ph.cos(k + 1)};
      close_contact(lv, z.q[l], event_time(b, l, m, k, z.t[l], cfg), z.sp[l], z.cp[l], cfg);
    }
  }
  const auto in1 = L::ones(b.state), f0m = L::ones(from0);
  const B om = L::load(b.omega), sp = L::load(z.sp), cp = L::load(z.cp), inv = L::load(inv_to);
  for (int i = 0; i < n; ++i) { // eta, eta' in the state switched from, into (ax, av)
    const size_t at = static_cast<size_t>(i) * W;
    const B P = L::pick(in1, b.P, at), Q = L::pick(in1, b.Q, at);
    L::store(z.ax + at, L::load(z.rx + at) + P * sp + Q * cp + L::pick(in1, b.eta_c, at));
    L::store(z.av + at, L::load(z.rv + at) + om * (P * cp - Q * sp));
  }
  int dirs[2] = {0, 0}; // switching lanes from state 0, from state 1
  for (int l = 0; l < W; ++l) dirs[b.state[l]] += sw[l];
  B r(T(0)), rv(T(0)), gd(T(0)); // T01 (from 0) or T10 = T01^T (from 1) into (ex, ev), and the map's sums
  for (int p = 0; p < n; ++p) {
    B e(T(0)), ed(T(0));
    for (int q = 0; q < n; ++q) {
      const B t = dirs[1] == 0   ? B(km.t01(p, q))
                  : dirs[0] == 0 ? B(km.t01(q, p))
                                 : xsimd::select(f0m, B(km.t01(p, q)), B(km.t01(q, p)));
      e += t * L::load(z.ax + static_cast<size_t>(q) * W);
      ed += t * L::load(z.av + static_cast<size_t>(q) * W);
    }
    L::store(z.ex + static_cast<size_t>(p) * W, e);
    L::store(z.ev + static_cast<size_t>(p) * W, ed);
    const B psi_to = xsimd::select(f0m, B(km.psi(1, p)), B(km.psi(0, p)));
    r += psi_to * e;
    rv += psi_to * ed;
    gd += xsimd::select(f0m, B(km.psi(0, p)), B(km.psi(1, p))) * L::load(z.av + static_cast<size_t>(p) * W);
  }
  const B c = L::load(b.g0[0]); // g0 of S0 is the clearance
  for (int i = 0; i < n; ++i) { // homogeneous coordinates in the state switched to, into the origin
    const size_t at = static_cast<size_t>(i) * W;
    const B psi_to = xsimd::select(f0m, B(km.psi(1, i)), B(km.psi(0, i)));
    B en = L::load(z.ex + at) - r * inv * psi_to;
    const B edn = L::load(z.ev + at) - (rv - gd) * inv * psi_to;
    en -= c * inv * psi_to;
    const B P = L::pick(f0m, b.P, at), Q = L::pick(f0m, b.Q, at);
    L::store(z.ox + at, en - (P * sp + Q * cp + L::pick(f0m, b.eta_c, at)));
    L::store(z.ov + at, edn - om * (P * cp - Q * sp));
  }
  for (int l = 0; l < W; ++l) {
    if (!sw[l]) continue;
    z.os[l] = z.t[l];
    ++b.switches[l];
  }
  enter_other_states<T, Arch>(km, b, sw);
  refresh_bound_batch<T, Arch>(km, b, z.ox, z.ov, sw);
  contact_q_lanes<T, Arch>(km, b, z, z.ox, z.ov);
  for (int l = 0; l < W; ++l)
    if (sw[l] && b.state[l] == 1) // contact begins
      open_contact(b, l, z.q[l], event_time(b, l, m, k, z.t[l], cfg), m, z.sp[l], z.cp[l]);
}

} // namespace detail

/// handle_lane_step for the lanes of one full SIMD block with flagged[l] set, in lock step. Rounds: every lane
/// searching its interval classifies it (clear: the lane completes; bisection needed: the lane carries on alone in
/// resume_lane_step; a root: Hermite start); the Halley iterations of all lanes with a root share SIMD evaluations
/// until each has its root; all of them switch together, and one SIMD evaluation gives each its step end. Needs a
/// block without tangents or switch hook.
template <class T, class Arch>
void handle_batch_step(const ModalView<T>& km, const LaneView<T>& b, const PhaseView<T>& ph, const bool* flagged, int m,
                       int k, bool flip, const KernelConfig& cfg) {
  using namespace detail;
  using L = LaneMath<T, Arch>;
  using B = typename L::B;
  constexpr int W = L::W;
  const int n = km.n;
  const BatchEventBuffers<T> z(b.event_scratch, n, W);
  const T sk = ph.sin(k), ck = ph.cos(k), sk1 = ph.sin(k + 1), ck1 = ph.cos(k + 1);
  const size_t nw = static_cast<size_t>(n) * W;
  const T* xr = b.x_read(flip);
  const T* vr = b.v_read(flip);
  const T* xw = b.x_write(flip);
  const T* vw = b.v_write(flip);
  for (size_t i = 0; i < nw; i += W) {
    L::store(z.ox + i, L::load(xr + i)), L::store(z.ov + i, L::load(vr + i));
    L::store(z.ex + i, L::load(xw + i)), L::store(z.ev + i, L::load(vw + i));
  }
  LaneTask<T> task[W];
  bool root[W];
  int32_t written[W] = {}; // lanes that switched and completed: their step-end state (ex, ev) goes to the write buffer
  for (int l = 0; l < W; ++l) {
    z.os[l] = 0, z.sp[l] = sk, z.cp[l] = ck;
    if (flagged[l] && lane_step_admissible(b, l)) task[l].phase = LanePhase::Search;
  }
  auto samples = [&](int l, T s) { return Sample<T>{s, z.f[l], z.d[l], z.dd[l]}; };
  at_origin_lanes<T, Arch>(b, z, z.ox, z.ov, B(sk), B(ck));
  for (int l = 0; l < W; ++l) task[l].f0 = samples(l, 0);
  at_origin_lanes<T, Arch>(b, z, z.ex, z.ev, B(sk1), B(ck1));
  for (int l = 0; l < W; ++l) task[l].f1 = samples(l, b.h[l]);
  LaneState<T> o, end;
  for (;;) {
    bool any_root = false;
    for (int l = 0; l < W; ++l) { // classify every searching lane's interval
      LaneTask<T>& q = task[l];
      root[l] = false;
      if (q.phase != LanePhase::Search) continue;
      const SearchLimits<T> lim = search_limits(b, l);
      const Interval c = classify_interval(q.f0, q.f1, lim.M, lim.J, b.noise[l], lim.min_width, false);
      if (c == Interval::Root && q.events == kMaxEventsPerStep) {
        b.status[l] = kLaneEventStorm;
        q.phase = LanePhase::Idle;
      } else if (c == Interval::Root) {
        q.lo = q.f0, q.hi = q.f1, q.len = q.f1.s - q.f0.s, q.it = 0;
        q.phase = LanePhase::Root;
        root[l] = any_root = true;
      } else if (c == Interval::Clear) { // complete_lane_step, its state write-back deferred to the rows below
        const EventLane<T> lv{km, b, l, W, n, sk, ck, sk1, ck1};
        if (grazing_turn(q.f0, q.f1, m, cfg)) gather_lane(z.ox, z.ov, z.os[l], z.sp[l], z.cp[l], l, n, W, o);
        check_lane_step_end(lv, o, q.f0, q.f1, m, cfg);
        if (q.moved) b.fprev[l] = q.f1.f, written[l] = 1;
        q.phase = LanePhase::Idle;
      } else { // bisection needed (Split): the per-lane code carries on
        const EventLane<T> lv{km, b, l, W, n, sk, ck, sk1, ck1};
        gather_lane(z.ox, z.ov, z.os[l], z.sp[l], z.cp[l], l, n, W, o);
        gather_lane(z.ex, z.ev, b.h[l], sk1, ck1, l, n, W, end);
        resume_lane_step(lv, o, end, q.f0, q.f1, q.moved, q.events, m, k, flip, cfg);
        q.phase = LanePhase::Idle;
      }
    }
    if (!any_root) break;
    hermite_lanes<T, Arch>(task, root); // the Halley iterations start from the quintic Hermite roots
    for (int l = 0; l < W; ++l) root[l] = false;
    for (bool searching = true; searching;) { // Halley iterations until every lane has its root
      searching = false;
      bool active[W];
      for (int l = 0; l < W; ++l) {
        LaneTask<T>& q = task[l];
        z.t[l] = z.os[l];
        active[l] = q.phase == LanePhase::Root;
        if (active[l]) z.t[l] = q.t = bracket_guard(q.t, q.lo, q.hi);
      }
      evaluate_lanes<T, Arch>(b, z, active, sk, ck);
      alignas(64) T steps[W] = {};
      bool found[W] = {};
      for (int l = 0; l < W; ++l) {
        LaneTask<T>& q = task[l];
        if (q.phase != LanePhase::Root) continue;
        const Sample<T> p = samples(l, q.t);
        const Halley r = halley_step(q.lo, q.hi, q.len, search_limits(b, l).tol, q.it++, p, q.t, steps[l]);
        if (r == Halley::Next) {
          steps[l] = 0;
          searching = true;
          continue;
        }
        if (r == Halley::Done) steps[l] = 0; // the root is the sampled point
        found[l] = true;
        z.sp[l] = z.esp[l], z.cp[l] = z.ecp[l]; // the phase at the root: the sampled one, advanced as locate_root does
        if (r == Halley::DoneTaylor) advance_phase(z.sp[l], z.cp[l], b.omega[l] * steps[l]);
        q.phase = LanePhase::Switch;
        root[l] = true;
      }
      taylor_lanes<T, Arch>(b, z, steps, found);
    }
    for (int l = 0; l < W; ++l) z.t[l] = root[l] ? task[l].t : z.os[l];
    switch_lanes<T, Arch>(km, b, z, root, m, k, cfg, ph);
    at_origin_lanes<T, Arch>(b, z, z.ox, z.ov, L::load(z.sp), L::load(z.cp)); // f at the switch
    for (int l = 0; l < W; ++l) {
      z.t[l] = z.os[l];
      if (!root[l]) continue;
      task[l].f0 = samples(l, z.os[l]);
      task[l].f0.f = 0; // g = 0 at a switch by construction; drop the rounding residual
      z.t[l] = b.h[l];
    }
    evaluate_lanes<T, Arch>(b, z, root, sk, ck); // the step end after the switch
    for (int l = 0; l < W; ++l) {
      if (!root[l]) continue;
      for (int i = 0; i < n; ++i) z.ex[i * W + l] = z.ax[i * W + l], z.ev[i * W + l] = z.av[i * W + l];
      task[l].f1 = samples(l, b.h[l]);
      task[l].moved = true;
      ++task[l].events;
      task[l].phase = LanePhase::Search;
    }
  }
  const auto put = L::ones(written);
  T* xo = b.x_write(flip);
  T* vo = b.v_write(flip);
  for (size_t i = 0; i < nw; i += W) {
    L::store(xo + i, xsimd::select(put, L::load(z.ex + i), L::load(xo + i)));
    L::store(vo + i, xsimd::select(put, L::load(z.ev + i), L::load(vo + i)));
  }
}

} // namespace vs::kernel
