// The block loop instantiated for scalar.
#include "kernels/arch_kernels.hpp"
#include "kernels/batch_kernel.hpp"

namespace vs::kernel {

template <class T>
void run_block_scalar(const KernelModel<T>& km, LaneBlock<T>& b, const KernelConfig& cfg, const PhaseTable<T>& ph) {
  run_block<T, ScalarArch>(km, b, cfg, ph);
}

template void run_block_scalar(const KernelModel<double>&, LaneBlock<double>&, const KernelConfig&,
                               const PhaseTable<double>&);
template void run_block_scalar(const KernelModel<float>&, LaneBlock<float>&, const KernelConfig&,
                               const PhaseTable<float>&);
template void run_block_scalar(const KernelModel<long double>&, LaneBlock<long double>&, const KernelConfig&,
                               const PhaseTable<long double>&);

} // namespace vs::kernel
