// Raw-pointer views of the kernel's data: what the per-lane code shared by the CPU and the GPU operates on.
#pragma once

#include "kernels/kernel_api.hpp"
#include "kernels/vs_hd.hpp"

#include <cstdint>

namespace vs::kernel {

/// Modal data shared by all lanes (KernelModel's arrays, or their device copies).
template <class T> struct ModalView {
  int n = 0;
  const T* w_[2] = {nullptr, nullptr};
  const T* psi_[2] = {nullptr, nullptr};
  const T* t01_ = nullptr; ///< row-major n x n
  double impulse_scale = 0;

  VS_HD T w(int s, int i) const { return ro_load(w_[s] + i); }          ///< omega_i / omega_1 in state s
  VS_HD T psi(int s, int i) const { return ro_load(psi_[s] + i); }      ///< contact influence psi_i in state s
  VS_HD T t01(int p, int q) const { return ro_load(t01_ + p * n + q); } ///< T01(p, q)
};

/// sin and cos of the excitation phase at the n + 1 step boundaries of a period.
template <class T> struct PhaseView {
  const T* sin_ = nullptr;
  const T* cos_ = nullptr;

  VS_HD T sin(int k) const { return ro_load(sin_ + k); } ///< sin(2 pi k / steps)
  VS_HD T cos(int k) const { return ro_load(cos_ + k); } ///< cos(2 pi k / steps)
};

/// Called on every state switch of lane 0 (host only: traces); ctx is the caller's.
using SwitchHook = void (*)(void* ctx, double time_star, int to);

/// Host exp and sincos of n modal arguments (kernels/exp_sincos_host.hpp), one per instruction set.
template <class T> using ExpSincosFn = void (*)(T* decay, T* angle, int n, T* e, T* s, T* c);

/// W lanes' structure-of-arrays data (LaneBlock's fields, or device buffers of every lane of a call): arrays are
/// [mode][lane] with lane stride W, [entry][mode][lane], or [lane].
template <class T> struct LaneView {
  int W = 0, n = 0;
  T *xa = nullptr, *va = nullptr, *xb = nullptr, *vb = nullptr; ///< homogeneous state, double-buffered
  T *phi_cur = nullptr, *psi_cur = nullptr;                     ///< current state's step propagator and psi
  const T *phi[2] = {}, *P[2] = {}, *Q[2] = {}, *eta_c[2] = {}, *F[2] = {};
  const T *zw[2] = {}, *wd[2] = {}, *zw_wd[2] = {}, *inv_wd[2] = {}, *w2_wd[2] = {}, *two_zw[2] = {}, *w2[2] = {};
  int nt = 0; ///< tangent vectors
  T *txa = nullptr, *tva = nullptr, *txb = nullptr, *tvb = nullptr;
  T *tx_scratch = nullptr, *tv_scratch = nullptr; ///< [j][mode] of the lane being handled
  T *gs_cur = nullptr, *gc_cur = nullptr, *g0_cur = nullptr, *sigma_cur = nullptr;
  T *margin = nullptr, *fprev = nullptr, *curvature = nullptr, *noise = nullptr, *approach = nullptr;
  T* jerk = nullptr; ///< bound on |f'''| for the rest of the segment (curvature: on |f''|)
  const T *gs[2] = {}, *gc[2] = {}, *g0[2] = {}, *xi[2] = {};
  const T *omega = nullptr, *h = nullptr;
  const double* h_exact = nullptr;
  int32_t *state = nullptr, *status = nullptr, *count = nullptr;
  int64_t* switches = nullptr;
  double* tau_in = nullptr;
  int32_t* period_in = nullptr;
  T *sin_in = nullptr, *cos_in = nullptr, *q_in = nullptr;
  ImpactRecord* impacts = nullptr; ///< lane l: [l * capacity, l * capacity + count[l])
  int capacity = 0;
  int periods = 0, transient = 0, record = 0, strobe = 0;
  double* lyap_blocks = nullptr;        ///< [block][lane]
  double* strobe_ring = nullptr;        ///< [lane][k][2N]
  int32_t* strobe_ring_state = nullptr; ///< [lane][k]
  SwitchHook on_switch = nullptr;       ///< host only
  ExpSincosFn<T> exp_sincos =
      nullptr; ///< host only: the target's exp_sincos_poly (null: the SSE2 reference, or the GPU's)
  void* switch_ctx = nullptr;
  T* event_scratch = nullptr;     ///< host only: the batch event handler's buffers (kernels/batch_events.hpp)
  int64_t* batch_calls = nullptr; ///< host only, if set: counts the batch event handler's calls
  double safety = 1, resolution = 0, root_tolerance = 0;

  /// Number of Lyapunov blocks of the record.
  static constexpr int kLyapunovBlocks = 8;

  VS_HD const T* x_read(bool flip) const { return flip ? xb : xa; } ///< state at a step start
  VS_HD const T* v_read(bool flip) const { return flip ? vb : va; }
  VS_HD T* x_write(bool flip) const { return flip ? xa : xb; } ///< state at a step end
  VS_HD T* v_write(bool flip) const { return flip ? va : vb; }
  VS_HD T* tx_read(bool flip) const { return flip ? txb : txa; }
  VS_HD T* tv_read(bool flip) const { return flip ? tvb : tva; }
  VS_HD T* tx_write(bool flip) const { return flip ? txa : txb; }
  VS_HD T* tv_write(bool flip) const { return flip ? tva : tvb; }
};

} // namespace vs::kernel
