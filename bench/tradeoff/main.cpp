// vibrosweep_tradeoff: the speed-accuracy study. Every knob that trades cost for accuracy (precision, modes N,
// detector step density and safety, root tolerance, and Boost.Odeint's tolerance) is set in turn on a fixed workload
// of the paper preset; each setting's lane-periods per second (median of repetitions) and its error against a
// high-precision reference go to one CSV row (tools/speed-accuracy plots it).
//
// Workload: every lane is first settled (`settle` periods from rest, untimed); the timed runs start there and run
// transient + record periods, so that errors are those of the attractor, not of a transient whose near-grazing
// contacts amplify them. Odeint cannot start from a state: it runs settle + transient + record periods from rest.
// Reference: the scalar kernel in long double (x87 80-bit) with default knobs at the same N, from the long double
// settled state; for the modes knob, the double kernel at a converged N, each N settled in its own model (model
// truncation, not numerics). Errors are measured on the lanes the analysis finds periodic with contacts at both N
// (chaotic lanes have no pointwise reference) and whose long double contact count does not change from 32 to 48
// detector steps per period. The switch-map points compare the plain map (the kernel's) and the gap-consistent one
// (Boost.Odeint, the only place it exists) at each N against the converged N, on odeint's lanes.
#include "bench/paper_workload.hpp"
#include "bench/tradeoff/lane_error.hpp"
#include "bench/tradeoff/lane_selection.hpp"
#include "bench/tradeoff/pareto.hpp"
#include "bench/tradeoff/settle.hpp"
#include "bench/tradeoff/study_point.hpp"
#include "bench/tradeoff/timed_run.hpp"

