// The CUDA backend's interface in a build without CUDA support.
#include "kernels/cuda_backend.hpp"

#include <stdexcept>

namespace vs {

namespace {
const char* const kNoCuda = "this build has no CUDA support (reconfigure with -DVIBROSWEEP_CUDA=ON)";
}

bool cuda_built() {
  return false;
}

std::string cuda_unavailable() {
  return kNoCuda;
}

std::string cuda_device_name() {
  return "";
}

void run_lanes_cuda(const ModalModel&, const std::vector<LaneSpec>&, const KernelConfig&, Precision, LaneResults&,
                    const std::vector<LaneStart>*, GpuRunStats*) {
  throw std::runtime_error(kNoCuda);
}

} // namespace vs
