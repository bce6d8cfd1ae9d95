// The extension module vibrosweep._vibrosweep: parameters, modes, sweeps, traces and maps through the job API the CLI
// uses (sweep/job_setup.hpp, sweep/sweep_job.hpp), results as numpy views, files through the CLI's writers.
#include "cli/provenance.hpp"
#include "io/h5file.hpp"
#include "io/map_h5.hpp"
#include "io/modal_h5.hpp"
#include "io/sweep_h5.hpp"
#include "io/sweep_parts.hpp"
#include "io/trace_h5.hpp"
#include "model/excited_modes.hpp"
#include "model/modes.hpp"
#include "model/param_input.hpp"
#include "sweep/job_setup.hpp"

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <omp.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>

namespace py = pybind11;

namespace vs::python {

namespace {

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

// A number argument as the text the CLI would be given (exact: %.17g reads back the same double).
std::string number_text(py::handle v, const std::string& what) {
  if (py::isinstance<py::bool_>(v) ||
      !(py::isinstance<py::int_>(v) || py::isinstance<py::float_>(v) || py::hasattr(v, "__float__")))
    throw py::type_error(what + ": expected a number, got " + std::string(py::str(py::type::of(v).attr("__name__"))));
  if (py::isinstance<py::int_>(v)) return std::string(py::str(v));
  return num(v.cast<double>());
}

// A 1-d float64 C-contiguous array, or a sequence of numbers, as doubles; TypeError/ValueError otherwise.
std::vector<double> double_vector(py::handle v, const std::string& what) {
  if (py::isinstance<py::array>(v)) {
    const auto a = py::reinterpret_borrow<py::array>(v);
    if (!a.dtype().is(py::dtype::of<double>()))
      throw py::type_error(what + ": array of dtype " + std::string(py::str(a.dtype())) +
                           "; give float64 (np.asarray(x, dtype=float))");
    if (a.ndim() != 1) throw py::value_error(what + ": expected a 1-d array, got " + std::to_string(a.ndim()) + "-d");
    if (!(a.flags() & py::array::c_style))
      throw py::value_error(what + ": the array is not contiguous; pass np.ascontiguousarray(...)");
    const auto* p = static_cast<const double*>(a.data());
    return {p, p + a.shape(0)};
  }
  if (py::isinstance<py::str>(v) || !py::isinstance<py::sequence>(v))
    throw py::type_error(what + ": expected a sequence or 1-d array of numbers");
  std::vector<double> out;
  for (py::handle x : py::reinterpret_borrow<py::sequence>(v)) {
    number_text(x, what); // TypeError for a non-number
    out.push_back(x.cast<double>());
  }
  return out;
}

std::string join(const std::vector<double>& v) {
  std::string s;
  for (double x : v) {
    if (!s.empty()) s += ',';
    s += num(x);
  }
  return s;
}

// (MIN, MAX, COUNT) as the CLI's MIN:MAX:COUNT.
std::string grid_text(const py::tuple& t, const std::string& what) {
  if (t.size() != 3) throw py::value_error(what + ": expected (min, max, count)");
  if (!py::isinstance<py::int_>(t[2]) || py::isinstance<py::bool_>(t[2]))
    throw py::type_error(what + ": the count of (min, max, count) must be an integer");
  return number_text(t[0], what) + ":" + number_text(t[1], what) + ":" + std::string(py::str(t[2]));
}

// A read-only numpy view of `count` values of type T starting at `data`, `stride` bytes apart, kept alive by `base`.
template <class T>
py::array view(const void* data, std::vector<py::ssize_t> shape, py::handle base, py::ssize_t stride = sizeof(T)) {
  std::vector<py::ssize_t> strides(shape.size());
  py::ssize_t s = stride;
  for (size_t i = shape.size(); i-- > 0;) strides[i] = s, s *= shape[i];
  static const T none{};
  py::array a(py::dtype::of<T>(), shape, strides, data ? data : &none, base);
  a.attr("setflags")(py::arg("write") = false);
  return a;
}

template <class T> py::array view(const std::vector<T>& v, std::vector<py::ssize_t> shape, py::handle base) {
  return view<T>(v.data(), std::move(shape), base);
}

// A member of every element of an array of structs, as a strided view.
template <class T, class S>
py::array member_view(const std::vector<S>& v, T S::*m, std::vector<py::ssize_t> shape, py::handle base) {
  if (v.empty()) return view<T>(nullptr, std::move(shape), base);
  const auto* first = reinterpret_cast<const char*>(&(v.front().*m));
  return view<T>(first, std::move(shape), base, sizeof(S));
}

// The CLI's /provenance attributes, with the Python command line (sys.argv) as command_line.
std::vector<std::pair<std::string, std::string>> python_provenance(double seconds) {
  std::vector<std::string> words = {"python3"};
  for (py::handle a : py::module_::import("sys").attr("argv")) words.push_back(py::str(a));
  std::vector<char*> argv;
  for (std::string& w : words) argv.push_back(w.data());
  cli::set_command_line(static_cast<int>(argv.size()), argv.data());
  return cli::provenance(seconds, false);
}

// Progress and interruption of a long call run without the GIL: a Python callback (every 0.1 s and at the end), and
// Python's signal handlers (KeyboardInterrupt) checked with the GIL taken briefly; either raising stops the run.
class Hook {
public:
  explicit Hook(py::object callback) : callback_(std::move(callback)) {}
  std::atomic<bool> stop{false};

