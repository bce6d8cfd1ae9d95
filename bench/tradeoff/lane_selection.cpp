#include "bench/tradeoff/lane_selection.hpp"

#include "sweep/sweep.hpp"

#include <atomic>

namespace vs::tradeoff {

std::vector<LaneAnalysis> classify_lanes(const ModalModel& model, const std::vector<LaneSpec>& lanes,
                                         const std::vector<LaneStart>& starts) {
  const AnalysisConfig a;
  SweepSpec spec;
  spec.kernel.transient = 0;
  spec.kernel.record = 2 * a.pmax; // room for the longest period's repeat check
  spec.kernel = analysis_kernel(spec.kernel, a);
  for (const LaneSpec& l : lanes) spec.omega_star.push_back(l.omega_star);
  const std::atomic<bool> never{false};
  const SweepResult run = run_sweep(model, lanes, spec, never, nullptr, &starts);
  return analyze_lanes(model, lanes, spec, run, a);
}

bool periodic_with_contacts(const LaneAnalysis& a) {
  return a.label_code == kLabelHarmonic || a.label_code == kLabelFractional || a.label_code == kLabelPeriodic;
}

} // namespace vs::tradeoff
