// The CUDA backend's host side: lane tables built on the host (LaneBlock::init over all lanes of a chunk, lane
// stride = chunk size), the device run, and the results in the CPU path's layout.
#include "kernels/collect_lane.hpp"
#include "kernels/cuda/device_run.hpp"
#include "kernels/cuda_backend.hpp"
#include "kernels/lane_events.hpp"
#include "model/modal_model.hpp"

#include <algorithm>
#include <chrono>
#include <stdexcept>

namespace vs {

namespace {

constexpr int64_t kMaxChunkLanes = int64_t{1} << 20; ///< bounds the host tables (a few GB at N = 8)

// All lanes in chunks at value type T; fills `out` like run_lanes.
template <class T>
void run_typed(const ModalModel& model, const std::vector<LaneSpec>& lanes, const KernelConfig& cfg, LaneResults& out,
               const std::vector<LaneStart>* starts, GpuRunStats& stats) {
  const kernel::KernelModel<T> km = kernel::make_kernel_model<T>(model);
  const kernel::PhaseTable<T> ph(cfg.steps_per_period);
  const auto n = static_cast<int64_t>(lanes.size());
  const int N = model.modes, capacity = cfg.max_impacts_per_period * cfg.record;
  kernel::size_results(out, static_cast<int>(n), N, cfg);
  out.offsets.assign(1, 0);
  out.impacts.clear();
  // Chunks fit in half the free device memory.
  const int64_t fit =
      static_cast<int64_t>(kernel::device_free_bytes() / 2 / kernel::device_bytes_per_lane(sizeof(T), N, capacity));
  const int64_t chunk = std::max<int64_t>(1, std::min(kMaxChunkLanes, fit));
  for (int64_t first = 0; first < n; first += chunk) {
    const int width = static_cast<int>(std::min(chunk, n - first));
    kernel::LaneBlock<T> b;
    b.init(km, lanes.data() + first, starts ? starts->data() + first : nullptr, width, width, cfg, false);
    std::vector<int64_t> offsets;
    std::vector<ImpactRecord> impacts;
    stats.kernel_seconds += kernel::device_run(b.view(), km.view(), ph.view(), cfg, offsets, impacts);
    for (int l = 0; l < width; ++l) kernel::collect_lane(b, l, static_cast<int>(first) + l, N, cfg, out);
    const int64_t base = out.offsets.back();
    for (int l = 0; l < width; ++l) out.offsets.push_back(base + offsets[l + 1]);
    out.impacts.insert(out.impacts.end(), impacts.begin(), impacts.end());
  }
}

} // namespace

void run_lanes_cuda(const ModalModel& model, const std::vector<LaneSpec>& lanes, const KernelConfig& cfg,
                    Precision precision, LaneResults& out, const std::vector<LaneStart>* starts, GpuRunStats* stats) {
  if (starts && starts->size() != lanes.size()) throw std::invalid_argument("run_lanes_cuda: one start per lane");
  if (cfg.tangents != 0 || cfg.strobe != 0)
    throw std::invalid_argument("the CUDA backend computes no tangents or stroboscopic states (--analyze, "
                                "multi-start grouping): use the CPU backend");
  if (precision == Precision::LongDouble) throw std::invalid_argument("the CUDA backend runs double or float");
  if (!(cfg.root_tolerance >= 0 && cfg.root_tolerance < 0.5))
    throw std::invalid_argument("run_lanes_cuda: root_tolerance must be in [0, 0.5) of a step");
  const std::string why = cuda_unavailable();
  if (!why.empty()) throw std::runtime_error("--backend cuda: " + why);
  const auto t0 = std::chrono::steady_clock::now();
  GpuRunStats s;
  if (precision == Precision::Double)
    run_typed<double>(model, lanes, cfg, out, starts, s);
  else
    run_typed<float>(model, lanes, cfg, out, starts, s);
  s.total_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (stats) *stats = s;
}

} // namespace vs
