// Entry point of vibrosweep_bench: Google Benchmark's main with the kernel's instruction set in the context.
#include "kernels/kernel_api.hpp"

#include <benchmark/benchmark.h>

#include <string>

int main(int argc, char** argv) {
  const vs::Target best = vs::best_target();
  benchmark::AddCustomContext("vibrosweep_best_target", vs::target_name(best));
  benchmark::AddCustomContext("batch_width_double", std::to_string(vs::batch_width(best, vs::Precision::Double)));
  benchmark::AddCustomContext("batch_width_float", std::to_string(vs::batch_width(best, vs::Precision::Float)));
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
