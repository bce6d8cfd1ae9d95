// The block loop instantiated for avx2.
#include "kernels/arch_kernels.hpp"
#include "kernels/batch_kernel.hpp"

namespace vs::kernel {

template <class T>
void run_block_avx2(const KernelModel<T>& km, LaneBlock<T>& b, const KernelConfig& cfg, const PhaseTable<T>& ph) {
  run_block<T, xsimd::fma3<xsimd::avx2>>(km, b, cfg, ph);
}

template void run_block_avx2(const KernelModel<double>&, LaneBlock<double>&, const KernelConfig&,
                             const PhaseTable<double>&);
template void run_block_avx2(const KernelModel<float>&, LaneBlock<float>&, const KernelConfig&,
                             const PhaseTable<float>&);

} // namespace vs::kernel
