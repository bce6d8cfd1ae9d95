// One point of the speed-accuracy chart: a knob's setting, its cost and its error; and the chart's CSV file.
#pragma once

#include <string>
#include <vector>

namespace vs::tradeoff {

/// One measured setting (one row of docs/perf/speed-accuracy.csv).
struct StudyPoint {
  std::string knob;      ///< precision, modes, steps_per_period, safety, root_tolerance, odeint
  std::string setting;   ///< the knob's value as text
  std::string precision; ///< float, double, long double (with the target: "double avx512")
  int modes = 8;
  int steps_per_period = 32;
  double safety = 1;
  double root_tol = 0;
  double odeint_tol = 0; ///< 0 for kernel points
  double lane_periods_per_s = 0;
  double impulse_rel_err = 0; ///< 1 when count_mismatches > 0 (a failed point)
  double time_rel_err = 0;    ///< as a fraction of the excitation period; 1 when count_mismatches > 0
  int count_mismatches = 0;
  bool pareto = false;
};

/// Writes the points as CSV with the header knob,setting,precision,N,...,pareto; throws std::runtime_error.
void write_csv(const std::string& path, const std::vector<StudyPoint>& points);

} // namespace vs::tradeoff
