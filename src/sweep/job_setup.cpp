#include "sweep/job_setup.hpp"

#include "kernels/cuda_backend.hpp"
#include "model/modes.hpp"
#include "model/param_input.hpp"

#include <cstdio>

namespace vs {

namespace {

/// Lane-level parameter that --chain varies, and its values.
struct Chain {
  std::string key;
  std::vector<double> values;
};

Chain parse_chain(const std::string& text) {
  Chain c;
  if (text.empty()) return c;
  const auto eq = text.find('=');
  if (eq == std::string::npos) throw UsageError("--chain = '" + text + "': expected KEY=v1,v2,...");
  c.key = text.substr(0, eq);
  static const char* keys[] = {"damping.xi0", "damping.xi1", "contact.c", "excitation.accel", "excitation.disp"};
  bool known = false;
  for (const char* k : keys) known |= c.key == k;
  if (!known)
    throw UsageError("--chain key '" + c.key +
                     "': must be one of damping.xi0, damping.xi1, contact.c, excitation.accel, excitation.disp");
  try {
    c.values = parse_number_list(text.substr(eq + 1), "--chain " + c.key);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  return c;
}

/// The parameter set of chain value v (validated like any other input).
Params chain_params(Params p, const Chain& c, double v) {
  if (c.key == "damping.xi0") p.damping.xi0 = v;
  if (c.key == "damping.xi1") p.damping.xi1 = v;
  if (c.key == "contact.c") p.contact.c = v;
  if (c.key == "excitation.accel") p.excitation = {AmplitudeKind::Acceleration, v};
  if (c.key == "excitation.disp") p.excitation = {AmplitudeKind::Displacement, v};
  validate(p);
  return p;
}

std::vector<double> frequencies(const SweepInput& o) {
  if (o.omega.empty() == o.omega_list.empty())
    throw UsageError("give exactly one of --omega MIN:MAX:COUNT and --omega-list");
  std::vector<double> w;
  try {
    w = o.omega.empty() ? parse_number_list(o.omega_list, "--omega-list") : parse_omega_grid(o.omega);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  if (w.empty()) throw UsageError("the frequency grid is empty");
  for (double x : w) check_omega(x, o.omega.empty() ? "--omega-list" : "--omega");
  return w;
}

/// --lanes FIRST:LAST as a column range of a grid of n frequencies.
ColumnRange parse_slice(const std::string& text, int64_t n) {
  if (text.empty()) return {0, n};
  const auto colon = text.find(':');
  long long a = -1, b = -1;
  int used = 0;
  if (colon == std::string::npos || std::sscanf(text.c_str(), "%lld:%lld%n", &a, &b, &used) != 2 ||
      used != static_cast<int>(text.size()))
    throw UsageError("--lanes = '" + text + "': expected FIRST:LAST (0-based frequencies, LAST excluded)");
  if (!(a >= 0 && a < b && b <= n))
    throw UsageError("--lanes = '" + text + "': must satisfy 0 <= FIRST < LAST <= " + std::to_string(n) +
                     " (the grid's frequencies)");
  return {a, b};
}

/// The y axis of a map: the parameter, its grid, and whether changing it changes the modes.
struct Axis {
  std::string key;
  std::vector<double> values;
  bool structural = false;
};

const char* const kMapKeys[] = {"contact.k", "contact.kstar",    "damping.xi1",     "contact.a",
                                "beam1.h",   "excitation.accel", "excitation.disp", "contact.c"};

// Largest --y COUNT: each row is at least one part file, and for a structural key a modal solve.
constexpr double kMaxMapRows = 1e5;

Axis parse_axis(const std::string& text, const char* option, const char* expect_key, double max_count) {
  const auto colon = text.find(':');
  if (colon == std::string::npos)
    throw UsageError(std::string(option) + " = '" + text + "': expected KEY:MIN:MAX:COUNT");
  Axis a;
  a.key = text.substr(0, colon);
  if (expect_key && a.key != expect_key)
    throw UsageError(std::string(option) + ": the x axis must be " + expect_key + ", got '" + a.key + "'");
  if (!expect_key) {
    bool known = false;
    for (const char* k : kMapKeys) known |= a.key == k;
    if (!known)
      throw UsageError(std::string(option) + " key '" + a.key +
                       "': must be one of contact.k, contact.kstar, damping.xi1, contact.a, beam1.h, "
                       "excitation.accel, excitation.disp, contact.c");
  }
  try {
    a.values = parse_omega_grid(text.substr(colon + 1), option, max_count);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  a.structural = a.key == "contact.k" || a.key == "contact.kstar" || a.key == "contact.a" || a.key == "beam1.h";
  return a;
}

Params with_value(Params p, const std::string& key, double v, double k_b) {
  if (key == "contact.k") p.contact.k = v;
  if (key == "contact.kstar") p.contact.k = v * k_b;
  if (key == "damping.xi1") p.damping.xi1 = v;
  if (key == "contact.a") p.contact.a = v;
  if (key == "beam1.h") p.beam1.h = v;
  if (key == "excitation.accel") p.excitation = {AmplitudeKind::Acceleration, v};
  if (key == "excitation.disp") p.excitation = {AmplitudeKind::Displacement, v};
  if (key == "contact.c") p.contact.c = v;
  validate(p);
  return p;
}

} // namespace

bool prepare_sweep(const ParamInput& params, const RunInput& run, SweepInput o, bool quiet,
                   const std::atomic<bool>& stop, const std::function<void()>& check_outputs, SweepJob& job,
                   SweepRunInfo& info) {
  Params p = params.load();
  SweepSpec spec = run.spec(true);
  job.auto_precision = run.precision == "auto";
  spec.omega_star = frequencies(o);
  spec.backend = parse_backend(o.backend);
  if (spec.backend == Backend::Cuda && o.analyze)
    throw UsageError("--backend cuda: --analyze needs tangent vectors and stroboscopic states, which the "
                     "GPU path does not compute; use --backend cpu");
  if (spec.backend == Backend::Cuda && job.auto_precision)
    throw UsageError("--backend cuda: --precision auto chooses per CPU SIMD block; give double or float");
  if (o.analysis.pmax < 1 || o.analysis.pmax > 1024)
    throw UsageError("--pmax = " + std::to_string(o.analysis.pmax) + ": must be in [1, 1024]");
  if (!(o.analysis.period_tol > 0 && o.analysis.period_tol < 1)) throw UsageError("--period-tol must be in (0, 1)");
  if (o.analyze) spec.kernel = analysis_kernel(spec.kernel, o.analysis);
  o.precision_auto.analysis = o.analysis; // the label rule of --precision auto uses --pmax etc.
  if (check_outputs) check_outputs();
  check_modal_overrides(params, run.modal_file);
  if (o.starts < 1 || o.starts > 4096)
    throw UsageError("--starts = " + std::to_string(o.starts) + ": must be in [1, 4096]");
  if (!(o.spread > 0 && o.spread <= 100)) throw UsageError("--spread must be in (0, 100]");
  if (o.seed < 0) throw UsageError("--seed = " + std::to_string(o.seed) + ": must be in [0, 9223372036854775807]");
  if (!o.continuation.empty() && o.continuation != "up" && o.continuation != "down")
    throw UsageError("--continuation = " + o.continuation + ": must be up or down");
  if (job.auto_precision && !o.continuation.empty())
    throw UsageError("--precision auto: not with --continuation (each step starts from the previous one)");
  const Chain chain = parse_chain(o.chain);
  const std::vector<double> chain_values = chain.values.empty() ? std::vector<double>{0} : chain.values;
  if (const double lanes = static_cast<double>(spec.omega_star.size()) * o.starts * chain_values.size();
      lanes > kMaxRunLanes)
    throw UsageError("frequencies x --starts x --chain values = " + std::to_string(spec.omega_star.size()) + " x " +
                     std::to_string(o.starts) + " x " + std::to_string(chain_values.size()) + " = " +
                     count_text(lanes) + " lanes: must be at most " + count_text(kMaxRunLanes));
  job.slice = parse_slice(o.lanes, static_cast<int64_t>(spec.omega_star.size()));
  if (job.auto_precision && !o.lanes.empty() &&
      (job.slice.first % 64 != 0 ||
       (job.slice.last % 64 != 0 && job.slice.last != static_cast<int64_t>(spec.omega_star.size()))))
    throw UsageError("--lanes = " + o.lanes +
                     " with --precision auto: FIRST and LAST must be multiples of 64 (LAST may be "
                     "the grid's end), so that its blocks of lanes decide as in one run");
  if (!o.continuation.empty() && !o.lanes.empty())
    throw UsageError("--lanes: not with --continuation (each frequency starts from the previous one's end)");
  ModalSource src;
  ModeSelection modes_auto;
  if (!params.auto_modes())
    src = run.modal(p, params.modes.empty() ? 0 : p.modes);
  else if (!choose_modes(run, p, spec.omega_star, spec, o.modes_auto, quiet, stop, src, modes_auto))
    return false; // interrupted in the pilot: nothing to keep
  for (double v : chain_values) job.chain_params.push_back(chain.key.empty() ? p : chain_params(p, chain, v));
  job.model = std::move(src.model);
  job.grid = std::move(spec.omega_star);
  spec.omega_star.clear();
  job.spec = spec;
  job.starts = o.starts;
  job.seed = static_cast<uint64_t>(o.seed);
  job.spread = o.spread;
  job.analyze = o.analyze;
  job.analysis = o.analysis;
  job.continuation = o.continuation;
  job.precision_cfg = o.precision_auto;
  if (o.part_lanes < 0 || o.part_lanes > (int64_t{1} << 24))
    throw UsageError("--part-lanes = " + std::to_string(o.part_lanes) + ": must be in [1, 16777216] (0: automatic)");
  job.part_lanes = o.part_lanes;
  info.params_toml = to_toml(p);
  info.modal_source = src.source;
  if (spec.backend == Backend::Cuda) info.device = cuda_device_name();
  info.chain_key = chain.key;
  info.chain_values = chain.values;
  if (params.auto_modes()) info.modes_auto = modes_auto;
  info.identity = job_identity(job, info);
  return true;
}

TraceJob prepare_trace(const ParamInput& params, RunInput run, double omega_star, int samples,
                       const std::function<void()>& check_outputs) {
  TraceJob t;
  t.params = params.load();
  run.steps = samples;
  if (samples < 4 || samples > 100000)
    throw UsageError("--samples-per-period = " + std::to_string(samples) + ": must be in [4, 100000]");
  t.kernel = run.spec().kernel;
  check_omega(omega_star, "--omega");
  if (check_outputs) check_outputs();
  check_modal_overrides(params, run.modal_file);
  t.src = run.modal(t.params, params.modes.empty() ? 0 : t.params.modes);
  t.lane = lanes_for(t.params, t.src.model.omega1, {omega_star}).front();
  return t;
}

SweepJob MapJob::row_job(size_t r, ModalModel model) const {
  SweepJob job;
  job.model = std::move(model);
  job.chain_params = {rows[r]};
  job.grid = info.x;
  job.spec = spec;
  job.analyze = true;
  job.analysis = analysis;
  job.slice = {0, static_cast<int64_t>(info.x.size())};
  return job;
}

SweepJob MapJob::row(size_t r) const {
  return row_job(r, structural ? solve_modes(rows[r]).modal() : src.model);
}

MapJob prepare_map(const ParamInput& params, const RunInput& run, const std::string& x_text, const std::string& y_text,
                   int pmax, const std::function<void()>& check_outputs) {
  MapJob m;
  const Params p = params.load();
  m.spec = run.spec();
  const Axis x = parse_axis(x_text, "--x", "omega", kMaxRunLanes);
  const Axis y = parse_axis(y_text, "--y", nullptr, kMaxMapRows);
  if (static_cast<double>(x.values.size()) * static_cast<double>(y.values.size()) > kMaxRunLanes)
    throw UsageError("--x NX x --y NY = " + std::to_string(x.values.size()) + " x " + std::to_string(y.values.size()) +
                     " cells: must be at most " + count_text(kMaxRunLanes));
  for (double w : x.values) check_omega(w, "--x");
  m.analysis.pmax = pmax;
  if (pmax < 1 || pmax > 1024) throw UsageError("--pmax = " + std::to_string(pmax) + ": must be in [1, 1024]");
  if (!run.modal_file.empty() && y.structural)
    throw UsageError("--modal cannot be combined with a structural --y (" + y.key + ")");
  const double k_b = static_centroid_stiffness(p);
  for (double v : y.values) m.rows.push_back(with_value(p, y.key, v, k_b)); // all rows valid before work
  if (check_outputs) check_outputs();
  m.spec.kernel = analysis_kernel(m.spec.kernel, m.analysis);
  check_modal_overrides(params, run.modal_file);
  m.src = run.modal(p, params.modes.empty() ? 0 : p.modes);
  m.structural = y.structural;
  MapRunInfo& info = m.info;
  info.x = x.values, info.y = y.values, info.y_key = y.key, info.params_toml = to_toml(p);
  info.transient = m.spec.kernel.transient, info.record = m.spec.kernel.record, info.pmax = pmax;
  SweepRunInfo base;
  base.modal_source = m.src.source;
  char axis[96];
  std::snprintf(axis, sizeof axis, "map.y = %s %zu %a %a\n", y.key.c_str(), y.values.size(), y.values.front(),
                y.values.back());
  info.identity = job_identity(m.row_job(0, m.src.model), base) + axis;
  for (double v : y.values) info.identity += std::to_string(v) + " ";
  return m;
}

} // namespace vs