#include <CLI/CLI.hpp>
#include <omp.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace vs::tradeoff {
namespace {

using bench::paper_lanes;
using bench::paper_model;

// The study's options.
struct Options {
  int lanes = 256, settle = 1000, transient = 0, record = 100, reps = 5, threads = 1, modes = 8, converged = 48;
  int odeint_every = 24, odeint_reps = 3;
  double map_tol = 1e-11; ///< odeint's tolerance on the switch-map points
  std::string out = "speed-accuracy.csv", lanes_out;
};

// A number as the CSV's setting text (shortest round-trip form: 0.25, 1e-08).
std::string text(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

// One chart point before it is timed: its CSV fields, its run, and what its contacts are compared with.
struct Job {
  StudyPoint point;
  TimedRun run;
  const Impacts* ref = nullptr;
  const std::vector<int>* lanes = nullptr; ///< compared lanes
  Pairing pairing;
};

// The study: every point, in knob order.
class Study {
public:
  explicit Study(const Options& o) : o_(o), model_(paper_model(o.modes)), lanes_(paper_lanes(model_, o.lanes)) {
    cfg_.transient = o.transient;
    cfg_.record = o.record;
    cfg_.drop_unexcited = false; // every point at its N, like the Odeint points (but those of knob "unexcited")
  }

  // Selects the lanes, runs the references, times every point in interleaved rounds and measures its error;
  // returns the points with the Pareto front marked.
  std::vector<StudyPoint> run() {
    select_lanes();
    const std::string best = "double " + target_name(best_target());
    std::vector<Job> jobs;
    // The reference's own point: its error is its change from 32 to 48 detector steps per period.
    jobs.push_back(kernel_job("precision", "long double (32 vs 48 steps)", "long double scalar", cfg_,
                              Precision::LongDouble, Target::Scalar));
    jobs.back().ref = &ref48_.impacts;
    jobs.push_back(kernel_job("precision", "double scalar", "double scalar", cfg_, Precision::Double, Target::Scalar));
    jobs.push_back(kernel_job("precision", best, best, cfg_, Precision::Double, Target::Best));
    const std::string flt = "float " + target_name(best_target());
    jobs.push_back(kernel_job("precision", flt, flt, cfg_, Precision::Float, Target::Best));
    // The default of a user's sweep: the same N with the modes nothing excites left out (exact).
    KernelConfig dropped = cfg_;
    dropped.drop_unexcited = true;
    jobs.push_back(kernel_job("unexcited", best, best, dropped, Precision::Double, Target::Best));
    jobs.push_back(kernel_job("unexcited", flt, flt, dropped, Precision::Float, Target::Best));
    for (int n : {2, 4, 6, 8, 12, 16, 24, 32}) {
      if (n >= o_.converged) break;
      const ModalModel& m = paper_model(n);
      Job j = job("modes", std::to_string(n), best, cfg_, n);
      j.run = kernel_run(m, lanes_, settled(n), cfg_,
                         Precision::Double, Target::Best, o_.reps);
      j.ref = &converged_.impacts;
      j.pairing.period = &period_conv_;
      jobs.push_back(std::move(j));
    }
    for (size_t i = 0; i < used_.size(); i += o_.odeint_every) odeint_lanes_.push_back(used_[i]);
    // The switch maps' convergence with N on the odeint lanes: the kernel's plain map (settled, as the modes knob) and
    // the gap-consistent map through odeint (from rest), both against the converged N.
    KernelConfig from_rest = cfg_;
    from_rest.transient += o_.settle;
    for (int n : {2, 4, 6, 8, 12, 16, 24}) {
      if (n >= o_.converged) break;
      const ModalModel& m = paper_model(n);
      Job plain = job("map_plain", std::to_string(n), best, cfg_, n);
      plain.run = kernel_run(m, lanes_, settled(n), cfg_,
                             Precision::Double, Target::Best, 1);
      plain.ref = &converged_.impacts;
      plain.lanes = &odeint_lanes_;
      plain.pairing.period = &period_conv_;
      jobs.push_back(std::move(plain));
      Job gap = job("map_gap_consistent", std::to_string(n), "double dopri5", cfg_, n);
      gap.point.odeint_tol = o_.map_tol;
      gap.run = odeint_run(m, lanes_, odeint_lanes_, from_rest, o_.map_tol, 1, test::SwitchMap::GapConsistent);
      gap.ref = &converged_.impacts;
      gap.lanes = &odeint_lanes_;
      gap.pairing.offset = o_.settle;
      gap.pairing.period = &period_conv_;
      jobs.push_back(std::move(gap));
    }
    for (int spp : {8, 12, 16, 24, 48, 64}) {
      KernelConfig c = cfg_;
      c.steps_per_period = spp;
      jobs.push_back(kernel_job("steps_per_period", std::to_string(spp), best, c, Precision::Double, Target::Best));
    }
    for (double s : {0.25, 0.5, 0.75, 1.5, 2.0, 4.0}) {
      KernelConfig c = cfg_;
      c.safety = s;
      jobs.push_back(kernel_job("safety", text(s), best, c, Precision::Double, Target::Best));
    }
    for (double r : {1e-12, 1e-10, 1e-8, 1e-6, 1e-4, 1e-2}) {
      KernelConfig c = cfg_;
      c.root_tolerance = r;
      jobs.push_back(kernel_job("root_tolerance", text(r), best, c, Precision::Double, Target::Best));
    }
    for (double tol : {1e-6, 1e-8, 1e-10, 1e-12}) {
      Job j = job("odeint", text(tol), "double dopri5", cfg_, o_.modes);
      j.point.odeint_tol = tol;
      j.run = odeint_run(model_, lanes_, odeint_lanes_, from_rest, tol, std::min(o_.reps, o_.odeint_reps));
      j.lanes = &odeint_lanes_;
      j.pairing.offset = o_.settle;
      jobs.push_back(std::move(j));
    }
    std::fprintf(stderr, "speed-accuracy: timing %zu points in interleaved rounds (%d repetitions)\n", jobs.size(),
                 o_.reps);
    std::vector<TimedRun*> runs;
    for (Job& j : jobs) runs.push_back(&j.run);
    time_interleaved(runs);
    std::vector<StudyPoint> pts;
    for (Job& j : jobs) pts.push_back(measured(j));
    mark_pareto(pts, {"modes", "map_plain", "map_gap_consistent"});
    return pts;
  }

  // Writes one row per lane: omega*, both classes, reference contacts, whether compared (and by odeint).
  void write_lanes(const std::string& path) const {
    std::ofstream f(path);
    if (!f) throw std::runtime_error("cannot write " + path);
    f << "omega_star,class_N" << o_.modes << ",class_N" << o_.converged << ",reference_contacts,used,odeint\n";
    for (size_t l = 0; l < lanes_.size(); ++l) {
      const auto in = [&](const std::vector<int>& v) {
        return std::find(v.begin(), v.end(), static_cast<int>(l)) != v.end();
      };
      f << lanes_[l].omega_star << ",\"" << class_[l].label << "\",\"" << class_conv_[l].label << "\","
        << ref_.impacts[l].size() << ',' << in(used_) << ',' << in(odeint_lanes_) << '\n';
    }
  }

private:
  // Settles every lane, classifies it, runs the references (untimed) and picks the compared lanes.
  void select_lanes() {
    std::fprintf(stderr, "speed-accuracy: settling %zu lanes (%d periods, N = %d and %d) and classifying them\n",
                 lanes_.size(), o_.settle, o_.modes, o_.converged);
    starts_ = settle(model_, lanes_, o_.settle, Precision::LongDouble, Target::Scalar);
    const ModalModel& conv = paper_model(o_.converged);
    const std::vector<LaneStart> conv_starts = settle(conv, lanes_, o_.settle, Precision::Double, Target::Best);
    class_ = classify_lanes(model_, lanes_, starts_);
    class_conv_ = classify_lanes(conv, lanes_, conv_starts);
    for (const LaneAnalysis& a : class_conv_) period_conv_.push_back(a.period);
    std::fprintf(stderr, "speed-accuracy: references (long double scalar, N = %d; double, N = %d)\n", o_.modes,
                 o_.converged);
    ref_ = kernel_run(model_, lanes_, starts_, cfg_, Precision::LongDouble, Target::Scalar, 1).once();
    KernelConfig fine = cfg_;
    fine.steps_per_period = 48;
    ref48_ = kernel_run(model_, lanes_, starts_, fine, Precision::LongDouble, Target::Scalar, 1).once();
    converged_ = kernel_run(conv, lanes_, conv_starts, cfg_, Precision::Double, Target::Best, 1).once();
    for (size_t l = 0; l < lanes_.size(); ++l)
      if (periodic_with_contacts(class_[l]) && periodic_with_contacts(class_conv_[l]) && !ref_.impacts[l].empty() &&
          ref_.status[l] == kLaneOk && ref48_.status[l] == kLaneOk && converged_.status[l] == kLaneOk &&
          ref48_.impacts[l].size() == ref_.impacts[l].size())
        used_.push_back(static_cast<int>(l));
    std::fprintf(stderr, "speed-accuracy: %zu of %zu lanes compared\n", used_.size(), lanes_.size());
    if (used_.empty()) throw std::runtime_error("no lane is periodic with contacts: no pointwise reference");
  }

  // Every lane settled in double at N modes, computed once per N.
  const std::vector<LaneStart>& settled(int n) {
    auto it = settled_.find(n);
    if (it == settled_.end())
      it = settled_.emplace(n, settle(paper_model(n), lanes_, o_.settle, Precision::Double, Target::Best)).first;
    return it->second;
  }

  // A point's CSV fields before measurement, compared with the long double reference on the used lanes.
  Job job(const std::string& knob, const std::string& setting, const std::string& precision, const KernelConfig& c,
          int n) const {
    Job j;
    j.point.knob = knob;
    j.point.setting = setting;
    j.point.precision = precision;
    j.point.modes = n;
    j.point.steps_per_period = c.steps_per_period;
    j.point.safety = c.safety;
    j.point.root_tol = c.root_tolerance;
    j.ref = &ref_.impacts;
    j.lanes = &used_;
    return j;
  }

  // A kernel point at N = o_.modes from the long double settled states.
  Job kernel_job(const std::string& knob, const std::string& setting, const std::string& precision,
                 const KernelConfig& c, Precision p, Target t) const {
    Job j = job(knob, setting, precision, c, o_.modes);
    j.run = kernel_run(model_, lanes_, starts_, c, p, t, o_.reps);
    return j;
  }

  // The point of a timed job: its cost and its error (1 where a compared lane's contact count differs).
  StudyPoint measured(Job& j) const {
    j.pairing.status = &j.run.last.status;
    const RunError e = run_error(j.run.last.impacts, *j.ref, *j.lanes, lanes_, j.pairing);
    StudyPoint p = j.point;
    p.lane_periods_per_s = j.run.lane_periods_per_s();
    p.count_mismatches = e.mismatched;
    p.impulse_rel_err = e.mismatched ? 1 : e.impulse_rel;
    p.time_rel_err = e.mismatched ? 1 : e.time_rel;
    std::fprintf(stderr, "speed-accuracy: %-16s %-28s %10.3e lane-periods/s  impulse %.2e  time %.2e  miscounted %d\n",
                 p.knob.c_str(), p.setting.c_str(), p.lane_periods_per_s, e.impulse_rel, e.time_rel, e.mismatched);
    return p;
  }

  Options o_;
  const ModalModel& model_;
  std::vector<LaneSpec> lanes_;
  std::vector<LaneStart> starts_; ///< long double settled states at N = o_.modes
  KernelConfig cfg_;
  std::vector<LaneAnalysis> class_, class_conv_;
  std::vector<int32_t> period_conv_; ///< response period per lane at the converged N
  Outcome ref_, ref48_, converged_;
  std::vector<int> used_, odeint_lanes_;
  std::map<int, std::vector<LaneStart>> settled_; ///< double settled states per N (the modes and switch-map knobs)
};

} // namespace
} // namespace vs::tradeoff

