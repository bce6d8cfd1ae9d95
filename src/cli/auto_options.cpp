#include "cli/auto_options.hpp"

#include "cli/param_options.hpp"

#include <cstdio>
#include <numeric>

namespace vs::cli {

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
  check_auto_configs(modes, precision);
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
