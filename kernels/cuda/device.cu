// Whether a CUDA device is usable, and which (cudart loads the driver at run time: no driver is a clean error).
#include "kernels/cuda/device_run.hpp"
#include "kernels/cuda_backend.hpp"

#include <cuda_runtime.h>

#include <stdexcept>
#include <string>

namespace vs {

bool cuda_built() {
  return true;
}

std::string cuda_unavailable() {
  int count = 0;
  const cudaError_t e = cudaGetDeviceCount(&count);
  if (e != cudaSuccess) return std::string("no usable CUDA device (") + cudaGetErrorString(e) + ")";
  if (count == 0) return "no CUDA device found";
  return "";
}

std::string cuda_device_name() {
  if (!cuda_unavailable().empty()) return "";
  int dev = 0;
  cudaDeviceProp prop{};
  if (cudaGetDevice(&dev) != cudaSuccess || cudaGetDeviceProperties(&prop, dev) != cudaSuccess) return "";
  return prop.name;
}

namespace kernel {

size_t device_free_bytes() {
  size_t free = 0, total = 0;
  const cudaError_t e = cudaMemGetInfo(&free, &total);
  if (e != cudaSuccess) throw std::runtime_error(std::string("CUDA cudaMemGetInfo: ") + cudaGetErrorString(e));
  return free;
}

} // namespace kernel

} // namespace vs