  void operator()(int64_t done, int64_t total, double seconds) {
    py::gil_scoped_acquire gil;
    if (error_) return;
    if (PyErr_CheckSignals() != 0) {
      error_ = std::make_unique<py::error_already_set>();
      stop = true;
      return;
    }
    const auto now = std::chrono::steady_clock::now();
    if (callback_.is_none() || (done < total && now - last_ < std::chrono::milliseconds(100))) return;
    last_ = now;
    try {
      callback_(done, total, seconds);
    } catch (py::error_already_set& e) {
      error_ = std::make_unique<py::error_already_set>(std::move(e));
      stop = true;
    }
  }

  /// With the GIL held after the run: true if KeyboardInterrupt stopped it; rethrows any other exception raised.
  bool finish() {
    if (!error_) return false;
    if (error_->matches(PyExc_KeyboardInterrupt)) return true;
    throw *error_;
  }

private:
  py::object callback_;
  std::unique_ptr<py::error_already_set> error_;
  std::chrono::steady_clock::time_point last_{};
};

// Finished parts kept in memory (a job's store).
class MemoryStore : public PartStore {
public:
  std::vector<ColumnRange> finished() const override {
    std::vector<ColumnRange> c;
    for (const PartResult& p : parts) c.push_back(p.columns);
    return c;
  }
  void put(const PartResult& part) override { parts.push_back(part); }
  std::vector<LaneStart> carry(int64_t boundary, bool ascending) const override {
    for (const PartResult& p : parts)
      if ((ascending ? p.columns.last : p.columns.first) == boundary) return p.carry;
    throw std::logic_error("continuation: no finished part ends at column " + std::to_string(boundary));
  }
  std::vector<PartResult> parts;
};

// OpenMP's thread count when the module was loaded: threads = 0 means it again after a call that set another
// (run_sweep sets the process-wide count; the CLI runs one job per process).
const int g_default_threads = omp_get_max_threads();

// Runs a job as one part (results do not depend on the parts), the GIL released; the finished columns' part.
PartResult run_one_part(SweepJob& job, Hook& hook, const std::function<void(int64_t, int64_t, double)>& progress,
                        JobOutcome& outcome) {
  if (job.spec.threads == 0) omp_set_num_threads(g_default_threads);
  const int64_t lanes = job.slice.width() * job.rows();
  job.part_lanes = std::max<int64_t>(64, (lanes + 63) / 64 * 64);
  MemoryStore store;
  {
    py::gil_scoped_release release;
    outcome = run_job(job, store, hook.stop, progress);
  }
  if (store.parts.empty()) {
    PartResult none;
    none.columns = {job.slice.first, job.slice.first};
    none.lanes.offsets = {0};
    return none;
  }
  return std::move(store.parts.front());
}

/// A validated parameter set: the preset, a TOML file and section.key overrides, in the CLI's order.
struct Parameters {
  ParamInput in;
  Params params;
  void reload() { params = in.load(); }
};

// The inputs of a Parameters object, with modes (None, a count or "auto") as --modes.
ParamInput param_input(py::handle params, py::handle modes) {
  if (!py::isinstance<Parameters>(params)) throw py::type_error("params: expected vibrosweep.Parameters");
  ParamInput in = params.cast<const Parameters&>().in;
  if (!modes.is_none())
    in.modes = py::isinstance<py::str>(modes) ? modes.cast<std::string>() : number_text(modes, "modes");
  return in;
}

// The modes keyword (None, a count or "auto").
py::object modes_of(const py::dict& kw) {
  return kw.contains("modes") ? py::object(kw["modes"]) : py::object(py::none());
}

// Keyword option k of kw into v when given (not None); TypeError naming it for a value of the wrong type.
template <class T> void option(const py::dict& kw, const char* k, T& v) {
  if (!kw.contains(k) || kw[k].is_none()) return;
  try {
    v = kw[k].cast<T>();
  } catch (const py::cast_error&) {
    throw py::type_error(std::string(k) + ": expected " +
                         (std::is_same_v<T, std::string> ? "a string"
                          : std::is_same_v<T, bool>      ? "a bool"
                          : std::is_integral_v<T>        ? "an integer"
                                                         : "a number") +
                         ", got " + std::string(py::str(py::type::of(kw[k]).attr("__name__"))));
  }
}

template <class T> py::array_t<T> copy_array(const std::vector<T>& v) {
  return py::array_t<T>(static_cast<py::ssize_t>(v.size()), v.data());
}

/// A sweep's job and its finished columns.
struct Sweep {
  SweepJob job;
  SweepRunInfo info;
  PartResult part;
  JobOutcome outcome;
  bool interrupted = false;
  int64_t width() const { return part.columns.width(); }
};

/// One frequency's time history.
struct TraceRun {
  TraceJob job;
  Trace trace;
  double seconds = 0;
};

/// A map's rows (one analyzed sweep each) and its cells.
struct MapRun {
  MapJob map;
  std::vector<PartResult> parts; ///< per row run: its finished columns
  MapCells cells;                ///< [ny][nx], cells not run: class failed, zeros
  double seconds = 0;
  bool interrupted = false;
};

/// The modes of both states of a parameter set.
struct Modes {
  Params params;
  ModeSet set;
  int grid = 401;
};

} // namespace

} // namespace vs::python

