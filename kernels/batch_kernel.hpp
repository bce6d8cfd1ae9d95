// The propagate-and-check loop over one block of lanes, templated on the value type and the instruction set.
// Included only by the per-architecture translation units (kernels/arch_*.cpp), the scalar reference and traces.
#pragma once

#include "kernels/lane_events.hpp"
#include "kernels/lane_loop.hpp"

#include <xsimd/xsimd.hpp>

#include <algorithm>
#include <cmath>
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
  static type fma(const type& a, const type& b, const type& c) { return xsimd::fma(a, b, c); }
  static bool all_negative(const type& a, const type& b) { return xsimd::all((a < type(T(0))) & (b < type(T(0)))); }
};

/// Observer of run_block that does nothing (the sweep's case).
struct NoObserver {
  template <class Block> void after_step(const Block&, int, int, bool) {}
};

/// One step of the block's W = Vec::width lanes in SIMD batches; lanes that fail the batch test go to handle_step.
template <class T, class Arch>
void step_batch(const ModalView<T>& mv, const LaneView<T>& b, const PhaseView<T>& pv, const KernelConfig& cfg, int m,
                int k, bool flip) {
  using V = Vec<T, Arch>;
  using B = typename V::type;
  constexpr int W = V::width;
  const int n = b.n, nt = b.nt;
  const size_t nw = static_cast<size_t>(n) * W;
  alignas(64) T f_start[W], f_end[W], margin[W];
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
  B acc[2] = {B(T(0)), B(T(0))};
  for (int i = 0; i < n; ++i) {
    const size_t at = static_cast<size_t>(i) * W;
    const B p11 = V::load(phi + at), p12 = V::load(phi + nw + at);
    const B p21 = V::load(phi + 2 * nw + at), p22 = V::load(phi + 3 * nw + at);
    const B x = V::load(xr + at), v = V::load(vr + at);
    const B xn = V::fma(p11, x, p12 * v);
    V::store(xw + at, xn);
    V::store(vw + at, V::fma(p21, x, p22 * v));
    acc[i & 1] = V::fma(V::load(psi + at), xn, acc[i & 1]);
    for (int j = 0; j < nt; ++j) { // tangents: the same linear propagator
      const size_t tat = static_cast<size_t>(j) * nw + at;
      const B dx = V::load(txr + tat), dv = V::load(tvr + tat);
      V::store(txw + tat, V::fma(p11, dx, p12 * dv));
      V::store(tvw + tat, V::fma(p21, dx, p22 * dv));
    }
  }
  const B sn(pv.sin(k + 1)), cs(pv.cos(k + 1));
  const B g = acc[0] + acc[1] + V::fma(V::load(b.gs_cur), sn, V::fma(V::load(b.gc_cur), cs, V::load(b.g0_cur)));
  const B f = V::load(b.sigma_cur) * g;
  const B fp = V::load(b.fprev);
  const B mg = V::load(b.margin);
  V::store(b.fprev, f);
  if (!V::all_negative(f + mg, fp + mg)) {
    V::store(f_start, fp);
    V::store(f_end, f);
    V::store(margin, mg);
    for (int l = 0; l < W; ++l)
      if (!(std::max(f_start[l], f_end[l]) + margin[l] < 0)) handle_step(mv, b, pv, l, m, k, flip, cfg);
  }
}

/// Runs every step of every period for the block's lanes: a closed-form propagator step x <- Phi(h) x per mode and
/// state, the gap at the step end, and a cheap test that no crossing is possible (f at both ends plus the curvature
/// margin below zero); lanes that fail it go to the shared event handler. ScalarArch runs the shared per-lane loop
/// body, SIMD architectures their batches. `observer.after_step(block, m, k, flip)` sees the block after step k of
/// period m (the state is in the write buffer).
template <class T, class Arch, class Observer = NoObserver>
void run_block(const KernelModel<T>& km, LaneBlock<T>& b, const KernelConfig& cfg, const PhaseTable<T>& ph,
               Observer&& observer = {}) {
  const int spp = cfg.steps_per_period, periods = cfg.transient + cfg.record;
  const ModalView<T> mv = km.view();
  const LaneView<T> bv = b.view();
  const PhaseView<T> pv = ph.view();
  bool flip = false;
  for (int m = 0; m < periods; ++m) {
    b.period_boundary(km, m, flip);
    for (int k = 0; k < spp; ++k) {
      if constexpr (std::is_same_v<Arch, ScalarArch>)
        step_lane(mv, bv, pv, 0, m, k, flip, cfg);
      else
        step_batch<T, Arch>(mv, bv, pv, cfg, m, k, flip);
      observer.after_step(b, m, k, flip);
      flip = !flip;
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
