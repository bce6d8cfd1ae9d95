# The CUDA backend (docs/gpu.md): on by default when a CUDA compiler is found (PATH or /usr/local/cuda). Without it
# the core gets a stub that reports the missing support; the CPU build never needs a GPU or its driver.
include(CheckLanguage)
if(NOT CMAKE_CUDA_COMPILER AND EXISTS /usr/local/cuda/bin/nvcc)
  find_program(VIBROSWEEP_NVCC_ON_PATH nvcc)
  if(NOT VIBROSWEEP_NVCC_ON_PATH)
    set(CMAKE_CUDA_COMPILER /usr/local/cuda/bin/nvcc)
  endif()
endif()
check_language(CUDA)
set(VIBROSWEEP_CUDA_DEFAULT OFF)
if(CMAKE_CUDA_COMPILER)
  set(VIBROSWEEP_CUDA_DEFAULT ON)
endif()
option(VIBROSWEEP_CUDA "Build the CUDA backend (--backend cuda)" ${VIBROSWEEP_CUDA_DEFAULT})

if(VIBROSWEEP_CUDA)
  if(NOT CMAKE_CUDA_ARCHITECTURES)
    set(CMAKE_CUDA_ARCHITECTURES 80 90) # A100, H100 (CUDA 13 needs sm_75 or newer)
  endif()
  enable_language(CUDA)
  find_package(CUDAToolkit REQUIRED)
  # The core was created before CUDA was enabled: give it the architectures. The .cu files are C++17 (CMake 3.25 does
  # not know nvcc 13's C++20 flag), so the headers they include stay C++17; -fmad=false: no contraction into FMA, so
  # the lane code rounds like the CPU's scalar path.
  set_target_properties(vibrosweep_core PROPERTIES CUDA_ARCHITECTURES "${CMAKE_CUDA_ARCHITECTURES}" CUDA_STANDARD 17)
  target_sources(vibrosweep_core PRIVATE kernels/cuda/backend.cpp kernels/cuda/device.cu kernels/cuda/lane_kernel.cu)
  set_source_files_properties(kernels/cuda/device.cu kernels/cuda/lane_kernel.cu PROPERTIES COMPILE_OPTIONS
                              "--expt-relaxed-constexpr;-fmad=false;-Xcompiler=-Wall,-Wextra;-Werror=all-warnings")
  target_link_libraries(vibrosweep_core PUBLIC CUDA::cudart_static) # loads the driver (libcuda) at run time
else()
  target_sources(vibrosweep_core PRIVATE kernels/cuda/no_cuda.cpp)
endif()
message(STATUS "vibrosweep CUDA backend: ${VIBROSWEEP_CUDA}")
