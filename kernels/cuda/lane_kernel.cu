// The lane kernel: one thread per lane runs the shared per-lane loop (kernels/lane_loop.hpp) through the whole
// transient and record in one launch, on structure-of-arrays device buffers with lane stride W = lanes.
#include "kernels/cuda/device_run.hpp"
#include "kernels/lane_loop.hpp"

#include <cuda_runtime.h>

#include <stdexcept>
#include <string>

namespace vs::kernel {

namespace {

constexpr int kThreads = 128; ///< threads per block

// Throws std::runtime_error naming the CUDA call and its error string.
void check(cudaError_t e, const char* what) {
  if (e != cudaSuccess) throw std::runtime_error(std::string("CUDA ") + what + ": " + cudaGetErrorString(e));
}

/// Device allocations of one call, freed together.
class DeviceArena {
public:
  DeviceArena() = default;
  DeviceArena(const DeviceArena&) = delete;
  DeviceArena& operator=(const DeviceArena&) = delete;
  ~DeviceArena() {
    for (void* p : ptrs_) cudaFree(p);
  }
  /// `count` zeroed elements.
  template <class U> U* alloc(size_t count) {
    void* p = nullptr;
    check(cudaMalloc(&p, count * sizeof(U) + 1), "cudaMalloc");
    ptrs_.push_back(p);
    check(cudaMemset(p, 0, count * sizeof(U)), "cudaMemset");
    return static_cast<U*>(p);
  }
  /// A device copy of host[0, count).
  template <class U> U* put(const U* host, size_t count) {
    U* p = alloc<U>(count);
    check(cudaMemcpy(p, host, count * sizeof(U), cudaMemcpyHostToDevice), "cudaMemcpy to device");
    return p;
  }

private:
  std::vector<void*> ptrs_;
};

// Copies dev[0, count) to the host.
template <class U> void get(U* host, const U* dev, size_t count) {
  check(cudaMemcpy(host, dev, count * sizeof(U), cudaMemcpyDeviceToHost), "cudaMemcpy to host");
}

// One thread per lane: the lane's whole trajectory (transient and record).
template <class T>
__global__ void __launch_bounds__(kThreads)
    lane_kernel(LaneView<T> b, ModalView<T> km, PhaseView<T> ph, KernelConfig cfg) {
  const int l = static_cast<int>(blockIdx.x * blockDim.x + threadIdx.x);
  if (l < b.W) run_lane(km, b, ph, l, cfg);
}

// Lane l's impacts from its fixed-capacity slots to their place in the CSR array.
__global__ void compact_kernel(const ImpactRecord* slots, const int32_t* count, const int64_t* offsets, int W,
                               int capacity, ImpactRecord* out) {
  const int l = static_cast<int>(blockIdx.x * blockDim.x + threadIdx.x);
  if (l >= W) return;
  for (int i = 0; i < count[l]; ++i) out[offsets[l] + i] = slots[static_cast<size_t>(l) * capacity + i];
}

} // namespace

size_t device_bytes_per_lane(size_t value_size, int n, int capacity) {
  // [mode][lane] arrays: x, v twice, psi_cur, phi_cur (4), phi (2 x 4), 11 tables per state; 25 per-lane values.
  const size_t per_mode = 4 + 1 + 4 + 8 + 22;
  return value_size * (per_mode * n + 25) + 8 * 6 + static_cast<size_t>(capacity) * sizeof(ImpactRecord);
}

template <class T>
double device_run(const LaneView<T>& host, const ModalView<T>& km, const PhaseView<T>& ph, const KernelConfig& cfg,
                  std::vector<int64_t>& offsets, std::vector<ImpactRecord>& impacts) {
  if (host.nt != 0 || host.strobe != 0) throw std::invalid_argument("device_run: no tangents or strobe on the GPU");
  const int W = host.W, n = host.n;
  const size_t nm = static_cast<size_t>(n) * W, w = W;
  DeviceArena a;
  LaneView<T> d = host;
  d.xa = a.put(host.xa, nm), d.va = a.put(host.va, nm);
  d.xb = a.alloc<T>(nm), d.vb = a.alloc<T>(nm);
  d.phi_cur = a.put(host.phi_cur, 4 * nm), d.psi_cur = a.put(host.psi_cur, nm);
  for (int s = 0; s < 2; ++s) {
    d.phi[s] = a.put(host.phi[s], 4 * nm);
    for (auto [dst, src] : {std::pair{&d.P[s], host.P[s]},
                            {&d.Q[s], host.Q[s]},
                            {&d.eta_c[s], host.eta_c[s]},
                            {&d.F[s], host.F[s]},
                            {&d.zw[s], host.zw[s]},
                            {&d.wd[s], host.wd[s]},
                            {&d.zw_wd[s], host.zw_wd[s]},
                            {&d.inv_wd[s], host.inv_wd[s]},
                            {&d.w2_wd[s], host.w2_wd[s]},
                            {&d.two_zw[s], host.two_zw[s]},
                            {&d.w2[s], host.w2[s]}})
      *dst = a.put(src, nm);
    for (auto [dst, src] :
         {std::pair{&d.gs[s], host.gs[s]}, {&d.gc[s], host.gc[s]}, {&d.g0[s], host.g0[s]}, {&d.xi[s], host.xi[s]}})
      *dst = a.put(src, w);
  }
  for (auto [dst, src] : {std::pair{&d.gs_cur, host.gs_cur},
                          {&d.gc_cur, host.gc_cur},
                          {&d.g0_cur, host.g0_cur},
                          {&d.sigma_cur, host.sigma_cur},
                          {&d.margin, host.margin},
                          {&d.fprev, host.fprev},
                          {&d.curvature, host.curvature},
                          {&d.jerk, host.jerk},
                          {&d.noise, host.noise},
                          {&d.approach, host.approach},
                          {&d.sin_in, host.sin_in},
                          {&d.cos_in, host.cos_in},
                          {&d.q_in, host.q_in}})
    *dst = a.put(src, w);
  d.omega = a.put(host.omega, w), d.h = a.put(host.h, w), d.h_exact = a.put(host.h_exact, w);
  d.state = a.put(host.state, w), d.status = a.put(host.status, w), d.count = a.put(host.count, w);
  d.period_in = a.put(host.period_in, w);
  d.switches = a.put(host.switches, w), d.tau_in = a.put(host.tau_in, w);
  d.impacts = a.alloc<ImpactRecord>(w * host.capacity);
  d.txa = d.tva = d.txb = d.tvb = d.tx_scratch = d.tv_scratch = nullptr;
  d.lyap_blocks = d.strobe_ring = nullptr;
  d.strobe_ring_state = nullptr;
  d.on_switch = nullptr, d.switch_ctx = nullptr;
  // Modal data and the phase table: read-only global memory, read through the read-only cache (ro_load). T01 of
  // N = 100 (80 KB in double) does not fit the 64 KB of constant memory, and lanes of a warp read it divergently.
  ModalView<T> dk = km;
  for (int s = 0; s < 2; ++s) dk.w_[s] = a.put(km.w_[s], n), dk.psi_[s] = a.put(km.psi_[s], n);
  dk.t01_ = a.put(km.t01_, static_cast<size_t>(n) * n);
  const int spp = cfg.steps_per_period;
  PhaseView<T> dp{a.put(ph.sin_, spp + 1), a.put(ph.cos_, spp + 1)};

  // Each thread's scratch (LaneState, sample stack) lives in local memory: make the stack hold the whole frame.
  cudaFuncAttributes attr{};
  check(cudaFuncGetAttributes(&attr, lane_kernel<T>), "cudaFuncGetAttributes");
  size_t stack = 0;
  check(cudaDeviceGetLimit(&stack, cudaLimitStackSize), "cudaDeviceGetLimit");
  if (stack < attr.localSizeBytes + 4096)
    check(cudaDeviceSetLimit(cudaLimitStackSize, attr.localSizeBytes + 4096), "cudaDeviceSetLimit(stack)");

  cudaEvent_t start, stop;
  check(cudaEventCreate(&start), "cudaEventCreate");
  check(cudaEventCreate(&stop), "cudaEventCreate");
  const unsigned blocks = static_cast<unsigned>((w + kThreads - 1) / kThreads);
  check(cudaEventRecord(start), "cudaEventRecord");
  lane_kernel<T><<<blocks, kThreads>>>(d, dk, dp, cfg);
  check(cudaGetLastError(), "lane kernel launch");
  check(cudaEventRecord(stop), "cudaEventRecord");
  check(cudaEventSynchronize(stop), "lane kernel");
  float ms = 0;
  check(cudaEventElapsedTime(&ms, start, stop), "cudaEventElapsedTime");
  cudaEventDestroy(start);
  cudaEventDestroy(stop);

  // Final state (a period boundary) into the host's A buffers, and the per-lane results.
  const bool flip = (static_cast<int64_t>(host.periods) * spp) % 2 == 1;
  get(host.xa, flip ? d.xb : d.xa, nm);
  get(host.va, flip ? d.vb : d.va, nm);
  get(host.state, d.state, w);
  get(host.status, d.status, w);
  get(host.count, d.count, w);
  get(host.switches, d.switches, w);
  get(host.approach, d.approach, w);
  offsets.assign(w + 1, 0);
  for (size_t l = 0; l < w; ++l) offsets[l + 1] = offsets[l] + host.count[l];
  impacts.assign(static_cast<size_t>(offsets[w]), ImpactRecord{});
  if (offsets[w] > 0) {
    ImpactRecord* packed = a.alloc<ImpactRecord>(static_cast<size_t>(offsets[w]));
    compact_kernel<<<blocks, kThreads>>>(d.impacts, d.count, a.put(offsets.data(), w + 1), W, host.capacity, packed);
    check(cudaGetLastError(), "compact kernel launch");
    check(cudaDeviceSynchronize(), "compact kernel");
    get(impacts.data(), packed, impacts.size());
  }
  return ms / 1e3;
}

template double device_run(const LaneView<double>&, const ModalView<double>&, const PhaseView<double>&,
                           const KernelConfig&, std::vector<int64_t>&, std::vector<ImpactRecord>&);
template double device_run(const LaneView<float>&, const ModalView<float>&, const PhaseView<float>&,
                           const KernelConfig&, std::vector<int64_t>&, std::vector<ImpactRecord>&);

} // namespace vs::kernel
