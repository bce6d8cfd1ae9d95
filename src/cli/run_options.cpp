#include "cli/run_options.hpp"

#include "cli/param_options.hpp"
#include "io/modal_h5.hpp"
#include "kernels/cuda_backend.hpp"
#include "model/modes.hpp"
#include "sweep/mode_selection.hpp"

#include <cmath>

namespace vs::cli {

namespace {
std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}
} // namespace

void RunOptions::add_to(CLI::App& app) {
  app.add_option("--transient", transient, "excitation periods run before recording (default 100)");
  app.add_option("--record", record, "excitation periods recorded (default 50)");
  app.add_option("--precision", precision, "double or float");
  app.add_option("--threads", threads, "OpenMP threads (default: all cores)");
  app.add_option("--target", target, "instruction set: best, scalar, sse2, avx2, avx512");
  app.add_option("--steps-per-period", steps, "kernel grid per excitation period (default 32)");
  app.add_option("--modal", modal_file, "read modal data from this HDF5 file instead of solving the modes");
}

SweepSpec RunOptions::spec(bool allow_auto) const {
  SweepSpec s;
  if (transient < 0 || transient > 100000000)
    throw UsageError("--transient = " + std::to_string(transient) + ": must be in [0, 1e8] periods");
  // The kernel keeps room for 16 impacts per recorded period per lane of a block (24 bytes each; 16 lanes a block
  // in float on AVX-512): 1e5 periods are 614 MB a thread.
  if (record < 1 || record > 100000)
    throw UsageError(
        "--record = " + std::to_string(record) +
        ": must be in [1, 1e5] periods (the kernel keeps room for 16 impacts per recorded period per lane: "
        "more would exhaust memory)");
  if (steps < 4 || steps > 100000)
    throw UsageError("--steps-per-period = " + std::to_string(steps) + ": must be in [4, 100000]");
  if (threads < 0 || threads > 4096)
    throw UsageError("--threads = " + std::to_string(threads) + ": must be in [0, 4096]");
  s.kernel.transient = transient;
  s.kernel.record = record;
  s.kernel.steps_per_period = steps;
  s.kernel.drop_unexcited = !all_modes;
  s.threads = threads;
  if (precision == "double" || (allow_auto && precision == "auto"))
    s.precision = Precision::Double;
  else if (precision == "float")
    s.precision = Precision::Float;
  else
    throw UsageError("--precision = " + precision +
                     (allow_auto ? ": must be double, float or auto" : ": must be double or float"));
  const std::pair<const char*, Target> names[] = {{"best", Target::Best},
                                                  {"scalar", Target::Scalar},
                                                  {"sse2", Target::SSE2},
                                                  {"avx2", Target::AVX2},
                                                  {"avx512", Target::AVX512}};
  bool found = false;
  for (const auto& [name, t] : names)
    if (target == name) s.target = t, found = true;
  if (!found) throw UsageError("--target = " + target + ": must be best, scalar, sse2, avx2 or avx512");
  bool available = s.target == Target::Best;
  for (Target t : available_targets()) available |= t == s.target;
  if (!available) throw UsageError("--target = " + target + ": this CPU does not support it");
  return s;
}

ModalSource RunOptions::modal(const Params& p, int modes) const {
  if (modal_file.empty()) return {solve_modes(p).modal(), "exact"};
  ModalSource src{read_modal_h5(modal_file), modal_file};
  if (modes > src.model.modes)
    throw UsageError("--modes = " + std::to_string(modes) + ": the --modal file " + modal_file + " holds " +
                     std::to_string(src.model.modes) + " modes per state");
  if (modes > 0 && modes < src.model.modes) src.model = truncate_modes(src.model, modes);
  return src;
}

Backend parse_backend(const std::string& name) {
  if (name == "cpu") return Backend::Cpu;
  if (name != "cuda") throw UsageError("--backend = " + name + ": must be cpu or cuda");
  const std::string why = cuda_unavailable();
  if (!why.empty()) throw UsageError("--backend cuda: " + why);
  return Backend::Cuda;
}

void check_omega(double omega_star, const char* option) {
  if (!(std::isfinite(omega_star) && omega_star > 0 && omega_star <= 1e6))
    throw UsageError(std::string(option) + ": omega* = " + num(omega_star) + " must be in (0, 1e6]");
}

} // namespace vs::cli
