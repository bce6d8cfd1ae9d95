#include "sweep/run_inputs.hpp"

#include "io/modal_h5.hpp"
#include "kernels/cuda_backend.hpp"
#include "model/modes.hpp"
#include "model/param_input.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numeric>

namespace vs {

namespace {
std::string num(double v, const char* format = "%.17g") {
  char buf[32];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}
} // namespace

Params ParamInput::load() const {
  std::vector<std::string> all = sets;
  if (auto_modes() && !allow_auto_modes)
    throw UsageError("--modes = auto: only sweep chooses the mode count; give a number in [1, " +
                     std::to_string(kMaxModes) + "]");
  if (!modes.empty() && !auto_modes()) {
    char* end = nullptr;
    const long n = std::strtol(modes.c_str(), &end, 10);
    if (end == modes.c_str() || *end != '\0' || n < 1 || n > kMaxModes)
      throw UsageError("--modes = " + modes + ": must be an integer in [1, " + std::to_string(kMaxModes) + "]" +
                       (allow_auto_modes ? " or auto" : ""));
    all.push_back("model.modes=" + modes);
  }
  return load_params(preset, config, all);
}

void check_modal_overrides(const ParamInput& params, const std::string& modal_file) {
  if (modal_file.empty()) return;
  for (const std::string& set : params.sets) {
    const std::string key = set.substr(0, set.find('='));
    const bool fixed = key.starts_with("beam1.") || key.starts_with("beam2.") || key.starts_with("body.") ||
                       key == "contact.k" || key == "contact.kstar" || key == "contact.a" || key == "model.modes";
    if (fixed)
      throw UsageError("--set " + key + ": the --modal file " + modal_file +
                       " fixes it (its modes were solved for its own structure and contact); solve the modes "
                       "again with `vibrosweep modes`, or leave out --modal");
  }
}

SweepSpec RunInput::spec(bool allow_auto) const {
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

ModalSource RunInput::modal(const Params& p, int modes) const {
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

void check_auto_configs(const ModeSelectionConfig& modes, const PrecisionSelectionConfig& precision) {
  if (!(modes.tol > 0 && modes.tol <= 1))
    throw UsageError("--modes-tol = " + num(modes.tol, "%.6g") +
                     ": must be in (0, 1] (fraction of the largest peak impulse)");
  if (modes.max_modes < 2 || modes.max_modes > kMaxModes)
    throw UsageError("--modes-max = " + std::to_string(modes.max_modes) + ": must be in [2, " +
                     std::to_string(kMaxModes) + "]");
  if (modes.pilot < 4 || modes.pilot > 1000)
    throw UsageError("--modes-pilot = " + std::to_string(modes.pilot) + ": must be in [4, 1000]");
  if (!(precision.accuracy >= 1e-7 && precision.accuracy <= 0.1))
    throw UsageError("--accuracy = " + num(precision.accuracy, "%.6g") + ": must be in [1e-7, 0.1] (relative impulse)");
}

bool choose_modes(const RunInput& run, Params& p, const std::vector<double>& grid, const SweepSpec& spec,
                  const ModeSelectionConfig& cfg, bool quiet, const std::atomic<bool>& stop, ModalSource& src,
                  ModeSelection& sel) {
  Params largest = p;
  largest.modes = cfg.max_modes;
  src = run.modal(largest);
  std::vector<double> pilot;
  for (size_t i : pilot_indices(grid.size(), cfg.pilot)) pilot.push_back(grid[i]);
  sel = select_modes(src.model, lanes_for(p, src.model.omega1, pilot), spec, cfg, stop);
  if (sel.chosen == 0) return false;
  p.modes = sel.chosen;
  // Solved afresh for the chosen N, so the sweep is the one `--modes N` gives (a modal file is cut to N).
  if (run.modal_file.empty())
    src = run.modal(p);
  else
    src.model = truncate_modes(src.model, sel.chosen);
  if (quiet) return true;
  const int used = std::accumulate(sel.pilot_used.begin(), sel.pilot_used.end(), 0);
  std::fprintf(stderr, "modes auto: %zu pilot frequencies (%d used, %zu not periodic at N = %d), tol %g, %.2f s\n",
               sel.pilot_omega.size(), used, sel.pilot_omega.size() - used, sel.reference, sel.tol, sel.seconds);
  std::fprintf(stderr, "%6s %12s %12s %12s %12s\n", "N", "error", "worst omega*", "top S0 w*", "top S1 w*");
  for (size_t k = 0; k < sel.candidates.size(); ++k) {
    const char* note = sel.candidates[k] == sel.chosen  ? "  <- chosen"
                       : k + 1 == sel.candidates.size() ? "  reference"
                                                        : "";
    if (std::isnan(sel.error[k]))
      std::fprintf(stderr, "%6d %12s %12s %12.4g %12.4g\n", sel.candidates[k], "not run", "-", sel.top_omega0[k],
                   sel.top_omega1[k]);
    else
      std::fprintf(stderr, "%6d %12.4g %12.6g %12.4g %12.4g%s\n", sel.candidates[k], sel.error[k], sel.worst_omega[k],
                   sel.top_omega0[k], sel.top_omega1[k], note);
  }
  if (!sel.converged)
    std::fprintf(
        stderr,
        "vibrosweep: warning: N = %d differs from the reference N = %d by %.3g > tol: the reference may not be "
        "converged either; raise --modes-max\n",
        sel.candidates[sel.candidates.size() - 2], sel.reference, sel.error[sel.candidates.size() - 2]);
  return true;
}

} // namespace vs
