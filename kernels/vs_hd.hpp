// Marks the per-lane code that is compiled for both the CPU and the GPU.
#pragma once

#ifdef __CUDACC__
#define VS_HD __host__ __device__ ///< a function the CPU kernels and the CUDA backend share
#else
#define VS_HD
#endif

namespace vs::kernel {

/// Reads read-only data shared by all lanes (modal data, phase table): through the read-only cache on the GPU.
template <class T> VS_HD inline T ro_load(const T* p) {
#ifdef __CUDA_ARCH__
  return __ldg(p);
#else
  return *p;
#endif
}

} // namespace vs::kernel
