#include "cli/auto_options.hpp"

#include "cli/param_options.hpp"
#include "cli/terminal.hpp"
#include "sweep/sweep.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>

namespace vs::cli {

namespace {
std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}
} // namespace

void AutoOptions::add_to(CLI::App& app) {
  tol_ = app.add_option("--modes-tol", modes.tol,
                        "--modes auto: largest spectrum error, fraction of the largest peak impulse (default 0.02)");
  max_ = app.add_option("--modes-max", modes.max_modes, "--modes auto: largest candidate and reference (default 24)");
  pilot_ = app.add_option("--modes-pilot", modes.pilot, "--modes auto: pilot frequencies from the grid (default 32)");
  accuracy_ = app.add_option("--accuracy", precision.accuracy,
                             "--precision auto: relative impulse accuracy asked of float lanes (default 1e-4)");
}

void AutoOptions::check(bool auto_modes, bool auto_precision) const {
  for (const CLI::Option* o : {tol_, max_, pilot_})
    if (o->count() && !auto_modes) throw UsageError(o->get_name() + " needs --modes auto");
  if (accuracy_->count() && !auto_precision) throw UsageError("--accuracy needs --precision auto");
  if (!(modes.tol > 0 && modes.tol <= 1))
    throw UsageError("--modes-tol = " + num(modes.tol) + ": must be in (0, 1] (fraction of the largest peak impulse)");
  if (modes.max_modes < 2 || modes.max_modes > kMaxModes)
    throw UsageError("--modes-max = " + std::to_string(modes.max_modes) + ": must be in [2, " +
                     std::to_string(kMaxModes) + "]");
  if (modes.pilot < 4 || modes.pilot > 1000)
    throw UsageError("--modes-pilot = " + std::to_string(modes.pilot) + ": must be in [4, 1000]");
  if (!(precision.accuracy >= 1e-7 && precision.accuracy <= 0.1))
    throw UsageError("--accuracy = " + num(precision.accuracy) + ": must be in [1e-7, 0.1] (relative impulse)");
}

bool choose_modes(const RunOptions& run, Params& p, const std::vector<double>& grid, const SweepSpec& spec,
                  const ModeSelectionConfig& cfg, bool quiet, ModalSource& src, ModeSelection& sel) {
  Params largest = p;
  largest.modes = cfg.max_modes;
  src = run.modal(largest);
  std::vector<double> pilot;
  for (size_t i : pilot_indices(grid.size(), cfg.pilot)) pilot.push_back(grid[i]);
  sel = select_modes(src.model, lanes_for(p, src.model.omega1, pilot), spec, cfg, stop_requested());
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

void print_precision_selection(const PrecisionSelection& sel) {
  const auto blocks = static_cast<int64_t>(sel.block_float.size());
  const int64_t fb = std::accumulate(sel.block_float.begin(), sel.block_float.end(), int64_t{0});
  const int64_t fl = std::accumulate(sel.lane_float.begin(), sel.lane_float.end(), int64_t{0});
  std::fprintf(stderr,
               "precision auto: %lld of %lld blocks of %d lanes in float (%.1f%% of lanes), accuracy %g; %lld sent "
               "back to double after the float pass\n",
               static_cast<long long>(fb), static_cast<long long>(blocks), sel.block,
               sel.lane_float.empty() ? 0.0
                                      : 100.0 * static_cast<double>(fl) / static_cast<double>(sel.lane_float.size()),
               sel.accuracy, static_cast<long long>(sel.blocks_forced));
}

} // namespace vs::cli
