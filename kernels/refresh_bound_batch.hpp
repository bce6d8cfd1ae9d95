// The detector refresh (refresh_bound, kernels/lane_state.hpp) of a whole SIMD block at once.
#pragma once

#include "kernels/lane_masks.hpp"
#include "kernels/lane_view.hpp"
#include "kernels/undefined_operand_warnings.hpp"

#include <xsimd/xsimd.hpp>

#include <algorithm>
#include <limits>

namespace vs::kernel {

VS_UNDEFINED_OPERAND_WARNINGS_OFF
/// refresh_bound (kernels/lane_state.hpp) of all W lanes at once from the state x, v ([mode][lane]), or only of the
/// lanes of `only` (bit l: lane l); the same arithmetic in the same order, so bit-identical to it lane by lane.
template <class T, class Arch>
void refresh_bound_batch(const ModalView<T>& km, const LaneView<T>& b, const T* x, const T* v,
                         const xsimd::batch_bool<T, Arch>& only = xsimd::batch_bool<T, Arch>(true)) {
  using B = xsimd::batch<T, Arch>;
  struct V {
    static B load(const T* p) { return B::load_aligned(p); }
    static void store(T* p, const B& a) { a.store_aligned(p); }
  };
  constexpr int W = static_cast<int>(B::size);
  const auto in1 = LaneMasks<T, Arch>::from_bits(LaneMasks<T, Arch>::nonzero(b.state));
  const B xi = xsimd::select(in1, V::load(b.xi[1]), V::load(b.xi[0]));
  const B gs = V::load(b.gs_cur), gc = V::load(b.gc_cur), forcing = xsimd::sqrt(gs * gs + gc * gc);
  const B one(T(1)), two(T(2)), four(T(4));
  B curvature(T(0)), jerk(T(0)), scale = forcing + xsimd::abs(V::load(b.g0_cur));
  for (int i = 0; i < b.n; ++i) {
    const size_t at = static_cast<size_t>(i) * W;
    const B w = xsimd::select(in1, B(km.w(1, i)), B(km.w(0, i))), psi = xsimd::abs(V::load(b.psi_cur + at));
    const B xv = V::load(x + at), vv = V::load(v + at);
    const B r = xsimd::sqrt(vv * vv + w * w * xv * xv);
    curvature += psi * w * (one + two * xi) * r;
    jerk += psi * w * w * (one + two * xi + four * xi * xi) * r;
    scale += psi * r / w;
  }
  const B om = V::load(b.omega), h = V::load(b.h);
  curvature = curvature + om * om * forcing;
  auto put = [&](T* dst, const B& value) { V::store(dst, xsimd::select(only, value, V::load(dst))); };
  put(b.curvature, curvature);
  put(b.jerk, jerk + om * om * om * forcing);
  put(b.margin, B(static_cast<T>(b.safety)) * curvature * h * h / B(T(8)));
  put(b.noise, B(std::max(static_cast<T>(b.resolution), 32 * std::numeric_limits<T>::epsilon())) * scale);
}
VS_UNDEFINED_OPERAND_WARNINGS_ON

} // namespace vs::kernel
