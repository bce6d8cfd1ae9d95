// Per-lane event handling shared by the CPU and the GPU: rigorous crossing exclusion, root location, T-map switch
// and impulse, and the grazing approach.
#pragma once

#include "kernels/exp_sincos.hpp"
#ifndef __CUDACC__
#include "kernels/exp_sincos_host.hpp"
#endif
#include "kernels/lane_state.hpp"
#include "kernels/lane_view.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace vs::kernel {

namespace detail {

inline constexpr int kMaxEventsPerStep = 1024;
inline constexpr int kStackDepth = 64;
inline constexpr int kMaxBisections = 4096; ///< exact evaluations one step's crossing search may spend

/// A lane's homogeneous state at offset s from the step start, the excitation phase there, and the propagator
/// (p11, p12, p21, p22 per mode) that carried it there from the origin it was evaluated from.
template <class T> struct LaneState {
  T x[kMaxModes], v[kMaxModes];
  T phi[4][kMaxModes];
  T s = 0;
  T sp = 0, cp = 1; ///< sin and cos of the excitation phase at s
};

/// (sp, cp) turned on by the small angle a (|a| < 1e-4: sin and cos from their Taylor series to rounding level).
template <class T> VS_HD void advance_phase(T& sp, T& cp, T a) {
  const T sa = a - a * a * a / 6, ca = 1 - a * a / 2, s0 = sp;
  sp = s0 * ca + cp * sa;
  cp = cp * ca - s0 * sa;
}

/// f = sigma g and its derivatives at one offset.
template <class T> struct Sample {
  T s, f, d, dd; ///< offset, f, f', f''
};

/// Lane l of a view at the start of one step, as the scalar event code reads it.
template <class T> struct EventLane {
  const ModalView<T>& km;
  const LaneView<T>& b;
  int l, W, n;
  T sk, ck;    ///< excitation phase at the step start
  T sk1, ck1;  ///< excitation phase at the step end
  T sense = 1; ///< -1: the samples are of -f (the search for f's way back below zero)

  VS_HD int st() const { return b.state[l]; }
  VS_HD T sigma() const { return sense * b.sigma_cur[l]; }
  VS_HD EventLane reversed() const {
    EventLane r = *this;
    r.sense = -sense;
    return r;
  }

  // f and f' at the origin's own time (no propagation).
  VS_HD Sample<T> at_origin(const LaneState<T>& o) const {
    const int j = st();
    T g = 0, gd = 0, gdd = 0;
    for (int i = 0; i < n; ++i) {
      const size_t at = static_cast<size_t>(i) * W + l;
      const T psi = km.psi(j, i);
      g += psi * o.x[i];
      gd += psi * o.v[i];
      gdd -= psi * (b.two_zw[j][at] * o.v[i] + b.w2[j][at] * o.x[i]);
    }
    return finish(o.s, g, gd, gdd, o.sp, o.cp);
  }

  // f and f' at offset s, propagating exactly from the origin; the state there goes to `out` if given.
  VS_HD Sample<T> evaluate(const LaneState<T>& o, T s, LaneState<T>* out) const {
    const int j = st();
    const T dt = s - o.s;
    alignas(16) T decay[kModeSlots], angle[kModeSlots], ex[kModeSlots], sn_[kModeSlots], cs_[kModeSlots];
    for (int i = 0; i < n; ++i) {
      const size_t at = static_cast<size_t>(i) * W + l;
      decay[i] = -b.zw[j][at] * dt;
      angle[i] = b.wd[j][at] * dt;
    }
    decay[n] = 0; // slot n: the excitation phase advance
    angle[n] = b.omega[l] * s;
#ifndef __CUDA_ARCH__
    if (b.exp_sincos)
      b.exp_sincos(decay, angle, n + 1, ex, sn_, cs_);
    else
#endif
      exp_sincos(decay, angle, n + 1, ex, sn_, cs_);
    T g = 0, gd = 0, gdd = 0;
    for (int i = 0; i < n; ++i) {
      const size_t at = static_cast<size_t>(i) * W + l;
      const T e = ex[i], c = cs_[i], sn = sn_[i], psi = km.psi(j, i);
      const T es = e * sn, ez = es * b.zw_wd[j][at];
      const T p11 = e * c + ez, p12 = es * b.inv_wd[j][at], p21 = -es * b.w2_wd[j][at], p22 = e * c - ez;
      const T x = p11 * o.x[i] + p12 * o.v[i];
      const T v = p21 * o.x[i] + p22 * o.v[i];
      g += psi * x;
      gd += psi * v;
      gdd -= psi * (b.two_zw[j][at] * v + b.w2[j][at] * x);
      if (out) {
        out->x[i] = x, out->v[i] = v;
        out->phi[0][i] = p11, out->phi[1][i] = p12, out->phi[2][i] = p21, out->phi[3][i] = p22;
      }
    }
    const T sp = sk * cs_[n] + ck * sn_[n], cp = ck * cs_[n] - sk * sn_[n];
    if (out) out->s = s, out->sp = sp, out->cp = cp;
    return finish(s, g, gd, gdd, sp, cp);
  }

  // f and its derivatives from the modal sums and the excitation phase (sp, cp) at offset s.
  VS_HD Sample<T> finish(T s, T g, T gd, T gdd, T sp, T cp) const {
    const T gs = b.gs_cur[l], gc = b.gc_cur[l], om = b.omega[l], forcing = gs * sp + gc * cp;
    g += forcing + b.g0_cur[l];
    gd += om * (gs * cp - gc * sp);
    gdd -= om * om * forcing;
    return {s, sigma() * g, sigma() * gd, sigma() * gdd};
  }
};

// No crossing of f = 0 inside [a, b] when both ends are <= 0 and |f''| <= M: the two Taylor bounds
// f(a + t) <= f_a + d_a t + M t^2 / 2 and f(b - t) <= f_b - d_b t + M t^2 / 2 stay negative on overlapping ranges.
// Only crossings that exceed the resolution `noise` count: the bounds are tested against that level.
template <class T> VS_HD bool excluded(const Sample<T>& a, const Sample<T>& b, T M, T noise) {
  auto reach = [M, noise](T f, T slope) { // largest t with f + slope t + M t^2/2 < noise, for f <= noise
    f = std::min(f - noise, T(0));
    const T disc = std::sqrt(slope * slope - 2 * M * f);
    return slope <= 0 ? (disc - slope) / M : (-2 * f) / (slope + disc);
  };
  return reach(a.f, a.d) + reach(b.f, -b.d) > b.s - a.s;
}

// Largest value of c0 + c1 t + c2 t^2 + c3 t^3 (c3 >= 0) over t in [0, len]: at an end or at the local maximum.
template <class T> VS_HD T cubic_max(T c0, T c1, T c2, T c3, T len) {
  auto p = [=](T t) { return c0 + t * (c1 + t * (c2 + t * c3)); };
  T best = std::max(c0, p(len));
  T t = -1; // the local maximum: the smaller root of c1 + 2 c2 t + 3 c3 t^2 (computed without cancellation)
  if (c3 > 0) {
    const T disc = c2 * c2 - 3 * c3 * c1;
    if (disc > 0) t = c2 < 0 ? c1 / (std::sqrt(disc) - c2) : -(c2 + std::sqrt(disc)) / (3 * c3);
  } else if (c2 < 0) {
    t = -c1 / (2 * c2);
  }
  if (t > 0 && t < len) best = std::max(best, p(t));
  return best;
}

// No crossing of f = noise inside [a, b] by the cubic Taylor bounds from both ends, each over half the interval:
// f(a + t) <= f_a + d_a t + dd_a t^2 / 2 + J t^3 / 6 and f(b - t) <= f_b - d_b t + dd_b t^2 / 2 + J t^3 / 6, with
// |f'''| <= J. Tighter than `excluded` on short intervals and near a turning point (a graze), where f'' is known.
template <class T> VS_HD bool excluded_cubic(const Sample<T>& a, const Sample<T>& b, T J, T noise) {
  const T half = (b.s - a.s) / 2;
  return cubic_max(a.f - noise, a.d, a.dd / 2, J / 6, half) < 0 &&
         cubic_max(b.f - noise, -b.d, b.dd / 2, J / 6, half) < 0;
}

// A single upward crossing in [a, b] (from f_a <= noise to f_b > noise) when f is increasing or convex throughout:
// by |f'''| <= J, f'(a + t) >= d_a + dd_a t - J t^2 / 2 and f''(a + t) >= dd_a - J t over the first half, mirrored
// from b over the second; where either lower bound stays positive on both halves, no second crossing fits.
template <class T> VS_HD bool single_crossing(const Sample<T>& a, const Sample<T>& b, T J) {
  const T half = (b.s - a.s) / 2;
  const bool rising =
      std::min(a.d, a.d + half * (a.dd - J * half / 2)) > 0 && std::min(b.d, b.d - half * (b.dd + J * half / 2)) > 0;
  return rising || (a.dd - J * half > 0 && b.dd - J * half > 0);
}

// Halley correction (a fraction of the bracket) below which locate_root finishes by a Taylor step instead of another
// exact evaluation: 1e-5 in double, where the error left, by cubic convergence ~1e-15 and by the third-order Taylor
// step (w d)^4 / 24 ~ 1e-16 for modes up to w h = 25, is at rounding; the same two bounds scaled to the precision's
// epsilon (the Taylor one, as its 4th root, is the smaller): 1e-3 in float, 1e-6 in long double.
template <class T> VS_HD constexpr T taylor_finish() {
  constexpr int digits = std::numeric_limits<T>::digits;
  return digits <= 24 ? T(1e-3) : digits <= 53 ? T(1e-5) : T(1e-6);
}

// Newton step (a fraction of the bracket) below which hermite_root stops: its next iterate is then within ~1e-14 of
// the quintic's root, far inside the taylor_finish() of the bracket that lets the first exact Halley evaluation
// finish; the Halley step, not this start, sets the root's accuracy.
template <class T> VS_HD constexpr T hermite_stop() {
  return std::max(T(1e-7), 4 * std::numeric_limits<T>::epsilon());
}

// Root in (a, b) of the quintic Hermite interpolant of f (from f, f', f'' at both ends; no evaluation of f):
// Newton on the quintic, safeguarded by bisection of the bracket [0, 1] of u (f(a) <= 0 < f(b)).
template <class T> VS_HD T hermite_root(const Sample<T>& a, const Sample<T>& b) {
  const T len = b.s - a.s;
  const T f0 = a.f, d0 = a.d * len, c0 = a.dd * len * len / 2, f1 = b.f, d1 = b.d * len, c1 = b.dd * len * len / 2;
  // p(u) = f0 + d0 u + c0 u^2 + k3 u^3 + k4 u^4 + k5 u^5 with p, p', p'' matching f1, d1, 2 c1 at u = 1.
  const T r0 = f1 - f0 - d0 - c0, r1 = d1 - d0 - 2 * c0, r2 = 2 * c1 - 2 * c0;
  const T k3 = 10 * r0 - 4 * r1 + r2 / 2, k4 = -15 * r0 + 7 * r1 - r2, k5 = 6 * r0 - 3 * r1 + r2 / 2;
  T lo = 0, hi = 1, u = f0 / (f0 - f1);
  for (int it = 0; it < 60; ++it) {
    const T p = f0 + u * (d0 + u * (c0 + u * (k3 + u * (k4 + u * k5))));
    const T dp = d0 + u * (2 * c0 + u * (3 * k3 + u * (4 * k4 + u * 5 * k5)));
    (p > 0 ? hi : lo) = u;
    T next = dp != 0 ? u - p / dp : (lo + hi) / 2;
    if (std::abs(next - u) <= hermite_stop<T>()) return a.s + len * next;
    if (!(next > lo && next < hi)) next = (lo + hi) / 2;
    u = next;
  }
  return a.s + len * u;
}

// Carries a (x, x') pair of one mode forward by a short d with the third-order Taylor series of its free
// oscillator x'' = -2 z w x' - w^2 x (two_zw = 2 z w, w2 = w^2); the truncation is O((w d)^4).
template <class T> VS_HD void taylor_advance(T& x, T& v, T two_zw, T w2, T d) {
  const T a = -two_zw * v - w2 * x, j = -two_zw * a - w2 * v, q = -two_zw * j - w2 * a;
  x += d * (v + d * (a / 2 + d * j / 6));
  v += d * (a + d * (j / 2 + d * q / 6));
}

// Carries lane l's state `at` (and, with tangents, its propagator) forward by a short d with taylor_advance.
template <class T> VS_HD void taylor_state(const LaneView<T>& b, int l, LaneState<T>& at, T d) {
  const int j = b.state[l];
  for (int i = 0; i < b.n; ++i) {
    const size_t m = static_cast<size_t>(i) * b.W + l;
    const T tz = b.two_zw[j][m], w2 = b.w2[j][m];
    taylor_advance(at.x[i], at.v[i], tz, w2, d);
    if (b.nt > 0) {
      taylor_advance(at.phi[0][i], at.phi[2][i], tz, w2, d);
      taylor_advance(at.phi[1][i], at.phi[3][i], tz, w2, d);
    }
  }
}

// The point inside the bracket (lo, hi) where locate_root evaluates next: t, or the secant root, or the midpoint.
template <class T> VS_HD T bracket_guard(T t, const Sample<T>& lo, const Sample<T>& hi) {
  if (!(t > lo.s && t < hi.s)) t = lo.s - lo.f * (hi.s - lo.s) / (hi.f - lo.f);
  if (!(t > lo.s && t < hi.s)) t = lo.s + (hi.s - lo.s) / 2;
  return t;
}

/// What one Halley iteration decided.
enum class Halley { Next, Done, DoneTaylor };

// One iteration of locate_root after the exact sample p at t: narrows the bracket and moves t to the next iterate
// (Next); Done: the root is t; DoneTaylor: the root is the new t, `step` past the sampled point (len: the initial
// bracket's length, it: the iteration count).
template <class T>
VS_HD Halley halley_step(Sample<T>& lo, Sample<T>& hi, T len, T tol, int it, const Sample<T>& p, T& t, T& step) {
  if (p.f == 0) return Halley::Done;
  (p.f > 0 ? hi : lo) = p;
  const T den = 2 * p.d * p.d - p.f * p.dd;
  const T next = den > 0 ? t - 2 * p.f * p.d / den : (p.d > 0 ? t - p.f / p.d : t);
  step = next - t;
  if (std::abs(step) <= tol || hi.s - lo.s <= tol || it == 99) return Halley::Done;
  t = next;
  if (std::abs(step) <= taylor_finish<T>() * len && next > lo.s && next < hi.s) return Halley::DoneTaylor;
  return Halley::Next;
}

// Safeguarded Halley iteration for the single root of an increasing f in [a, b] with f(a) <= 0 < f(b), started
// from the root of the quintic Hermite interpolant. Returns a point within tol of the root and its state in `at`:
// evaluated exactly or, once the Halley correction is below taylor_finish() of the bracket (where its cubic convergence
// leaves an error far below rounding), the last exact state carried over that correction by Taylor series.
template <class T>
VS_HD T locate_root(const EventLane<T>& lv, const LaneState<T>& o, Sample<T> lo, Sample<T> hi, T tol,
                    LaneState<T>& at) {
  const T len = hi.s - lo.s;
  T t = hermite_root(lo, hi);
  for (int it = 0;; ++it) {
    t = bracket_guard(t, lo, hi);
    const Sample<T> p = lv.evaluate(o, t, &at);
    T step = 0;
    const Halley r = halley_step(lo, hi, len, tol, it, p, t, step);
    if (r == Halley::Next) continue;
    if (r == Halley::DoneTaylor) {
      taylor_state(lv.b, lv.l, at, step);
      advance_phase(at.sp, at.cp, lv.b.omega[lv.l] * step);
      at.s = t;
    }
    return t;
  }
}

/// How the crossing search treats one interval.
enum class Interval { Clear, Root, Split };

// Interval [u, w] of the crossing search: Clear (no crossing above the resolution `noise`), Root (a single upward
// crossing to locate), or Split (undecided: bisect). `last`: no room to split, so decide.
template <class T>
VS_HD Interval classify_interval(const Sample<T>& u, const Sample<T>& w, T M, T J, T noise, T min_width, bool last) {
  const T len = w.s - u.s;
  if (len <= 0) return Interval::Clear;
  if (w.f > noise) {
    const bool monotone = u.d > 0 && w.d > 0 && u.d + w.d > M * len;
    return monotone || single_crossing(u, w, J) || len <= min_width || last ? Interval::Root : Interval::Split;
  }
  return excluded(u, w, M, noise) || excluded_cubic(u, w, J, noise) || len <= min_width || last ? Interval::Clear
                                                                                                : Interval::Split;
}

// The crossing search's shortest interval worth splitting, root tolerance and curvature bound for lane l.
template <class T> struct SearchLimits {
  T min_width, tol, M, J; ///< M, J: bounds on |f''| and |f'''|
};
template <class T> VS_HD SearchLimits<T> search_limits(const LaneView<T>& b, int l) {
  const T h = b.h[l];
  const T tol = b.root_tolerance > 0 ? h * static_cast<T>(b.root_tolerance) : h * 4 * std::numeric_limits<T>::epsilon();
  return {h * 64 * std::numeric_limits<T>::epsilon(), tol, std::max(b.curvature[l], std::numeric_limits<T>::min()),
          b.jerk[l]};
}

/// Outcome of the crossing search over one interval.
enum class Crossing { None, Found, Unresolved };

// Earliest offset in (a, b] where f crosses zero upward, proven absent or located to rounding level (the state at
// the event goes to `at`); Unresolved when kMaxBisections exact evaluations did not settle it.
template <class T>
VS_HD Crossing first_crossing(const EventLane<T>& lv, const LaneState<T>& o, Sample<T> a, Sample<T> b, T& event,
                              LaneState<T>& at) {
  const SearchLimits<T> lim = search_limits(lv.b, lv.l);
  const T noise = lv.b.noise[lv.l];
  Sample<T> stack[kStackDepth][2];
  int sp = 0, bisections = 0;
  stack[sp][0] = a, stack[sp][1] = b, ++sp;
  while (sp > 0) {
    --sp;
    const Sample<T> u = stack[sp][0], w = stack[sp][1];
    const Interval c = classify_interval(u, w, lim.M, lim.J, noise, lim.min_width, sp + 2 > kStackDepth);
    if (c == Interval::Clear) continue; // no crossing, or a graze below the resolution of T
    if (c == Interval::Root) {
      event = locate_root(lv, o, u, w, lim.tol, at);
      return Crossing::Found;
    }
    if (++bisections > kMaxBisections) return Crossing::Unresolved;
    const Sample<T> mid = lv.evaluate(o, u.s + (w.s - u.s) / 2, nullptr);
    stack[sp][0] = mid, stack[sp][1] = w, ++sp;
    stack[sp][0] = u, stack[sp][1] = mid, ++sp;
  }
  return Crossing::None;
}

// Carries the lane's scratch tangents with the propagator stored in `at`.
template <class T> VS_HD void propagate_tangents(const LaneView<T>& b, const LaneState<T>& at) {
  const int n = b.n;
  for (int j = 0; j < b.nt; ++j)
    for (int i = 0; i < n; ++i) {
      T& dx = b.tx_scratch[static_cast<size_t>(j) * n + i];
      T& dv = b.tv_scratch[static_cast<size_t>(j) * n + i];
      const T a = dx, c = dv;
      dx = at.phi[0][i] * a + at.phi[1][i] * c;
      dv = at.phi[2][i] * a + at.phi[3][i] * c;
    }
}

// q = sum psi (x' + 2 xi w x) / w^2 in S1, so that Int psi.x dtau over a contact is -(q_out - q_in).
template <class T> VS_HD T contact_q(const EventLane<T>& lv, const LaneState<T>& s) {
  const T z = lv.b.xi[1][lv.l];
  T q = 0;
  for (int i = 0; i < lv.n; ++i) {
    const T w = lv.km.w(1, i);
    q += lv.km.psi(1, i) * (s.v[i] + 2 * z * w * s.x[i]) / (w * w);
  }
  return q;
}

// The release of lane l at time tau (excitation phase sp, cp), q_out = contact_q there: records the contact that
// began at tau_in (start, impulse, duration) if it began in the record and lasted (one that ended at its start did
// not hold: beyond_level).
template <class T>
VS_HD void close_contact(const EventLane<T>& lv, T q_out, double tau, T sp, T cp, const KernelConfig& cfg) {
  const LaneView<T>& b = lv.b;
  const int l = lv.l;
  const T om = b.omega[l];
  const double dur = tau - b.tau_in[l];
  const double integral =
      -static_cast<double>(q_out - b.q_in[l]) + static_cast<double>(b.gs[1][l] * (b.cos_in[l] - cp) / om) +
      static_cast<double>(b.gc[1][l] * (sp - b.sin_in[l]) / om) + static_cast<double>(b.g0[1][l]) * dur;
  if (b.period_in[l] >= cfg.transient && dur > 0) {
    if (b.count[l] < b.capacity)
      b.impacts[static_cast<size_t>(l) * b.capacity + b.count[l]++] = {b.tau_in[l], -lv.km.impulse_scale * integral,
                                                                       dur};
    else
      b.status[l] = kLaneImpactOverflow;
  }
}

// The start of a contact of lane l at time tau of period m (phase sp, cp; q_in = contact_q there).
template <class T> VS_HD void open_contact(const LaneView<T>& b, int l, T q_in, double tau, int m, T sp, T cp) {
  b.tau_in[l] = tau;
  b.period_in[l] = m;
  b.sin_in[l] = sp;
  b.cos_in[l] = cp;
  b.q_in[l] = q_in;
}

// Event time t* of offset s into step k of period m for lane l.
template <class T> VS_HD double event_time(const LaneView<T>& b, int l, int m, int k, T s, const KernelConfig& cfg) {
  return (static_cast<double>(m) * cfg.steps_per_period + k) * b.h_exact[l] + static_cast<double>(s);
}

// Switches lane l at the origin's time through T01 or T10 (eta+ = T eta-, eta'+ = T eta'-); records the impact.
// (GCC, inlining it into some callers, loses track of the mode loops filling eta, etad and acc_old.)
#if defined(__GNUC__) && !defined(__CUDACC__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
template <class T>
VS_HD void switch_state(const EventLane<T>& lv, LaneState<T>& o, int m, int k, const KernelConfig& cfg) {
  const LaneView<T>& b = lv.b;
  const ModalView<T>& km = lv.km;
  const int l = lv.l, W = lv.W, n = lv.n, from = b.state[l], to = 1 - from;
  const T om = b.omega[l];
  const T sp = o.sp, cp = o.cp;
  const double tau = event_time(b, l, m, k, o.s, cfg);
  if (from == 1) close_contact(lv, contact_q(lv, o), tau, sp, cp, cfg); // release: close the open contact
  T eta[kMaxModes], etad[kMaxModes], gd_old = 0;
  for (int i = 0; i < n; ++i) {
    const size_t at = static_cast<size_t>(i) * W + l;
    eta[i] = o.x[i] + b.P[from][at] * sp + b.Q[from][at] * cp + b.eta_c[from][at];
    etad[i] = o.v[i] + om * (b.P[from][at] * cp - b.Q[from][at] * sp);
    gd_old += km.psi(from, i) * etad[i];
  }
  // The switch map: T01 from state 0, T10 = T01^T from state 1, on displacements and velocities alike.
  auto map = [&](const T* a, const T* ad, T* out, T* outd) {
    for (int p = 0; p < n; ++p) {
      T e = 0, ed = 0;
      for (int q = 0; q < n; ++q) {
        const T t = from == 0 ? km.t01(p, q) : km.t01(q, p);
        e += t * a[q];
        ed += t * ad[q];
      }
      out[p] = e, outd[p] = ed;
    }
  };
  // Vector field (eta', eta'') of a state at this instant.
  auto field = [&](int s, const T* e, const T* ed, T* acc) {
    for (int i = 0; i < n; ++i) {
      const size_t at = static_cast<size_t>(i) * W + l;
      const T w = km.w(s, i);
      acc[i] = -2 * b.xi[s][l] * w * ed[i] - w * w * (e[i] - b.eta_c[s][at]) + b.F[s][at] * sp;
    }
  };
  T eta_new[kMaxModes], etad_new[kMaxModes];
  map(eta, etad, eta_new, etad_new);
  if (b.nt > 0) { // saltation: d z+ = T d z- + (T F- - F+) dt, dt = -(psi_from . d eta-) / g'-
    T acc_old[kMaxModes], rf[kMaxModes], rfd[kMaxModes], acc_new[kMaxModes], mx[kMaxModes], mv[kMaxModes];
    field(from, eta, etad, acc_old);
    map(etad, acc_old, rf, rfd);
    field(to, eta_new, etad_new, acc_new);
    for (int j = 0; j < b.nt; ++j) {
      T* dx = b.tx_scratch + static_cast<size_t>(j) * n;
      T* dv = b.tv_scratch + static_cast<size_t>(j) * n;
      T gn = 0;
      for (int i = 0; i < n; ++i) gn += km.psi(from, i) * dx[i];
      const T dt = gd_old != 0 ? -gn / gd_old : T(0);
      map(dx, dv, mx, mv);
      for (int i = 0; i < n; ++i) {
        dx[i] = mx[i] + (rf[i] - etad_new[i]) * dt;
        dv[i] = mv[i] + (rfd[i] - acc_new[i]) * dt;
      }
    }
  }
  for (int i = 0; i < n; ++i) {
    const size_t at = static_cast<size_t>(i) * W + l;
    o.x[i] = eta_new[i] - (b.P[to][at] * sp + b.Q[to][at] * cp + b.eta_c[to][at]);
    o.v[i] = etad_new[i] - om * (b.P[to][at] * cp - b.Q[to][at] * sp);
  }
  enter_state(km, b, l, to, o.x, o.v, 1);
  ++b.switches[l];
#ifndef __CUDA_ARCH__
  if (b.on_switch) b.on_switch(b.switch_ctx, tau, to);
#endif
  if (to == 1) open_contact(b, l, contact_q(lv, o), tau, m, sp, cp); // contact begins
}
#if defined(__GNUC__) && !defined(__CUDACC__)
#pragma GCC diagnostic pop
#endif

// Largest f at an interior turning point in [a, b] (f' > 0 at a, < 0 at b), by Illinois regula falsi on f'.
template <class T> VS_HD T turning_max(const EventLane<T>& lv, const LaneState<T>& o, Sample<T> a, Sample<T> b) {
  Sample<T> best = a.f > b.f ? a : b;
  for (int it = 0; it < 12; ++it) {
    T t = a.s + (b.s - a.s) * a.d / (a.d - b.d);
    if (!(t > a.s && t < b.s)) t = a.s + (b.s - a.s) / 2;
    const Sample<T> p = lv.evaluate(o, t, nullptr);
    if (p.f > best.f) best = p;
    if (p.d > 0) {
      a = p;
      b.d /= 2;
    } else {
      b = p;
      a.d /= 2;
    }
    if (b.s - a.s <= lv.b.h[lv.l] * T(1e-6)) break;
  }
  return best.f;
}

// Whether lane l can take an event step: its status is ok and its state finite and physical (flags it otherwise).
template <class T> VS_HD bool lane_step_admissible(const LaneView<T>& b, int l) {
  if (b.status[l] != kLaneOk) return false;
  if (!std::isfinite(b.curvature[l])) { // the state has overflowed: nothing below can be trusted
    b.status[l] = kLaneNonFinite;
    return false;
  }
  // The state's scale (noise / resolution) far beyond the linear response: with truncated modes and a stiff
  // contact, the T01 / T10 cycle of repeated contacts can gain energy (issue 6 notes); the lane is no longer physical.
  const T linear = std::sqrt(b.gs[0][l] * b.gs[0][l] + b.gc[0][l] * b.gc[0][l]) + std::abs(b.g0[0][l]);
  const T unit = std::max(static_cast<T>(b.resolution), 32 * std::numeric_limits<T>::epsilon());
  if (linear > 0 && b.noise[l] > T(1e6) * unit * linear) {
    b.status[l] = kLaneDiverged;
    return false;
  }
  return true;
}

// Whether the end of an event step from f0 to f1 is a turning point toward a switch that did not happen (a graze),
// whose depth the record keeps.
template <class T> VS_HD bool grazing_turn(Sample<T> f0, Sample<T> f1, int m, const KernelConfig& cfg) {
  return m >= cfg.transient && f0.d > 0 && f1.d < 0;
}

// Whether f at an origin lies beyond the switching level by more than the resolution: after a switch, the switch
// map's residual (of the truncation's size, either sign). The state holds while f moves back; the next switch is then
// an upward crossing after f has come back below zero. Where f moves on beyond instead (moves_on at the origin, or a
// turning point before the level), the state did not hold: it switches there.
template <class T> VS_HD bool beyond_level(const LaneView<T>& b, int l, const Sample<T>& f0) {
  return f0.f > b.noise[l];
}

// Whether f, beyond the level at an origin, moves on beyond it: f' >= 0 and either f'' >= 0 or a rise before f turns
// back (f'^2 / 2|f''|) above the resolution. A rise below it (a grazing switch, where the map's residual in f' is all
// there is of f') is no motion: without the bound, the two states of such a switch would each send the lane back.
template <class T> VS_HD bool moves_on(const LaneView<T>& b, int l, const Sample<T>& f0) {
  if (f0.d < 0) return false;
  return f0.dd >= 0 || f0.d * f0.d > 2 * -f0.dd * b.noise[l];
}

// The checks at the end of lane l's event step once no crossing is left in (o.s, h]: a non-finite step end, and the
// grazing approach from an origin below the level (o is read only at a grazing turn).
template <class T>
VS_HD void check_lane_step_end(const EventLane<T>& lv, const LaneState<T>& o, Sample<T> f0, Sample<T> f1, int m,
                               const KernelConfig& cfg) {
  const LaneView<T>& b = lv.b;
  if (!std::isfinite(f1.f)) b.status[lv.l] = kLaneNonFinite;
  if (grazing_turn(f0, f1, m, cfg) && !beyond_level(b, lv.l, f0))
    b.approach[lv.l] = std::min(b.approach[lv.l], -turning_max(lv, o, f0, f1));
}

// The end of lane l's event step once no crossing is left in (o.s, h]: check_lane_step_end, and the step-end state
// `end`, its tangents and f1 written back if the lane switched.
template <class T>
VS_HD void complete_lane_step(const EventLane<T>& lv, const LaneState<T>& o, const LaneState<T>& end, Sample<T> f0,
                              Sample<T> f1, bool moved, int m, bool flip, const KernelConfig& cfg) {
  const LaneView<T>& b = lv.b;
  const int l = lv.l, W = lv.W, n = lv.n;
  check_lane_step_end(lv, o, f0, f1, m, cfg);
  if (!moved) return;
  T* xw = b.x_write(flip) + l;
  T* vw = b.v_write(flip) + l;
  for (int i = 0; i < n; ++i) xw[i * W] = end.x[i], vw[i * W] = end.v[i];
  propagate_tangents(b, end);
  const size_t nw = static_cast<size_t>(n) * W;
  T* txw = b.nt > 0 ? b.tx_write(flip) + l : nullptr; // no tangents: null, and null + l is undefined
  T* tvw = b.nt > 0 ? b.tv_write(flip) + l : nullptr;
  for (int j = 0; j < b.nt; ++j)
    for (int i = 0; i < n; ++i) {
      txw[j * nw + i * W] = b.tx_scratch[static_cast<size_t>(j) * n + i];
      tvw[j * nw + i * W] = b.tv_scratch[static_cast<size_t>(j) * n + i];
    }
  b.fprev[l] = f1.f;
}

// The turning point of f in (a, b) where f' rises through zero (f' < 0 at a, >= 0 at b), within tol, by Newton on
// f' (with f'') safeguarded by bisection of the bracket; its state goes to `at`.
template <class T>
VS_HD void locate_turn(const EventLane<T>& lv, const LaneState<T>& o, Sample<T> a, Sample<T> b, T tol,
                       LaneState<T>& at) {
  T t = a.s - a.d * (b.s - a.s) / (b.d - a.d);
  for (int it = 0; it < 100; ++it) {
    if (!(t > a.s && t < b.s)) t = a.s + (b.s - a.s) / 2;
    const Sample<T> p = lv.evaluate(o, t, &at);
    (p.d < 0 ? a : b) = p;
    const T next = p.dd > 0 ? t - p.d / p.dd : a.s + (b.s - a.s) / 2;
    if (std::abs(next - t) <= tol || b.s - a.s <= tol) return;
    t = next;
  }
}

// Whether f, beyond the level at the origin f0 and moving back (f0.d < 0), has no upward crossing in the step (f1 at
// its end) once it is back: the crossing search's interval test from the origin with f taken at the level (the
// residual's return is no event). Where this does not decide, the return is located (next_event).
template <class T> VS_HD bool clear_from_level(const EventLane<T>& lv, const Sample<T>& f0, const Sample<T>& f1) {
  const SearchLimits<T> lim = search_limits(lv.b, lv.l);
  const Sample<T> level{f0.s, T(0), f0.d, f0.dd};
  return classify_interval(level, f1, lim.M, lim.J, lv.b.noise[lv.l], lim.min_width, false) == Interval::Clear;
}

// -f and its derivatives.
template <class T> VS_HD Sample<T> negated(const Sample<T>& a) {
  return {a.s, -a.f, -a.d, -a.dd};
}

/// What lane l's event loop does next from its origin.
enum class NextEvent { None, Switch, SwitchAtOrigin, Level, Storm };

// The next event of lane l in (o.s, h] from origin o (f0 there; f1 at the step end): a switch at the first upward
// crossing; from an origin beyond the level (beyond_level), the return to the level (a crossing of -f), or a switch at
// the origin or at the turning point where f moves on beyond. The event's state goes to `at`.
template <class T>
VS_HD NextEvent next_event(const EventLane<T>& lv, const LaneState<T>& o, Sample<T> f0, Sample<T> f1,
                           LaneState<T>& at) {
  T te;
  if (!beyond_level(lv.b, lv.l, f0)) {
    const Crossing c = first_crossing(lv, o, f0, f1, te, at);
    return c == Crossing::None ? NextEvent::None : c == Crossing::Found ? NextEvent::Switch : NextEvent::Storm;
  }
  if (moves_on(lv.b, lv.l, f0)) return NextEvent::SwitchAtOrigin;
  if (f0.d < 0 && clear_from_level(lv, f0, f1)) return NextEvent::None;
  const EventLane<T> down = lv.reversed();
  const Crossing c = first_crossing(down, o, negated(f0), negated(f1), te, at);
  if (c == Crossing::Unresolved) return NextEvent::Storm;
  if (c == Crossing::Found) return NextEvent::Level;
  if (f1.d < 0) return NextEvent::None; // still moving back at the step end
  locate_turn(lv, o, f0, f1, search_limits(lv.b, lv.l).tol, at);
  return NextEvent::Switch;
}

// Lane l's event loop from origin o (f0 there) to the step end (state `end`, f1 there), `events` events into the
// step: finds each next event (next_event), switches or moves the origin to the level, and completes the step (see
// handle_lane_step).
template <class T>
VS_HD void resume_lane_step(const EventLane<T>& lv, LaneState<T>& o, LaneState<T>& end, Sample<T> f0, Sample<T> f1,
                            bool moved, int events, int m, int k, bool flip, const KernelConfig& cfg) {
  const LaneView<T>& b = lv.b;
  const int l = lv.l, n = lv.n;
  for (;; ++events) {
    LaneState<T> at;
    const NextEvent e = next_event(lv, o, f0, f1, at);
    if (e == NextEvent::None) break;
    if (events == kMaxEventsPerStep || e == NextEvent::Storm) {
      b.status[l] = kLaneEventStorm;
      return;
    }
    if (e != NextEvent::SwitchAtOrigin) {
      for (int i = 0; i < n; ++i) o.x[i] = at.x[i], o.v[i] = at.v[i];
      o.s = at.s, o.sp = at.sp, o.cp = at.cp;
      propagate_tangents(b, at);
    }
    if (e != NextEvent::Level) switch_state(lv, o, m, k, cfg);
    f0 = lv.at_origin(o);
    if (e == NextEvent::Level) f0.f = std::min(f0.f, T(0)); // back at the level: its rounding residual is no crossing
    f1 = lv.evaluate(o, b.h[l], &end);
    moved = true;
  }
  complete_lane_step(lv, o, end, f0, f1, moved, m, flip, cfg);
}

} // namespace detail