int main(int argc, char** argv) {
  vs::tradeoff::Options o;
  bool quick = false;
  CLI::App app{"Speed against accuracy of every knob of vibrosweep's kernel and of the Boost.Odeint baseline"};
  app.add_option("--out", o.out, "CSV of the chart's points");
  app.add_option("--lanes-out", o.lanes_out, "CSV of the lanes: class, reference contacts, whether compared");
  app.add_option("--lanes", o.lanes, "lanes, omega* evenly over [0.5, 3.5]")->check(CLI::Range(2, 1 << 16));
  app.add_option("--settle", o.settle, "untimed periods from rest before the timed runs")->check(CLI::Range(1, 100000));
  app.add_option("--transient", o.transient, "timed periods before recording")->check(CLI::Range(0, 100000));
  app.add_option("--record", o.record, "periods recorded")->check(CLI::Range(1, 100000));
  app.add_option("--reps", o.reps, "timed repetitions per point (median)")->check(CLI::Range(1, 100));
  app.add_option("--threads", o.threads, "OpenMP threads")->check(CLI::Range(1, 1024));
  app.add_option("--converged", o.converged, "modes of the modes knob's reference")->check(CLI::Range(9, 100));
  app.add_option("--odeint-every", o.odeint_every, "odeint runs every k-th compared lane")->check(CLI::Range(1, 1000));
  app.add_option("--odeint-reps", o.odeint_reps, "at most this many timed repetitions of an odeint point")
      ->check(CLI::Range(1, 100));
  app.add_flag("--quick", quick,
               "64 lanes, 40 recorded and 500 settling periods, 3 repetitions, odeint 1 on every "
               "16th lane (under a minute)");
  CLI11_PARSE(app, argc, argv);
  if (quick) { // defaults of the quick run; options given on the command line win
    if (!app.count("--lanes")) o.lanes = 64;
    if (!app.count("--record")) o.record = 40;
    if (!app.count("--reps")) o.reps = 3;
    if (!app.count("--settle")) o.settle = 500;
    if (!app.count("--odeint-every")) o.odeint_every = 16;
    if (!app.count("--odeint-reps")) o.odeint_reps = 1;
  }
  omp_set_num_threads(o.threads);
  try {
    vs::tradeoff::Study study(o);
    const auto points = study.run();
    vs::tradeoff::write_csv(o.out, points);
    if (!o.lanes_out.empty()) study.write_lanes(o.lanes_out);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "vibrosweep_tradeoff: %s\n", e.what());
    return 1;
  }
  return 0;
}
