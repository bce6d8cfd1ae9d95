// The propagate-and-check loop over one block of lanes, templated on the value type and the instruction set.
// Included only by the per-architecture translation units (kernels/arch_*.cpp), the scalar reference and traces.
#pragma once

#include "kernels/batch_events.hpp"
#include "kernels/lane_events.hpp"
#include "kernels/lane_loop.hpp"
#include "kernels/refresh_bound_batch.hpp"

#include <xsimd/xsimd.hpp>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <type_traits>

namespace vs::kernel {

/// Tag of the scalar reference path: one lane per block through the shared per-lane loop (kernels/lane_loop.hpp).
struct ScalarArch {};

/// Loads, stores and arithmetic on W lanes at once (xsimd batch).
template <class T, class Arch> struct Vec {
  using type = xsimd::batch<T, Arch>;
  static constexpr int width = static_cast<int>(type::size);
  static type load(const T* p) { return type::load_aligned(p); }
  static void store(T* p, const type& v) { v.store_aligned(p); }
  /// a * b + c rounded once: xsimd 8.1 has no AVX-512 fma (its generic one is a multiply and an add, which the arch
  /// files' -ffp-contract=off keeps apart), so AVX-512 takes the intrinsic.
  static type fma(const type& a, const type& b, const type& c) {
#if defined(__AVX512F__)
    if constexpr (std::is_same_v<Arch, xsimd::avx512f>) {
      if constexpr (std::is_same_v<T, double>)
        return _mm512_fmadd_pd(a, b, c);
      else
        return _mm512_fmadd_ps(a, b, c);
    }
#endif
    return xsimd::fma(a, b, c);
  }
  static bool all_negative(const type& a, const type& b) {
    return xsimd::all((a < type(T(0))) & (b < type(T(0))));
  }
};

/// Observer of run_block that does nothing (the sweep's case).
struct NoObserver {
  template <class Block> void after_step(const Block&, int, int, bool) {}
};

/// Fewest flagged lanes of a block worth the batch event handler (each of its passes costs all W lanes).
inline constexpr int kBatchEventMinLanes = 2;

/// One step of the block's W = Vec::width lanes in SIMD batches; lanes that fail the batch test go together to the
/// batch event handler, or one by one to handle_step (tangents, switch hook, cfg.batch_events off, a single lane).
/// Tangents: whether the block carries tangent vectors (b.nt > 0); without, the mode loop keeps its pointers in
/// registers. Returns whether any lane was flagged.
template <class T, class Arch, bool Tangents>
bool step_batch(const ModalView<T>& mv, const LaneView<T>& b, const PhaseView<T>& pv, const KernelConfig& cfg, int m,
                int k, bool flip) {
  using V = Vec<T, Arch>;
  using B = typename V::type;
  constexpr int W = V::width;
  const int n = b.n, nt = Tangents ? b.nt : 0;
  const size_t nw = static_cast<size_t>(n) * W;
  const T* xr = b.x_read(flip);
  const T* vr = b.v_read(flip);
  T* xw = b.x_write(flip);
  T* vw = b.v_write(flip);
  const T* txr = b.tx_read(flip);
  const T* tvr = b.tv_read(flip);
  T* txw = b.tx_write(flip);
  T* tvw = b.tv_write(flip);
  const T* phi = b.phi_cur;
  const T* psi = b.psi_cur;
  B acc0(T(0)), acc1(T(0)); // even and odd modes: two chains
  auto mode = [&](int i, B& acc) {
    const size_t at = static_cast<size_t>(i) * W;
    const B p11 = V::load(phi + at), p12 = V::load(phi + nw + at);
    const B p21 = V::load(phi + 2 * nw + at), p22 = V::load(phi + 3 * nw + at);
    const B x = V::load(xr + at), v = V::load(vr + at);
    const B xn = V::fma(p11, x, p12 * v);
    V::store(xw + at, xn);
    V::store(vw + at, V::fma(p21, x, p22 * v));
    acc = V::fma(V::load(psi + at), xn, acc);
    if constexpr (Tangents)
      for (int j = 0; j < nt; ++j) { // tangents: the same linear propagator
        const size_t tat = static_cast<size_t>(j) * nw + at;
        const B dx = V::load(txr + tat), dv = V::load(tvr + tat);
        V::store(txw + tat, V::fma(p11, dx, p12 * dv));
        V::store(tvw + tat, V::fma(p21, dx, p22 * dv));
      }
  };
  int i = 0;
  for (; i + 1 < n; i += 2) mode(i, acc0), mode(i + 1, acc1);
  if (i < n) mode(i, acc0);
  const B sn(pv.sin(k + 1)), cs(pv.cos(k + 1));
  const B g = acc0 + acc1 + V::fma(V::load(b.gs_cur), sn, V::fma(V::load(b.gc_cur), cs, V::load(b.g0_cur)));
  const B f = V::load(b.sigma_cur) * g;
  const B fp = V::load(b.fprev);
  const B mg = V::load(b.margin);
  V::store(b.fprev, f);
  if (!V::all_negative(f + mg, fp + mg)) {
    using L = detail::LaneMath<T, Arch>;
    const uint32_t flagged = L::bits(!(detail::max_of(fp, f) + mg < B(T(0))));
    if (!Tangents && std::popcount(flagged) >= kBatchEventMinLanes && cfg.batch_events && !b.on_switch) {
      if (b.batch_calls) ++*b.batch_calls;
      handle_batch_step<T, Arch>(mv, b, pv, flagged, m, k, flip, cfg);
      return true;
    }
    for_each_lane(flagged, [&](int l) { handle_step(mv, b, pv, l, m, k, flip, cfg); });
    return true;
  }
  return false;
}

/// Steps a group of the batch loop takes with each mode's state and propagator in registers: 8 where the
/// instruction set has 32 vector registers (AVX-512), else 4.
template <class Arch> inline constexpr int kGroupSteps = std::is_same_v<Arch, xsimd::avx512f> ? 8 : 4;

/// Steps k0 .. k0 + K - 1 of the block's lanes with each mode carried through all K steps in registers (one load
/// of its propagator and state, one store), the gaps of all K step ends accumulated, then the batch test of each
/// step in order. If every lane passes every step, the state after the K steps is in the write buffer, fprev is
/// updated and it returns true; otherwise nothing but that write buffer has changed and the caller re-runs the K
/// steps one by one (step_batch), which compute exactly the same numbers. Blocks without tangents only.
template <class T, class Arch, int K>
bool group_batch(const LaneView<T>& b, const PhaseView<T>& pv, int k0, bool flip) {
  using V = Vec<T, Arch>;
  using B = typename V::type;
  constexpr int W = V::width;
  const int n = b.n;
  const size_t nw = static_cast<size_t>(n) * W;
  const T* xr = b.x_read(flip);
  const T* vr = b.v_read(flip);
  T* xw = b.x_write(flip);
  T* vw = b.v_write(flip);
  const T* phi = b.phi_cur;
  const T* psi = b.psi_cur;
  B acc0[K], acc1[K]; // per step end: even and odd modes, as in step_batch
  for (int j = 0; j < K; ++j) acc0[j] = acc1[j] = B(T(0));
  auto mode = [&](int i, B* acc) {
    const size_t at = static_cast<size_t>(i) * W;
    const B p11 = V::load(phi + at), p12 = V::load(phi + nw + at);
    const B p21 = V::load(phi + 2 * nw + at), p22 = V::load(phi + 3 * nw + at), ps = V::load(psi + at);
    B x = V::load(xr + at), v = V::load(vr + at);
    for (int j = 0; j < K; ++j) {
      const B xn = V::fma(p11, x, p12 * v);
      v = V::fma(p21, x, p22 * v);
      x = xn;
      acc[j] = V::fma(ps, xn, acc[j]);
    }
    V::store(xw + at, x);
    V::store(vw + at, v);
  };
  int i = 0;
  for (; i + 1 < n; i += 2) mode(i, acc0), mode(i + 1, acc1);
  if (i < n) mode(i, acc0);
  const B gs = V::load(b.gs_cur), gc = V::load(b.gc_cur), g0 = V::load(b.g0_cur);
  const B sigma = V::load(b.sigma_cur), mg = V::load(b.margin);
  B fp = V::load(b.fprev);
  for (int j = 0; j < K; ++j) {
    const B sn(pv.sin(k0 + j + 1)), cs(pv.cos(k0 + j + 1));
    const B f = sigma * (acc0[j] + acc1[j] + V::fma(gs, sn, V::fma(gc, cs, g0)));
    if (!V::all_negative(f + mg, fp + mg)) return false;
    fp = f;
  }
  V::store(b.fprev, fp);
  return true;
}

/// Runs every step of every period for the block's lanes: a closed-form propagator step x <- Phi(h) x per mode and
/// state, the gap at the step end, and a cheap test that no crossing is possible (f at both ends plus the curvature
/// margin below zero); lanes that fail it go to the shared event handler. ScalarArch runs the shared per-lane loop
/// body, SIMD architectures their batches. `observer.after_step(block, m, k, flip)` sees the block after step k of
/// period m (the state is in the write buffer). Blocks without tangents and observer take the steps in groups
/// (group_batch); a group in which a lane is flagged is re-run step by step, and is tried again as a group only
/// after a period in which its steps flagged no lane.
template <class T, class Arch, class Observer = NoObserver>
void run_block(const KernelModel<T>& km, LaneBlock<T>& b, const KernelConfig& cfg, const PhaseTable<T>& ph,
               Observer&& observer = {}) {
  const int spp = cfg.steps_per_period, periods = cfg.transient + cfg.record;
  const ModalView<T> mv = km.view();
  const LaneView<T> bv = b.view();
  const PhaseView<T> pv = ph.view();
  bool flip = false;
  uint64_t flagged_groups = 0; // bit g: group g of the period had a flagged lane when last run
  for (int m = 0; m < periods; ++m) {
    if constexpr (std::is_same_v<Arch, ScalarArch>) {
      b.period_boundary(km, m, flip);
    } else { // the detector refresh in SIMD batches, the rest lane by lane
      b.period_boundary(km, m, flip, false);
      refresh_bound_batch<T, Arch>(mv, bv, bv.x_read(flip), bv.v_read(flip));
    }
    for (int k = 0; k < spp;) {
      int group_end = k + 1; // steps taken one by one: to here
      int tracked = -1;      // the group whose flag the steps set
      if constexpr (!std::is_same_v<Arch, ScalarArch> && std::is_same_v<std::decay_t<Observer>, NoObserver>) {
        constexpr int K = kGroupSteps<Arch>;
        const int gi = k / K; // group index in the period; groups beyond 64 are always tried
        if (cfg.group_steps && bv.nt == 0 && k + K <= spp) {
          if (!(gi < 64 && (flagged_groups >> gi & 1)) && group_batch<T, Arch, K>(bv, pv, k, flip)) {
            flip = !flip; // the state after the K steps is in the write buffer
            k += K;
            continue;
          }
          group_end = k + K;
          tracked = gi < 64 ? gi : -1;
        }
      }
      bool flagged = false;
      for (; k < group_end; ++k) {
        if constexpr (std::is_same_v<Arch, ScalarArch>)
          step_lane(mv, bv, pv, 0, m, k, flip, cfg);
        else if (bv.nt > 0)
          step_batch<T, Arch, true>(mv, bv, pv, cfg, m, k, flip);
        else
          flagged |= step_batch<T, Arch, false>(mv, bv, pv, cfg, m, k, flip);
        observer.after_step(b, m, k, flip);
        flip = !flip;
      }
      if (tracked >= 0)
        flagged_groups = flagged ? flagged_groups | uint64_t{1} << tracked : flagged_groups & ~(uint64_t{1} << tracked);
    }
  }
  b.period_boundary(km, periods, flip);
  if (flip) { // leave the final state in the A buffers
    std::swap(b.xa, b.xb);
    std::swap(b.va, b.vb);
    std::swap(b.txa, b.txb);
    std::swap(b.tva, b.tvb);
  }
}

} // namespace vs::kernel