PYBIND11_MODULE(_vibrosweep, m) {
  using namespace vs;
  using namespace vs::python;
  m.doc() = "vibrosweep's C++ core: the job API of the command-line program (see the package vibrosweep)";
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const ParamError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const UsageError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const IoError& e) {
      PyErr_SetString(PyExc_OSError, e.what());
    }
  });

  py::class_<Parameters, std::shared_ptr<Parameters>>(m, "Parameters")
      .def(py::init([](const std::string& preset, const std::string& config) {
             auto p = std::make_shared<Parameters>();
             p->in.preset = preset;
             p->in.config = config;
             p->reload();
             return p;
           }),
           py::arg("preset") = "", py::arg("config") = "")
      .def(
          "set",
          [](Parameters& p, const std::string& key, py::handle value) {
            Parameters next = p;
            next.in.sets.push_back(key + "=" + number_text(value, key));
            next.reload();
            p = std::move(next);
          },
          py::arg("key"), py::arg("value"))
      .def("to_toml", [](const Parameters& p) { return to_toml(p.params); })
      .def("_copy", [](const Parameters& p) { return std::make_shared<Parameters>(p); })
      .def_property_readonly("preset", [](const Parameters& p) { return p.in.preset; })
      .def_property_readonly("config", [](const Parameters& p) { return p.in.config; })
      .def_property_readonly("sets", [](const Parameters& p) { return p.in.sets; });

  m.def("preset_names", &preset_names);

  py::class_<Modes, std::shared_ptr<Modes>>(m, "Modes")
      .def_property_readonly("omega1", [](const Modes& s) { return s.set.omega1; })
      .def_property_readonly("k_b", [](const Modes& s) { return s.set.k_b; })
      .def_property_readonly("L", [](const Modes& s) { return s.params.total_length(); })
      .def_property_readonly("count", [](const Modes& s) { return s.params.modes; })
      .def_property_readonly("grid", [](const Modes& s) { return s.grid; })
      .def("_state",
           [](const Modes& s, int st) {
             const StateModes& x = s.set.state[st];
             const ModalModel mm = s.set.modal();
             const ModeSubset keep = excited_modes(mm);
             std::vector<double> star;
             for (double w : x.omega) star.push_back(w / s.set.omega1);
             std::vector<int32_t> excited(x.omega.size(), 0), symmetry;
             for (int i : keep.keep[st]) excited[i] = 1;
             for (Symmetry y : x.symmetry) symmetry.push_back(static_cast<int32_t>(y));
             py::dict d;
             d["omega_rad_s"] = copy_array(x.omega);
             d["omega_star"] = copy_array(star);
             d["gamma"] = copy_array(x.gamma);
             d["psi"] = copy_array(x.psi);
             d["Y"] = copy_array(mm.state[st].Y);
             d["Theta"] = copy_array(mm.state[st].Theta);
             d["excited"] = copy_array(excited).attr("astype")("bool");
             d["orthonormality_error"] = s.set.orthonormality_error(st);
             return d;
           })
      .def("_T01",
           [](const Modes& s) {
             const Eigen::MatrixXd& t = s.set.T01;
             py::array_t<double> a({t.rows(), t.cols()});
             auto v = a.mutable_unchecked<2>();
             for (Eigen::Index p = 0; p < t.rows(); ++p)
               for (Eigen::Index q = 0; q < t.cols(); ++q) v(p, q) = t(p, q);
             return a;
           })
      .def("_shapes",
           [](const Modes& s) {
             SampledShapes sh = sample_shapes(s.set, s.grid);
             const auto n = static_cast<py::ssize_t>(s.params.modes), g = static_cast<py::ssize_t>(s.grid);
             py::array_t<double> a({py::ssize_t{2}, n, g});
             for (int st = 0; st < 2; ++st)
               std::copy(sh.shapes[st].begin(), sh.shapes[st].end(), a.mutable_data(st, 0, 0));
             return py::make_tuple(copy_array(sh.x), a);
           })
      .def(
          "to_hdf5",
          [](const Modes& s, const std::string& path) {
            check_writable(path);
            py::gil_scoped_release release;
            write_modal_h5(path, s.set, s.grid, to_toml(s.params));
          },
          py::arg("path"));

  m.def(
      "_modes",
      [](py::handle params, py::handle modes, int grid) {
        if (grid < 2 || grid > 1000000)
          throw py::value_error("grid = " + std::to_string(grid) + ": must be in [2, 1000000]");
        auto out = std::make_shared<Modes>();
        out->params = param_input(params, modes).load();
        out->grid = grid;
        py::gil_scoped_release release;
        out->set = solve_modes(out->params);
        return out;
      },
      py::arg("params"), py::arg("modes"), py::arg("grid"));

  py::class_<Sweep, std::shared_ptr<Sweep>>(m, "SweepResult")
      .def_property_readonly("complete", [](const Sweep& s) { return s.outcome.complete; })
      .def_property_readonly("interrupted", [](const Sweep& s) { return s.interrupted; })
      .def_property_readonly("lanes_done", [](const Sweep& s) { return s.width() * s.job.rows(); })
      .def_property_readonly("seconds", [](const Sweep& s) { return s.outcome.seconds; })
      .def_property_readonly("columns",
                             [](const Sweep& s) { return py::make_tuple(s.part.columns.first, s.part.columns.last); })
      .def_property_readonly("grid",
                             [](py::object self) {
                               const Sweep& s = self.cast<const Sweep&>();
                               return view(s.job.grid, {s.job.columns()}, self);
                             })
      .def_property_readonly("chains", [](const Sweep& s) { return s.job.chain_params.size(); })
      .def_property_readonly("starts", [](const Sweep& s) { return s.job.starts; })
      .def_property_readonly("analyzed", [](const Sweep& s) { return s.job.analyze; })
      .def_property_readonly("modes", [](const Sweep& s) { return s.job.model.modes; })
      .def_property_readonly("omega1", [](const Sweep& s) { return s.job.model.omega1; })
      .def_property_readonly("chain_key", [](const Sweep& s) { return s.info.chain_key; })
      .def_property_readonly("chain_values", [](const Sweep& s) { return s.info.chain_values; })
      .def_property_readonly("params_toml", [](const Sweep& s) { return s.info.params_toml; })
      .def_property_readonly("modes_auto",
                             [](const Sweep& s) -> py::object {
                               if (!s.info.modes_auto) return py::none();
                               const ModeSelection& m = *s.info.modes_auto;
                               py::dict d;
                               d["chosen"] = m.chosen, d["reference"] = m.reference, d["converged"] = m.converged;
                               d["candidates"] = m.candidates, d["error"] = m.error;
                               return d;
                             })
      .def("_lanes",
           [](py::object self) {
             const Sweep& s = self.cast<const Sweep&>();
             const LaneResults& r = s.part.lanes;
             const py::ssize_t R = s.job.rows(), W = s.width();
             py::dict d;
             d["lane_status"] = view(r.status, {R, W}, self);
             d["switches"] = view(r.switches, {R, W}, self);
             d["offsets"] = view(r.offsets, {R * W + 1}, self);
             const auto n = static_cast<py::ssize_t>(r.impacts.size());
             d["time_star"] = member_view(r.impacts, &ImpactRecord::time_star, {n}, self);
             d["impulse_star"] = member_view(r.impacts, &ImpactRecord::impulse_star, {n}, self);
             d["duration_star"] = member_view(r.impacts, &ImpactRecord::duration_star, {n}, self);
             if (s.job.analyze) {
               const auto& a = s.part.analysis;
               d["period"] = member_view(a, &LaneAnalysis::period, {R, W}, self);
               d["impacts_per_cycle"] = member_view(a, &LaneAnalysis::impacts_per_cycle, {R, W}, self);
               d["label_code"] = member_view(a, &LaneAnalysis::label_code, {R, W}, self);
               d["lyapunov_max"] = member_view(a, &LaneAnalysis::lyapunov, {R, W}, self);
               d["lyapunov_err"] = member_view(a, &LaneAnalysis::lyapunov_err, {R, W}, self);
               d["lyapunov_benettin"] = member_view(a, &LaneAnalysis::lyapunov_benettin, {R, W}, self);
               d["floquet_max"] = member_view(a, &LaneAnalysis::floquet_max, {R, W}, self);
               d["floquet_arg"] = member_view(a, &LaneAnalysis::floquet_arg, {R, W}, self);
               d["bifurcation_flag"] = member_view(a, &LaneAnalysis::bifurcation, {R, W}, self);
               d["graze_approach"] = member_view(a, &LaneAnalysis::graze_approach, {R, W}, self);
               d["grazing_flag"] = member_view(a, &LaneAnalysis::grazing, {R, W}, self);
               std::vector<std::string> labels;
               for (const LaneAnalysis& x : a) labels.push_back(x.label);
               d["label"] = labels;
               if (s.job.starts > 1) {
                 const auto C = static_cast<py::ssize_t>(s.job.chain_params.size());
                 d["attractor"] = view(s.part.multistart.attractor, {R, W}, self);
                 d["basin_fraction"] = view(s.part.multistart.basin_fraction, {R, W}, self);
                 d["attractor_count"] = view(s.part.multistart.attractor_count, {C, W}, self);
               }
             }
             if (s.job.auto_precision) d["precision_used"] = view(s.part.precision.lane_float, {R, W}, self);
             return d;
           })
      .def(
          "to_hdf5",
          [](const Sweep& s, const std::string& out, int compress) {
            if (compress < 0 || compress > 9)
              throw UsageError("--compress = " + std::to_string(compress) + ": must be in [0, 9]");
            check_writable(out);
            MergeOptions mo;
            mo.columns = s.job.slice;
            mo.allow_gaps = true;
            mo.compress = compress;
            mo.provenance = python_provenance(s.outcome.seconds);
            py::gil_scoped_release release;
            SweepPartsDir parts(out, s.job, s.info, false);
            try {
              if (s.width() > 0) parts.put(s.part);
              parts.merge_into(out, mo);
            } catch (...) {
              parts.remove();
              throw;
            }
            parts.remove();
          },
          py::arg("path"), py::arg("compress") = 1);

  m.def(
      "_sweep",
      [](py::handle params, py::handle omega, py::dict kw, py::object progress) {
        RunInput run;
        SweepInput in;
        option(kw, "transient", run.transient), option(kw, "record", run.record),
            option(kw, "steps_per_period", run.steps);
        option(kw, "threads", run.threads), option(kw, "precision", run.precision), option(kw, "target", run.target);
        option(kw, "modal", run.modal_file), option(kw, "all_modes", run.all_modes);
        option(kw, "analyze", in.analyze), option(kw, "pmax", in.analysis.pmax),
            option(kw, "period_tol", in.analysis.period_tol);
        option(kw, "starts", in.starts), option(kw, "seed", in.seed), option(kw, "spread", in.spread);
        option(kw, "continuation", in.continuation), option(kw, "backend", in.backend), option(kw, "lanes", in.lanes);
        option(kw, "modes_tol", in.modes_auto.tol), option(kw, "modes_max", in.modes_auto.max_modes);
        option(kw, "modes_pilot", in.modes_auto.pilot), option(kw, "accuracy", in.precision_auto.accuracy);
        if (py::isinstance<py::str>(omega))
          in.omega = omega.cast<std::string>();
        else if (py::isinstance<py::tuple>(omega))
          in.omega = grid_text(py::reinterpret_borrow<py::tuple>(omega), "omega");
        else {
          const std::vector<double> w = double_vector(omega, "omega");
          if (w.empty()) throw UsageError("the frequency grid is empty");
          in.omega_list = join(w);
        }
        if (kw.contains("chain") && !kw["chain"].is_none()) {
          py::handle c = kw["chain"];
          if (py::isinstance<py::str>(c))
            in.chain = c.cast<std::string>();
          else {
            const auto t = py::reinterpret_borrow<py::tuple>(c);
            if (!py::isinstance<py::tuple>(c) || t.size() != 2 || !py::isinstance<py::str>(t[0]))
              throw py::type_error("chain: expected (key, values) or 'KEY=v1,v2,...'");
            in.chain = t[0].cast<std::string>() + "=" + join(double_vector(t[1], "chain"));
          }
        }
        const ParamInput pin = [&] {
          ParamInput p = param_input(params, modes_of(kw));
          p.allow_auto_modes = true;
          return p;
        }();
        auto s = std::make_shared<Sweep>();
        Hook hook(progress);
        bool prepared = false;
        {
          py::gil_scoped_release release;
          prepared = prepare_sweep(pin, run, in, true, hook.stop, nullptr, s->job, s->info);
        }
        if (!prepared) throw std::logic_error("modes auto: the pilot stopped before the sweep began");
        s->part = run_one_part(s->job, hook, std::ref(hook), s->outcome);
        s->interrupted = hook.finish();
        return s;
      },
      py::arg("params"), py::arg("omega"), py::arg("kw"), py::arg("progress"));

  py::class_<TraceRun, std::shared_ptr<TraceRun>>(m, "TraceResult")
      .def_property_readonly("omega_star", [](const TraceRun& t) { return t.job.lane.omega_star; })
      .def_property_readonly("modes", [](const TraceRun& t) { return t.job.src.model.modes; })
      .def_property_readonly("seconds", [](const TraceRun& t) { return t.seconds; })
      .def("_arrays",
           [](py::object self) {
             const TraceRun& t = self.cast<const TraceRun&>();
             const Trace& tr = t.trace;
             const auto n = static_cast<py::ssize_t>(tr.time_star.size());
             const py::ssize_t N = t.job.src.model.modes;
             py::dict d;
             d["time_star"] = view(tr.time_star, {n}, self);
             d["y_star"] = view(tr.y_star, {n}, self);
             d["theta"] = view(tr.theta, {n}, self);
             d["gap_star"] = view(tr.gap_star, {n}, self);
             d["base_star"] = view(tr.base_star, {n}, self);
             d["state"] = view(tr.state, {n}, self);
             d["eta"] = view(tr.eta, {n, N}, self);
             d["eta_dot"] = view(tr.eta_dot, {n, N}, self);
             const auto k = static_cast<py::ssize_t>(tr.switch_time_star.size());
             d["switch_time_star"] = view(tr.switch_time_star, {k}, self);
             d["switch_to"] = view(tr.switch_to, {k}, self);
             const auto& imp = tr.impacts.impacts;
             const auto m = static_cast<py::ssize_t>(imp.size());
             d["impact_time_star"] = member_view(imp, &ImpactRecord::time_star, {m}, self);
             d["impact_impulse_star"] = member_view(imp, &ImpactRecord::impulse_star, {m}, self);
             d["impact_duration_star"] = member_view(imp, &ImpactRecord::duration_star, {m}, self);
             return d;
           })
      .def(
          "to_hdf5",
          [](const TraceRun& t, const std::string& path) {
            check_writable(path);
            const auto prov = python_provenance(t.seconds);
            py::gil_scoped_release release;
            write_trace_h5(path, t.job.src.model, t.job.lane, t.job.kernel, t.trace, to_toml(t.job.params), prov);
          },
          py::arg("path"));

  m.def(
      "_trace",
      [](py::handle params, py::handle omega, py::dict kw) {
        RunInput run;
        int samples = 64;
        option(kw, "transient", run.transient), option(kw, "record", run.record),
            option(kw, "precision", run.precision);
        option(kw, "target", run.target), option(kw, "modal", run.modal_file),
            option(kw, "samples_per_period", samples);
        if (!py::isinstance<py::float_>(omega) && !py::isinstance<py::int_>(omega))
          throw py::type_error("omega: expected a number (one excitation frequency omega*)");
        auto t = std::make_shared<TraceRun>();
        t->job = prepare_trace(param_input(params, modes_of(kw)), run, omega.cast<double>(), samples, nullptr);
        py::gil_scoped_release release;
        const auto t0 = std::chrono::steady_clock::now();
        t->trace = run_trace(t->job.src.model, t->job.lane, t->job.kernel);
        t->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        return t;
      },
      py::arg("params"), py::arg("omega"), py::arg("kw"));

  py::class_<MapRun, std::shared_ptr<MapRun>>(m, "MapResult")
      .def_property_readonly("x", [](const MapRun& r) { return r.map.info.x; })
      .def_property_readonly("y", [](const MapRun& r) { return r.map.info.y; })
      .def_property_readonly("y_key", [](const MapRun& r) { return r.map.info.y_key; })
      .def_property_readonly("seconds", [](const MapRun& r) { return r.seconds; })
      .def_property_readonly("interrupted", [](const MapRun& r) { return r.interrupted; })
      .def_property_readonly("complete",
                             [](const MapRun& r) {
                               int64_t done = 0;
                               for (const PartResult& p : r.parts) done += p.columns.width();
                               return done == static_cast<int64_t>(r.map.info.x.size() * r.map.info.y.size());
                             })
      .def("_cells",
           [](py::object self) {
             const MapRun& r = self.cast<const MapRun&>();
             const auto ny = static_cast<py::ssize_t>(r.map.info.y.size()),
                        nx = static_cast<py::ssize_t>(r.map.info.x.size());
             const MapCells& c = r.cells;
             py::dict d;
             d["period"] = view(c.period, {ny, nx}, self);
             d["impacts_per_cycle"] = view(c.impacts_per_cycle, {ny, nx}, self);
             d["label_code"] = view(c.label_code, {ny, nx}, self);
             d["lyapunov_max"] = view(c.lyapunov_max, {ny, nx}, self);
             d["floquet_max"] = view(c.floquet_max, {ny, nx}, self);
             d["impulse_max"] = view(c.impulse_max, {ny, nx}, self);
             return d;
           })
      .def(
          "to_hdf5",
          [](const MapRun& r, const std::string& out) {
            check_writable(out);
            const auto prov = python_provenance(r.seconds);
            py::gil_scoped_release release;
            MapPartsDir parts(out, r.map.info, false);
            try {
              for (size_t row = 0; row < r.parts.size(); ++row)
                if (r.parts[row].columns.width() > 0) parts.row(static_cast<int>(row)).put(r.parts[row]);
              parts.merge_into(out, prov);
            } catch (...) {
              parts.remove();
              throw;
            }
            parts.remove();
          },
          py::arg("path"));

  m.def(
      "_map",
      [](py::handle params, py::tuple x, py::tuple y, py::dict kw, py::object progress) {
        RunInput run;
        int pmax = 64;
        option(kw, "transient", run.transient), option(kw, "record", run.record),
            option(kw, "steps_per_period", run.steps);
        option(kw, "threads", run.threads), option(kw, "precision", run.precision), option(kw, "target", run.target);
        option(kw, "modal", run.modal_file), option(kw, "all_modes", run.all_modes), option(kw, "pmax", pmax);
        if (y.size() != 4 || !py::isinstance<py::str>(y[0]))
          throw py::type_error("y: expected (key, min, max, count), e.g. ('contact.k', 1e6, 1e7, 20)");
        const std::string x_text = "omega:" + grid_text(x, "x");
        const std::string y_text = y[0].cast<std::string>() + ":" + grid_text(py::make_tuple(y[1], y[2], y[3]), "y");
        auto r = std::make_shared<MapRun>();
        r->map = prepare_map(param_input(params, modes_of(kw)), run, x_text, y_text, pmax, nullptr);
        const size_t nx = r->map.info.x.size(), ny = r->map.info.y.size();
        MapCells& c = r->cells;
        c.period.assign(nx * ny, 0), c.impacts_per_cycle.assign(nx * ny, 0), c.label_code.assign(nx * ny, kLabelFailed);
        c.lyapunov_max.assign(nx * ny, 0), c.floquet_max.assign(nx * ny, 0), c.impulse_max.assign(nx * ny, 0);
        Hook hook(progress);
        const auto t0 = std::chrono::steady_clock::now();
        for (size_t row = 0; row < ny && !hook.stop; ++row) {
          SweepJob job;
          {
            py::gil_scoped_release release;
            job = r->map.row(row);
          }
          const auto done_before = static_cast<int64_t>(row * nx);
          JobOutcome outcome;
          r->parts.push_back(run_one_part(
              job, hook,
              [&](int64_t d, int64_t, double) {
                const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
                hook(done_before + d, static_cast<int64_t>(nx * ny), s);
              },
              outcome));
          const PartResult& p = r->parts.back();
          const MapCells rc = map_cells(p);
          const size_t at = row * nx + static_cast<size_t>(p.columns.first);
          std::copy(rc.period.begin(), rc.period.end(), c.period.begin() + at);
          std::copy(rc.impacts_per_cycle.begin(), rc.impacts_per_cycle.end(), c.impacts_per_cycle.begin() + at);
          std::copy(rc.label_code.begin(), rc.label_code.end(), c.label_code.begin() + at);
          std::copy(rc.lyapunov_max.begin(), rc.lyapunov_max.end(), c.lyapunov_max.begin() + at);
          std::copy(rc.floquet_max.begin(), rc.floquet_max.end(), c.floquet_max.begin() + at);
          std::copy(rc.impulse_max.begin(), rc.impulse_max.end(), c.impulse_max.begin() + at);
        }
        r->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        r->interrupted = hook.finish();
        return r;
      },
      py::arg("params"), py::arg("x"), py::arg("y"), py::arg("kw"), py::arg("progress"));
}
