#include "cli/run_options.hpp"

namespace vs::cli {

void RunOptions::add_to(CLI::App& app) {
  app.add_option("--transient", transient, "excitation periods run before recording (default 100)");
  app.add_option("--record", record, "excitation periods recorded (default 50)");
  app.add_option("--precision", precision, "double or float");
  app.add_option("--threads", threads, "OpenMP threads (default: all cores)");
  app.add_option("--target", target, "instruction set: best, scalar, sse2, avx2, avx512");
  app.add_option("--steps-per-period", steps, "kernel grid per excitation period (default 32)");
  app.add_option("--modal", modal_file, "read modal data from this HDF5 file instead of solving the modes");
}

} // namespace vs::cli
