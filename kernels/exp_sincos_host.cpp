// The host exp and sincos, instantiated for nvcc's host pass (which declares it without the xsimd definition).
#include "kernels/exp_sincos_host.hpp"

namespace vs::kernel {

template void exp_sincos_host(float*, float*, int, float*, float*, float*);
template void exp_sincos_host(double*, double*, int, double*, double*, double*);
template void exp_sincos_host(long double*, long double*, int, long double*, long double*, long double*);

} // namespace vs::kernel
