// The event handler of one SIMD block's flagged lanes in lock step: f at the step ends, the interval classification,
// the Hermite start and Halley steps, the exact evaluations of the root search and of the step end, and the T-map
// switch run in SIMD across the lanes (one lane per slot); the impact bookkeeping, grazing turns and the intervals that
// need bisection stay per lane, in the shared per-lane code. Reference: handle_lane_step on each lane, bit for bit
// (the same operations in the same order).
#pragma once

#include "kernels/exp_sincos_host.hpp"
#include "kernels/lane_event_code.hpp"
#include "kernels/lane_masks.hpp"
#include "kernels/refresh_bound_batch.hpp"
#include "kernels/undefined_operand_warnings.hpp"

#include <xsimd/xsimd.hpp>

#include <bit>
#include <cstdint>
#include <limits>
#include <type_traits>

namespace vs::kernel {

/// Scratch of the batch event handler for n modes and W lanes, carved from LaneView::event_scratch.
template <class T> struct BatchEventBuffers {
  T *ox, *ov;                     ///< [mode][lane] each lane's origin after a switch (before: the read buffer)
  T *ex, *ev;                     ///< [mode][lane] each lane's step end after a switch (before: the write buffer)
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

/// f, f', f'' of every lane of a block at one offset each, as rows [lane].
template <class T, int W> struct SampleRows {
  alignas(64) T s[W], f[W], d[W], dd[W];
  Sample<T> at(int l) const { return {s[l], f[l], d[l], dd[l]}; }
};

/// Every lane's progress through its event step in the batch handler, as rows [lane].
template <class T, int W> struct LaneTasks {
  SampleRows<T, W> f0, f1, lo, hi; ///< f at the origin and at the step end; the root bracket
  alignas(64) T len[W], t[W];      ///< initial bracket length; the next evaluation's offset
  alignas(64) T it[W], events[W];  ///< Halley iterations; switches so far in the step (whole numbers)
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
  static M from_bits(uint32_t k) { return LaneMasks<T, Arch>::from_bits(k); } ///< LaneMasks::from_bits
  static uint32_t bits(const M& m) { return LaneMasks<T, Arch>::bits(m); }    ///< LaneMasks::bits
};

// Lane l's state in buffers [mode][lane] (offset s) as the per-lane code's LaneState.
template <class T>
VS_HD void gather_lane(const T* x, const T* v, T s, T sp, T cp, int l, int n, int W, LaneState<T>& out) {
  for (int i = 0; i < n; ++i) out.x[i] = x[i * W + l], out.v[i] = v[i * W + l];
  out.s = s, out.sp = sp, out.cp = cp;
}

// EventLane::finish of every lane: f, f', f'' from the modal sums and the phase (sp, cp) into the rows f, d, dd.
template <class T, class Arch>
void finish_lanes(const LaneView<T>& b, typename LaneMath<T, Arch>::B g, typename LaneMath<T, Arch>::B gd,
                  typename LaneMath<T, Arch>::B gdd, typename LaneMath<T, Arch>::B sp, typename LaneMath<T, Arch>::B cp,
                  T* f, T* d, T* dd) {
  using L = LaneMath<T, Arch>;
  using B = typename L::B;
  const B gs = L::load(b.gs_cur), gc = L::load(b.gc_cur), om = L::load(b.omega), forcing = gs * sp + gc * cp;
  const B sigma = L::load(b.sigma_cur);
  g += forcing + L::load(b.g0_cur);
  gd += om * (gs * cp - gc * sp);
  gdd -= om * om * forcing;
  L::store(f, sigma * g);
  L::store(d, sigma * gd);
  L::store(dd, sigma * gdd);
}

// EventLane::at_origin of every lane at both ends of the step in one pass over the modes (in1: the lanes in state 1):
// (x0, v0) at phase (sp0, cp0) into the rows of r0, (x1, v1) at (sp1, cp1) into those of r1 (f, d, dd).
template <class T, class Arch, int W>
void at_step_ends_lanes(const LaneView<T>& b, const T* x0, const T* v0, const T* x1, const T* v1,
                        typename LaneMath<T, Arch>::B sp0, typename LaneMath<T, Arch>::B cp0,
                        typename LaneMath<T, Arch>::B sp1, typename LaneMath<T, Arch>::B cp1,
                        const typename LaneMath<T, Arch>::M& in1, SampleRows<T, W>& r0, SampleRows<T, W>& r1) {
  using L = LaneMath<T, Arch>;
  using B = typename L::B;
  B g0(T(0)), gd0(T(0)), gdd0(T(0)), g1(T(0)), gd1(T(0)), gdd1(T(0));
  for (int i = 0; i < b.n; ++i) {
    const size_t at = static_cast<size_t>(i) * W;
    const B psi = L::load(b.psi_cur + at), tz = L::pick(in1, b.two_zw, at), w2 = L::pick(in1, b.w2, at);
    const B xa = L::load(x0 + at), va = L::load(v0 + at), xb = L::load(x1 + at), vb = L::load(v1 + at);
    g0 += psi * xa;
    gd0 += psi * va;
    gdd0 -= psi * (tz * va + w2 * xa);
    g1 += psi * xb;
    gd1 += psi * vb;
    gdd1 -= psi * (tz * vb + w2 * xb);
  }
  finish_lanes<T, Arch>(b, g0, gd0, gdd0, sp0, cp0, r0.f, r0.d, r0.dd);
  finish_lanes<T, Arch>(b, g1, gd1, gdd1, sp1, cp1, r1.f, r1.d, r1.dd);
}

// exp and sincos of n entries as EventLane::evaluate takes them: the target's, or the SSE2 reference.
template <class T> void lane_exp_sincos(const LaneView<T>& b, T* decay, T* angle, int n, T* e, T* s, T* c) {
  if (b.exp_sincos)
    b.exp_sincos(decay, angle, n, e, s, c);
  else
    exp_sincos_host(decay, angle, n, e, s, c);
}

// EventLane::evaluate of the lanes of bit mask `active` (in1: the lanes in state 1): the state at offset z.t propagated
// exactly from the origin (rows ox, ov at z.os) into (ax, av), f and its derivatives there into z.f, z.d, z.dd (phase
// at the step start: sk, ck). Below AVX-512 the exp and sincos arguments of fewer than W active lanes are packed lane
// by lane, so that the batches carry no idle lanes; AVX-512 takes all W (packing them with compress and expand measured
// no faster in double and 2 % slower in float). Idle lanes compute with stale (finite) values; their results go unused.
// Origin: also EventLane::at_origin of the origin at its phase (z.sp, z.cp) into the rows of `at_origin`, in the
// same pass over the modes.
template <class T, class Arch, bool Origin = false, int W = LaneMath<T, Arch>::W>
void evaluate_lanes(const LaneView<T>& b, const BatchEventBuffers<T>& z, const T* ox, const T* ov, uint32_t active,
                    T sk, T ck, const typename LaneMath<T, Arch>::M& in1, SampleRows<T, W>* at_origin = nullptr) {
  using L = LaneMath<T, Arch>;
  using B = typename L::B;
  const int n = b.n, n1 = n + 1;
  const B t = L::load(z.t), dt = t - L::load(z.os);
  const size_t ph = static_cast<size_t>(n) * W;
  const int count = std::popcount(active);
  if (count == W || std::is_same_v<Arch, xsimd::avx512f>) {
    for (int i = 0; i < n; ++i) {
      const size_t at = static_cast<size_t>(i) * W;
      L::store(z.decay + at, -L::pick(in1, b.zw, at) * dt);
      L::store(z.angle + at, L::pick(in1, b.wd, at) * dt);
    }
    L::store(z.decay + ph, B(T(0)));
    L::store(z.angle + ph, L::load(b.omega) * t);
    lane_exp_sincos(b, z.decay, z.angle, n1 * W, z.e, z.sn, z.cs);
  } else {
    int lanes[W], a = 0;
    for_each_lane(active, [&](int l) { lanes[a++] = l; });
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
  B g(T(0)), gd(T(0)), gdd(T(0)), og(T(0)), ogd(T(0)), ogdd(T(0));
  for (int i = 0; i < n; ++i) {
    const size_t at = static_cast<size_t>(i) * W;
    const B e = L::load(z.e + at), c = L::load(z.cs + at), es = e * L::load(z.sn + at);
    const B ez = es * L::pick(in1, b.zw_wd, at);
    const B p11 = e * c + ez, p12 = es * L::pick(in1, b.inv_wd, at), p21 = -es * L::pick(in1, b.w2_wd, at);
    const B p22 = e * c - ez, x0 = L::load(ox + at), v0 = L::load(ov + at);
    const B x = p11 * x0 + p12 * v0, v = p21 * x0 + p22 * v0, psi = L::load(b.psi_cur + at);
    const B tz = L::pick(in1, b.two_zw, at), w2 = L::pick(in1, b.w2, at);
    g += psi * x;
    gd += psi * v;
    gdd -= psi * (tz * v + w2 * x);
    if constexpr (Origin) {
      og += psi * x0;
      ogd += psi * v0;
      ogdd -= psi * (tz * v0 + w2 * x0);
    }
    L::store(z.ax + at, x);
    L::store(z.av + at, v);
  }
  if constexpr (Origin)
    finish_lanes<T, Arch>(b, og, ogd, ogdd, L::load(z.sp), L::load(z.cp), at_origin->f, at_origin->d, at_origin->dd);
  const B cn = L::load(z.cs + ph), snn = L::load(z.sn + ph), sp = B(sk) * cn + B(ck) * snn;
  const B cp = B(ck) * cn - B(sk) * snn;
  L::store(z.esp, sp);
  L::store(z.ecp, cp);
  finish_lanes<T, Arch>(b, g, gd, gdd, sp, cp, z.f, z.d, z.dd);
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

// The root states of the lanes of `found` into (rx, rv): the evaluated state (ax, av) carried over steps[l] by
// taylor_advance where steps[l] != 0 (taylor_state of every such lane at once, without tangents).
template <class T, class Arch>
void taylor_lanes(const LaneView<T>& b, const BatchEventBuffers<T>& z, const T* steps,
                  const typename LaneMath<T, Arch>::M& put, const typename LaneMath<T, Arch>::M& in1) {
  using L = LaneMath<T, Arch>;
  using B = typename L::B;
  constexpr int W = L::W;
  const B d = L::load(steps);
  const auto move = d != B(T(0));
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

// std::min and std::max of every slot (b < a ? b : a and a < b ? b : a, NaN operands included).
template <class B> B min_of(const B& a, const B& b) {
  return xsimd::select(b < a, b, a);
}
template <class B> B max_of(const B& a, const B& b) {
  return xsimd::select(a < b, b, a);
}

/// One Sample per slot.
template <class T, class Arch> struct SampleBatch {
  using B = xsimd::batch<T, Arch>;
  B s, f, d, dd;
  template <int W> static SampleBatch load(const SampleRows<T, W>& r) {
    return {B::load_aligned(r.s), B::load_aligned(r.f), B::load_aligned(r.d), B::load_aligned(r.dd)};
  }
  /// This sample into every slot of `r`.
  template <int W> void store(SampleRows<T, W>& r) const {
    s.store_aligned(r.s), f.store_aligned(r.f), d.store_aligned(r.d), dd.store_aligned(r.dd);
  }
  /// This sample into the slots of `r` where `m`.
  template <int W> void store(SampleRows<T, W>& r, const xsimd::batch_bool<T, Arch>& m) const {
    xsimd::select(m, s, B::load_aligned(r.s)).store_aligned(r.s);
    xsimd::select(m, f, B::load_aligned(r.f)).store_aligned(r.f);
    xsimd::select(m, d, B::load_aligned(r.d)).store_aligned(r.d);
    xsimd::select(m, dd, B::load_aligned(r.dd)).store_aligned(r.dd);
  }
};

VS_UNDEFINED_OPERAND_WARNINGS_OFF
// excluded (kernels/lane_event_code.hpp) of every slot, in the same operations.
template <class T, class Arch>
xsimd::batch_bool<T, Arch> excluded_slots(const SampleBatch<T, Arch>& a, const SampleBatch<T, Arch>& b,
                                          const xsimd::batch<T, Arch>& M, const xsimd::batch<T, Arch>& noise) {
  using B = xsimd::batch<T, Arch>;
  const B zero(T(0));
  auto reach = [&](B f, const B& slope) {
    f = min_of(f - noise, zero);
    const B disc = xsimd::sqrt(slope * slope - B(T(2)) * M * f);
    const auto down = slope <= zero;
    return xsimd::select(down, disc - slope, B(T(-2)) * f) / xsimd::select(down, M, slope + disc);
  };
  return reach(a.f, a.d) + reach(b.f, -b.d) > b.s - a.s;
}

// cubic_max (kernels/lane_event_code.hpp) of every slot, in the same operations.
template <class T, class Arch>
xsimd::batch<T, Arch> cubic_max_slots(const xsimd::batch<T, Arch>& c0, const xsimd::batch<T, Arch>& c1,
                                      const xsimd::batch<T, Arch>& c2, const xsimd::batch<T, Arch>& c3,
                                      const xsimd::batch<T, Arch>& len) {
  using B = xsimd::batch<T, Arch>;
  auto p = [&](const B& t) { return c0 + t * (c1 + t * (c2 + t * c3)); };
  const B zero(T(0));
  B best = max_of(c0, p(len));
  const B disc = c2 * c2 - B(T(3)) * c3 * c1, sq = xsimd::sqrt(disc);
  const auto cubic = c3 > zero, neg = c2 < zero;
  const B num = xsimd::select(cubic, xsimd::select(neg, c1, -(c2 + sq)), -c1);
  const B den = xsimd::select(cubic, xsimd::select(neg, sq - c2, B(T(3)) * c3), B(T(2)) * c2);
  const B t = xsimd::select((cubic && disc > zero) || (!cubic && neg), num / den, B(T(-1)));
  return xsimd::select(t > zero && t < len, max_of(best, p(t)), best);
}

VS_UNDEFINED_OPERAND_WARNINGS_ON

// classify_interval (last = false) of the slots of `active`, interval [u, w] with lane limits (search_limits): the
// slots whose interval has a root to locate into `root`, those clear of crossings into `clear` (the rest: Split). The
// exclusion tests (square roots and divisions) run only if an active slot's decision needs them.
template <class T, class Arch>
void classify_slots(const LaneView<T>& b, const SampleBatch<T, Arch>& u, const SampleBatch<T, Arch>& w,
                    const xsimd::batch_bool<T, Arch>& active, xsimd::batch_bool<T, Arch>& root,
                    xsimd::batch_bool<T, Arch>& clear) {
  using B = xsimd::batch<T, Arch>;
  using M = xsimd::batch_bool<T, Arch>;
  const B zero(T(0)), two(T(2)), eps(std::numeric_limits<T>::epsilon());
  const B bound = max_of(B::load_aligned(b.curvature), B(std::numeric_limits<T>::min())), J = B::load_aligned(b.jerk);
  const B noise = B::load_aligned(b.noise), min_width = B::load_aligned(b.h) * B(T(64)) * eps;
  const B len = w.s - u.s, half = len / two;
  const auto narrow = len <= min_width;
  // Root side: monotone, or single_crossing.
  const auto monotone = u.d > zero && w.d > zero && u.d + w.d > bound * len;
  const auto rising = min_of(u.d, u.d + half * (u.dd - J * half / two)) > zero &&
                      min_of(w.d, w.d - half * (w.dd + J * half / two)) > zero;
  const auto convex = u.dd - J * half > zero && w.dd - J * half > zero;
  const auto empty = len <= zero, above = w.f > noise;
  root = !empty && above && (monotone || rising || convex || narrow);
  // Clear side: excluded, or excluded_cubic, for the active slots that are neither empty, above nor narrow.
  const M open = active && !empty && !above && !narrow;
  M excluded(false), cubic(false);
  if (xsimd::any(open)) {
    excluded = excluded_slots(u, w, bound, noise);
    if (xsimd::any(open && !excluded)) {
      const B j6 = J / B(T(6));
      cubic = cubic_max_slots<T, Arch>(u.f - noise, u.d, u.dd / two, j6, half) < zero &&
              cubic_max_slots<T, Arch>(w.f - noise, -w.d, w.dd / two, j6, half) < zero;
    }
  }
  clear = empty || (!above && (excluded || cubic || narrow));
}

// bracket_guard (kernels/lane_event_code.hpp) of every slot's t in its bracket (lo, hi).
template <class T, class Arch>
xsimd::batch<T, Arch> bracket_guard_slots(xsimd::batch<T, Arch> t, const SampleBatch<T, Arch>& lo,
                                          const SampleBatch<T, Arch>& hi) {
  using B = xsimd::batch<T, Arch>;
  const B width = hi.s - lo.s;
  t = xsimd::select(!(t > lo.s && t < hi.s), lo.s - lo.f * width / (hi.f - lo.f), t);
  return xsimd::select(!(t > lo.s && t < hi.s), lo.s + width / B(T(2)), t);
}

/// What halley_step decided for every slot, as masks.
template <class T, class Arch> struct HalleySlots {
  xsimd::batch_bool<T, Arch> next, taylor; ///< Halley::Next, Halley::DoneTaylor (the rest: Halley::Done)
};

// halley_step (kernels/lane_event_code.hpp) of the slots in `act` after the exact sample p at their t: the brackets
// (lo, hi), t and the iteration counts `it` updated there; `step` gets the Taylor step of the DoneTaylor slots, 0
// elsewhere.
template <class T, class Arch, int W>
HalleySlots<T, Arch> halley_slots(LaneTasks<T, W>& tk, const BatchEventBuffers<T>& z, const LaneView<T>& b,
                                  const xsimd::batch_bool<T, Arch>& act, T* step) {
  using B = xsimd::batch<T, Arch>;
  using S = SampleBatch<T, Arch>;
  const B zero(T(0)), two(T(2)), eps(std::numeric_limits<T>::epsilon()), h = B::load_aligned(b.h);
  const B tol = b.root_tolerance > 0 ? h * B(static_cast<T>(b.root_tolerance)) : h * B(T(4)) * eps;
  const B t = B::load_aligned(tk.t), it = B::load_aligned(tk.it);
  const S p{t, B::load_aligned(z.f), B::load_aligned(z.d), B::load_aligned(z.dd)};
  const auto moving = act && p.f != zero; // p.f == 0: Done, the bracket kept
  const auto up = p.f > zero;
  p.store(tk.hi, moving && up);
  p.store(tk.lo, moving && !up);
  const S lo = S::load(tk.lo), hi = S::load(tk.hi);
  const B den = two * p.d * p.d - p.f * p.dd;
  const auto halley = den > zero, newton = p.d > zero;
  const B next = xsimd::select(halley || newton,
                               t - xsimd::select(halley, two * p.f * p.d, p.f) / xsimd::select(halley, den, p.d), t);
  const B s = next - t;
  const auto done = !moving || xsimd::abs(s) <= tol || hi.s - lo.s <= tol || it == B(T(99));
  const auto go = act && !done; // t moves to the next iterate
  const auto taylor =
      go && xsimd::abs(s) <= B(taylor_finish<T>()) * B::load_aligned(tk.len) && next > lo.s && next < hi.s;
  xsimd::select(go, next, t).store_aligned(tk.t);
  xsimd::select(act, it + B(T(1)), it).store_aligned(tk.it);
  xsimd::select(taylor, s, zero).store_aligned(step);
  return {go && !taylor, taylor};
}

// hermite_root of the bracket (lo, hi) of every lane with act[l], into its task's t: the same Newton iteration on
// the quintic, lane by lane in SIMD slots (each lane's iterates and stopping point as in the per-lane code).
template <class T, class Arch, int W>
void hermite_lanes(LaneTasks<T, W>& tk, const typename LaneMath<T, Arch>::M& act) {
  using L = LaneMath<T, Arch>;
  using B = typename L::B;
  using M = typename L::M;
  using S = SampleBatch<T, Arch>;
  const S lo_s = S::load(tk.lo), hi_s = S::load(tk.hi);
  const B zero(T(0)), one(T(1));
  const S a{xsimd::select(act, lo_s.s, zero), xsimd::select(act, lo_s.f, -one), xsimd::select(act, lo_s.d, one),
            xsimd::select(act, lo_s.dd, zero)};
  const S b{xsimd::select(act, hi_s.s, one), xsimd::select(act, hi_s.f, one), xsimd::select(act, hi_s.d, one),
            xsimd::select(act, hi_s.dd, zero)};
  const B a_s = a.s, len = b.s - a_s, two(T(2)), half_div(T(2));
  const B f0 = a.f, d0 = a.d * len, c0 = a.dd * len * len / half_div;
  const B f1 = b.f, d1 = b.d * len, c1 = b.dd * len * len / half_div;
  const B r0 = f1 - f0 - d0 - c0, r1 = d1 - d0 - two * c0, r2 = two * c1 - two * c0;
  const B k3 = B(T(10)) * r0 - B(T(4)) * r1 + r2 / two, k4 = B(T(-15)) * r0 + B(T(7)) * r1 - r2;
  const B k5 = B(T(6)) * r0 - B(T(3)) * r1 + r2 / two;
  const B stop(hermite_stop<T>()), three(T(3)), four(T(4)), five(T(5));
  B lo(T(0)), hi(T(1)), u = f0 / (f0 - f1), root(T(0));
  M done = !act;
  for (int it = 0; it < 60 && !xsimd::all(done); ++it) {
    const B p = f0 + u * (d0 + u * (c0 + u * (k3 + u * (k4 + u * k5))));
    const B dp = d0 + u * (two * c0 + u * (three * k3 + u * (four * k4 + u * five * k5)));
    const M pos = p > B(T(0));
    hi = xsimd::select(pos && !done, u, hi);
    lo = xsimd::select(!pos && !done, u, lo);
    B next = xsimd::select(dp != B(T(0)), u - p / dp, (lo + hi) / two);
    const M conv = xsimd::abs(next - u) <= stop && !done;
    root = xsimd::select(conv, a_s + len * next, root);
    done = done || conv;
    next = xsimd::select(!(next > lo && next < hi), (lo + hi) / two, next);
    u = xsimd::select(done, u, next);
  }
  root = xsimd::select(done && act, root, a_s + len * u);
  xsimd::select(act, root, L::load(tk.t)).store_aligned(tk.t);
}

// The streaming loop's propagators (phi_cur) of the lanes of bit mask `lanes` from their current states' (b.state):
// enter_state's copy of them, taken once per handler call instead of at every switch (no event code reads them).
template <class T, class Arch> void select_propagators(const LaneView<T>& b, uint32_t lanes) {
  using L = LaneMath<T, Arch>;
  constexpr int W = L::W;
  const uint32_t st1 = LaneMasks<T, Arch>::nonzero(b.state);
  const auto to1 = L::from_bits(lanes & st1), to0 = L::from_bits(lanes & ~st1);
  const T *p0 = b.phi[0], *p1 = b.phi[1];
  T* cur = b.phi_cur;
  const size_t rows = static_cast<size_t>(4 * b.n) * W;
  for (size_t r = 0; r < rows; r += W)
    L::store(cur + r, xsimd::select(to1, L::load(p1 + r), xsimd::select(to0, L::load(p0 + r), L::load(cur + r))));
}

// enter_state (without the bound refresh and the propagators: select_propagators) of every lane of bit mask sw into
// the other state (st1: the lanes in state 1 before): the current tables selected from the two states' in SIMD rows
// instead of copied lane by lane.
template <class T, class Arch>
void enter_other_states(const ModalView<T>& km, const LaneView<T>& b, uint32_t sw, uint32_t st1) {
  using L = LaneMath<T, Arch>;
  using B = typename L::B;
  using M = typename L::M;
  constexpr int W = L::W;
  const int n = b.n;
  for_each_lane(sw, [&](int l) { b.state[l] = 1 - b.state[l]; });
  const M in1 = L::from_bits(sw & ~st1), in0 = L::from_bits(sw & st1);
  auto pick = [&](const B& cur, const B& s0, const B& s1) {
    return xsimd::select(in1, s1, xsimd::select(in0, s0, cur));
  };
  for (int i = 0; i < n; ++i) {
    T* row = b.psi_cur + static_cast<size_t>(i) * W;
    L::store(row, pick(L::load(row), B(km.psi(0, i)), B(km.psi(1, i))));
  }
  L::store(b.gs_cur, pick(L::load(b.gs_cur), L::load(b.gs[0]), L::load(b.gs[1])));
  L::store(b.gc_cur, pick(L::load(b.gc_cur), L::load(b.gc[0]), L::load(b.gc[1])));
  L::store(b.g0_cur, pick(L::load(b.g0_cur), L::load(b.g0[0]), L::load(b.g0[1])));
  L::store(b.sigma_cur, pick(L::load(b.sigma_cur), B(T(-1)), B(T(1))));
}

// switch_state (without tangents or hook) of the lanes of bit mask sw (st1: those in state 1) at their roots (state rx,
// rv at offset z.t, phase z.sp, z.cp): contacts closed and opened, the switched state into the origin (ox, ov, z.os)
// and the lane's tables (enter_state). Every lane's ox, ov, ax, av, rx and rv are overwritten; ex and ev are kept.
template <class T, class Arch>
void switch_lanes(const ModalView<T>& km, const LaneView<T>& b, const BatchEventBuffers<T>& z, uint32_t sw,
                  uint32_t st1, int m, int k, const KernelConfig& cfg, const PhaseView<T>& ph) {
  using L = LaneMath<T, Arch>;
  using B = typename L::B;
  constexpr int W = L::W;
  const int n = b.n;
  if (sw & st1) contact_q_lanes<T, Arch>(km, b, z, z.rx, z.rv); // only the closing contacts read it
  for_each_lane(sw & st1, [&](int l) {                          // release: close the open contact
    const EventLane<T> lv{km, b, l, W, n, ph.sin(k), ph.cos(k), ph.sin(k + 1), ph.cos(k + 1)};
    close_contact(lv, z.q[l], event_time(b, l, m, k, z.t[l], cfg), z.sp[l], z.cp[l], cfg);
  });
  const auto in1 = L::from_bits(st1), f0m = !in1;
  const B om = L::load(b.omega), sp = L::load(z.sp), cp = L::load(z.cp);
  for (int i = 0; i < n; ++i) { // eta, eta' in the state switched from, into (ax, av)
    const size_t at = static_cast<size_t>(i) * W;
    const B P = L::pick(in1, b.P, at), Q = L::pick(in1, b.Q, at);
    L::store(z.ax + at, L::load(z.rx + at) + P * sp + Q * cp + L::pick(in1, b.eta_c, at));
    L::store(z.av + at, L::load(z.rv + at) + om * (P * cp - Q * sp));
  }
  const int dirs[2] = {std::popcount(sw & ~st1), std::popcount(sw & st1)}; // switching from state 0, from state 1
  // T01 (from 0) or T10 = T01^T (from 1) into (rx, rv), free once read above (not into (ex, ev): they hold the step
  // ends of lanes that completed in this round).
  for (int p = 0; p < n; ++p) {
    B e(T(0)), ed(T(0));
    for (int q = 0; q < n; ++q) {
      const B t = dirs[1] == 0   ? B(km.t01(p, q))
                  : dirs[0] == 0 ? B(km.t01(q, p))
                                 : xsimd::select(f0m, B(km.t01(p, q)), B(km.t01(q, p)));
      e += t * L::load(z.ax + static_cast<size_t>(q) * W);
      ed += t * L::load(z.av + static_cast<size_t>(q) * W);
    }
    L::store(z.rx + static_cast<size_t>(p) * W, e);
    L::store(z.rv + static_cast<size_t>(p) * W, ed);
  }
  for (int i = 0; i < n; ++i) { // homogeneous coordinates in the state switched to, into the origin
    const size_t at = static_cast<size_t>(i) * W;
    const B P = L::pick(f0m, b.P, at), Q = L::pick(f0m, b.Q, at);
    L::store(z.ox + at, L::load(z.rx + at) - (P * sp + Q * cp + L::pick(f0m, b.eta_c, at)));
    L::store(z.ov + at, L::load(z.rv + at) - om * (P * cp - Q * sp));
  }
  L::store(z.os, xsimd::select(L::from_bits(sw), L::load(z.t), L::load(z.os)));
  for_each_lane(sw, [&](int l) { ++b.switches[l]; });
  enter_other_states<T, Arch>(km, b, sw, st1);
  refresh_bound_batch<T, Arch>(km, b, z.ox, z.ov, L::from_bits(sw));
  if (sw & ~st1) contact_q_lanes<T, Arch>(km, b, z, z.ox, z.ov); // only the opening contacts read it
  for_each_lane(sw & ~st1, [&](int l) {                          // contact begins
    open_contact(b, l, z.q[l], event_time(b, l, m, k, z.t[l], cfg), m, z.sp[l], z.cp[l]);
  });
}

} // namespace detail

namespace detail {

VS_UNDEFINED_OPERAND_WARNINGS_OFF
// lane_step_admissible (kernels/lane_event_code.hpp) of the lanes of bit mask `lanes` at once: the admissible ones,
// the others flagged as it flags them.
template <class T, class Arch> uint32_t admissible_lanes(const LaneView<T>& b, uint32_t lanes) {
  using L = LaneMath<T, Arch>;
  using B = typename L::B;
  static_assert(kLaneOk == 0, "status 0: ok");
  lanes &= ~LaneMasks<T, Arch>::nonzero(b.status);
  const B gs = L::load(b.gs[0]), gc = L::load(b.gc[0]);
  const B linear = xsimd::sqrt(gs * gs + gc * gc) + xsimd::abs(L::load(b.g0[0]));
  const T unit = std::max(static_cast<T>(b.resolution), 32 * std::numeric_limits<T>::epsilon());
  const uint32_t finite = L::bits(xsimd::isfinite(L::load(b.curvature)));
  const uint32_t diverged = finite & L::bits(linear > B(T(0)) && L::load(b.noise) > B(T(1e6) * unit) * linear);
  for_each_lane(lanes & ~finite, [&](int l) { b.status[l] = kLaneNonFinite; });
  for_each_lane(lanes & diverged, [&](int l) { b.status[l] = kLaneDiverged; });
  return lanes & finite & ~diverged;
}
VS_UNDEFINED_OPERAND_WARNINGS_ON

} // namespace detail

/// handle_lane_step for the lanes of bit mask `flagged` of one full SIMD block, in lock step. Rounds: every lane
/// searching its interval classifies it (clear: the lane completes; bisection needed: the lane carries on alone in
/// resume_lane_step; a root: Hermite start); the Halley iterations of all lanes with a root share SIMD evaluations
/// until each has its root; all of them switch together, and one SIMD evaluation gives each its step end. Needs a
/// block without tangents or switch hook.
template <class T, class Arch>
void handle_batch_step(const ModalView<T>& km, const LaneView<T>& b, const PhaseView<T>& ph, uint32_t flagged, int m,
                       int k, bool flip, const KernelConfig& cfg) {
  using namespace detail;
  using L = LaneMath<T, Arch>;
  using B = typename L::B;
  using M = typename L::M;
  using S = SampleBatch<T, Arch>;
  constexpr int W = L::W;
  const int n = km.n;
  const BatchEventBuffers<T> z(b.event_scratch, n, W);
  const T sk = ph.sin(k), ck = ph.cos(k), sk1 = ph.sin(k + 1), ck1 = ph.cos(k + 1);
  const size_t nw = static_cast<size_t>(n) * W;
  // Each lane's origin and step end: the block's read and write buffers until the first switch, then z's rows.
  const T *ox = b.x_read(flip), *ov = b.v_read(flip);
  const T *ex = b.x_write(flip), *ev = b.v_write(flip);
  const B zero(T(0)), one(T(1)), h = L::load(b.h);
  L::store(z.os, zero), L::store(z.sp, B(sk)), L::store(z.cp, B(ck));
  uint32_t st1 = LaneMasks<T, Arch>::nonzero(b.state); // lanes in state 1
  M in1 = L::from_bits(st1);
  uint32_t search = admissible_lanes<T, Arch>(b, flagged); // lanes classifying their interval
  uint32_t moved = 0, written = 0; // lanes that switched; those of them completed (step end to the write buffer)
  // Samples of every lane at offsets s from the last evaluate_lanes.
  auto sampled = [&](const B& s) { return S{s, L::load(z.f), L::load(z.d), L::load(z.dd)}; };
  LaneTasks<T, W> tk; // every row is stored before it is read
  at_step_ends_lanes<T, Arch, W>(b, ox, ov, ex, ev, B(sk), B(ck), B(sk1), B(ck1), in1, tk.f0, tk.f1);
  L::store(tk.f0.s, zero), L::store(tk.f1.s, h);
  S::load(tk.f0).store(tk.lo), S::load(tk.f1).store(tk.hi);
  L::store(tk.len, zero), L::store(tk.t, zero), L::store(tk.it, zero), L::store(tk.events, zero);
  LaneState<T> o, end;
  while (search != 0) {
    // Origins beyond the level (beyond_level) and moving back are classified from the level (clear_from_level);
    // where that does not clear them, they carry on in the per-lane code, as intervals to bisect do.
    S from = S::load(tk.f0);
    const uint32_t beyond = search & L::bits(from.f > L::load(b.noise));
    const uint32_t back = beyond & L::bits(from.d < zero);
    from.f = xsimd::select(L::from_bits(back), zero, from.f);
    M is_root, is_clear; // classify every lane's interval; the searching lanes act on it
    classify_slots<T, Arch>(b, from, S::load(tk.f1), L::from_bits(search), is_root, is_clear);
    uint32_t roots = L::bits(is_root) & search & ~beyond;
    const uint32_t clears = L::bits(is_clear) & search & ~roots & (~beyond | back),
                   splits = search & ~roots & ~clears;
    const uint32_t storms = roots & L::bits(L::load(tk.events) == B(T(kMaxEventsPerStep)));
    roots &= ~storms;
    for_each_lane(storms, [&](int l) { b.status[l] = kLaneEventStorm; });
    if (clears != 0) { // check_lane_step_end, the step-end state write-back deferred to the rows below
      const B f1 = L::load(tk.f1.f), d0 = L::load(tk.f0.d), d1 = L::load(tk.f1.d);
      for_each_lane(clears & ~L::bits(xsimd::isfinite(f1)), [&](int l) { b.status[l] = kLaneNonFinite; });
      const uint32_t turns = m >= cfg.transient ? clears & L::bits(d0 > zero && d1 < zero) : 0; // grazing_turn
      for_each_lane(turns, [&](int l) {
        const EventLane<T> lv{km, b, l, W, n, sk, ck, sk1, ck1};
        gather_lane(ox, ov, z.os[l], z.sp[l], z.cp[l], l, n, W, o);
        b.approach[l] = std::min(b.approach[l], -turning_max(lv, o, tk.f0.at(l), tk.f1.at(l)));
      });
      const uint32_t done = clears & moved;
      L::store(b.fprev, xsimd::select(L::from_bits(done), f1, L::load(b.fprev)));
      written |= done;
    }
    for_each_lane(splits, [&](int l) { // bisection needed: the per-lane code carries on
      const EventLane<T> lv{km, b, l, W, n, sk, ck, sk1, ck1};
      gather_lane(ox, ov, z.os[l], z.sp[l], z.cp[l], l, n, W, o);
      gather_lane(ex, ev, b.h[l], sk1, ck1, l, n, W, end);
      resume_lane_step(lv, o, end, tk.f0.at(l), tk.f1.at(l), (moved >> l & 1) != 0, static_cast<int>(tk.events[l]), m,
                       k, flip, cfg);
    });
    search = roots;
    if (roots == 0) break;
    const M started = L::from_bits(roots);
    const S f0 = S::load(tk.f0), f1 = S::load(tk.f1);
    f0.store(tk.lo, started);
    f1.store(tk.hi, started);
    L::store(tk.len, xsimd::select(started, f1.s - f0.s, L::load(tk.len)));
    L::store(tk.it, xsimd::select(started, zero, L::load(tk.it)));
    hermite_lanes<T, Arch>(tk, started);      // the Halley iterations start from the quintic Hermite roots
    for (M act = started; xsimd::any(act);) { // Halley iterations until every lane has its root
      const B t = xsimd::select(act, bracket_guard_slots<T, Arch>(L::load(tk.t), S::load(tk.lo), S::load(tk.hi)),
                                L::load(tk.t));
      L::store(tk.t, t);
      L::store(z.t, xsimd::select(act, t, L::load(z.os)));
      evaluate_lanes<T, Arch>(b, z, ox, ov, L::bits(act), sk, ck, in1);
      alignas(64) T steps[W];
      const HalleySlots<T, Arch> r = halley_slots<T, Arch>(tk, z, b, act, steps);
      const M found = act && !r.next;
      // The phase at the root: the sampled one, advanced as locate_root does past a Taylor step.
      const B a = L::load(b.omega) * L::load(steps), s0 = L::load(z.esp), c0 = L::load(z.ecp);
      const B sa = a - a * a * a / B(T(6)), ca = one - a * a / B(T(2));
      const B spr = xsimd::select(r.taylor, s0 * ca + c0 * sa, s0),
              cpr = xsimd::select(r.taylor, c0 * ca - s0 * sa, c0);
      L::store(z.sp, xsimd::select(found, spr, L::load(z.sp)));
      L::store(z.cp, xsimd::select(found, cpr, L::load(z.cp)));
      if (xsimd::any(found)) taylor_lanes<T, Arch>(b, z, steps, found, in1);
      act = r.next;
    }
    L::store(z.t, xsimd::select(started, L::load(tk.t), L::load(z.os)));
    switch_lanes<T, Arch>(km, b, z, roots, st1, m, k, cfg, ph);
    ox = z.ox, ov = z.ov;
    in1 = L::from_bits(st1 ^= roots);
    L::store(z.t, xsimd::select(started, h, L::load(z.os)));
    SampleRows<T, W> origin; // f at the switch, with the step end after it
    evaluate_lanes<T, Arch, true>(b, z, ox, ov, roots, sk, ck, in1, &origin);
    S{L::load(z.os), L::load(origin.f), L::load(origin.d), L::load(origin.dd)}.store(tk.f0, started); // at the switch
    for (size_t i = 0; i < nw; i += W) {
      L::store(z.ex + i, xsimd::select(started, L::load(z.ax + i), L::load(ex + i)));
      L::store(z.ev + i, xsimd::select(started, L::load(z.av + i), L::load(ev + i)));
    }
    ex = z.ex, ev = z.ev;
    sampled(h).store(tk.f1, started);
    L::store(tk.events, xsimd::select(started, L::load(tk.events) + one, L::load(tk.events)));
    moved |= roots;
  }
  if (moved != 0) select_propagators<T, Arch>(b, moved);
  if (written == 0) return;
  const M put = L::from_bits(written);
  T* xo = b.x_write(flip);
  T* vo = b.v_write(flip);
  for (size_t i = 0; i < nw; i += W) {
    L::store(xo + i, xsimd::select(put, L::load(z.ex + i), L::load(xo + i)));
    L::store(vo + i, xsimd::select(put, L::load(z.ev + i), L::load(vo + i)));
  }
}

} // namespace vs::kernel