/// Re-does lane l's step k of period m exactly when the cheap test could not rule out a crossing: finds every
/// contact or release inside the step (none is missed: a curvature bound on g excludes crossings, bisection refines
/// where it cannot), switches state through T01 / T10 and records completed impacts. Reads the step-start state from
/// the view's read buffer and writes the step-end state to its write buffer.
template <class T>
VS_HD void handle_lane_step(const ModalView<T>& km, const LaneView<T>& b, const PhaseView<T>& ph, int l, int m, int k,
                            bool flip, const KernelConfig& cfg) {
  using namespace detail;
  if (!lane_step_admissible(b, l)) return;
  const int W = b.W, n = km.n;
  const EventLane<T> lv{km, b, l, W, n, ph.sin(k), ph.cos(k), ph.sin(k + 1), ph.cos(k + 1)};
  const T* xr = b.x_read(flip) + l;
  const T* vr = b.v_read(flip) + l;
  const T* xw = b.x_write(flip) + l;
  const T* vw = b.v_write(flip) + l;
  LaneState<T> o, end;
  for (int i = 0; i < n; ++i) {
    o.x[i] = xr[i * W], o.v[i] = vr[i * W];
    end.x[i] = xw[i * W], end.v[i] = vw[i * W];
  }
  const size_t nw = static_cast<size_t>(n) * W;
  const T* txr = b.nt > 0 ? b.tx_read(flip) + l : nullptr; // no tangents: null, and null + l is undefined
  const T* tvr = b.nt > 0 ? b.tv_read(flip) + l : nullptr;
  for (int j = 0; j < b.nt; ++j)
    for (int i = 0; i < n; ++i) {
      b.tx_scratch[static_cast<size_t>(j) * n + i] = txr[j * nw + i * W];
      b.tv_scratch[static_cast<size_t>(j) * n + i] = tvr[j * nw + i * W];
    }
  o.sp = lv.sk, o.cp = lv.ck;
  end.s = b.h[l], end.sp = lv.sk1, end.cp = lv.ck1;
  resume_lane_step(lv, o, end, lv.at_origin(o), lv.at_origin(end), false, 0, m, k, flip, cfg);
}

} // namespace vs::kernel
