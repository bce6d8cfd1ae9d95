#include "bench/tradeoff/study_point.hpp"

#include <fstream>
#include <stdexcept>

namespace vs::tradeoff {

void write_csv(const std::string& path, const std::vector<StudyPoint>& points) {
  std::ofstream f(path);
  if (!f) throw std::runtime_error("cannot write " + path);
  f.precision(6);
  f << "knob,setting,precision,N,steps_per_period,safety,root_tol,odeint_tol,lane_periods_per_s,impulse_rel_err,"
       "time_rel_err,count_mismatches,pareto\n";
  for (const StudyPoint& p : points)
    f << p.knob << ',' << p.setting << ',' << p.precision << ',' << p.modes << ',' << p.steps_per_period << ','
      << p.safety << ',' << p.root_tol << ',' << p.odeint_tol << ',' << p.lane_periods_per_s << ',' << p.impulse_rel_err
      << ',' << p.time_rel_err << ',' << p.count_mismatches << ',' << (p.pareto ? 1 : 0) << '\n';
  if (!f) throw std::runtime_error("error writing " + path);
}

} // namespace vs::tradeoff
