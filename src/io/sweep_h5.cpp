#include "io/sweep_h5.hpp"

#include "io/auto_h5.hpp"
#include "io/sweep_scales.hpp"
#include "model/param_input.hpp"

#include <algorithm>
#include <cinttypes>
#include <cstdio>
#include <cstring>
#include <functional>
#include <memory>
#include <numeric>

namespace vs {

namespace {

constexpr const char* kSweepSchema = "vibrosweep-sweep-1";
constexpr const char* kPartSchema = "vibrosweep-sweep-part-1";
constexpr const char* kJobSchema = "vibrosweep-sweep-job-1";

// The element type of a per-lane dataset.
enum class Kind { I32, I64, F64 };
// What a dataset's rows are: lanes (rows = chain values x starts) or groups (rows = chain values) of each column.
enum class Axis { Lane, Group };

// A per-lane (or per-group) dataset of the sweep file: stored row-major, one row per lane row, one value per column.
struct LaneField {
  const char* name;
  Kind kind;
  Axis axis;
  double fill; ///< value of lanes not run
};

constexpr LaneField kStatusFields[] = {{"/lane_status", Kind::I32, Axis::Lane, kLaneNotRun},
                                       {"/switches", Kind::I64, Axis::Lane, 0}};
constexpr LaneField kAnalysisFields[] = {{"/period", Kind::I32, Axis::Lane, 0},
                                         {"/impacts_per_cycle", Kind::I32, Axis::Lane, 0},
                                         {"/label_code", Kind::I32, Axis::Lane, kLabelFailed},
                                         {"/lyapunov_max", Kind::F64, Axis::Lane, 0},
                                         {"/lyapunov_err", Kind::F64, Axis::Lane, 0},
                                         {"/lyapunov_benettin", Kind::F64, Axis::Lane, 0},
                                         {"/floquet_max", Kind::F64, Axis::Lane, 0},
                                         {"/floquet_arg", Kind::F64, Axis::Lane, 0},
                                         {"/bifurcation_flag", Kind::I32, Axis::Lane, 0},
                                         {"/graze_approach", Kind::F64, Axis::Lane, 0},
                                         {"/grazing_flag", Kind::I32, Axis::Lane, 0}};
constexpr LaneField kStartsFields[] = {{"/starts/attractor", Kind::I32, Axis::Lane, 0},
                                       {"/starts/basin_fraction", Kind::F64, Axis::Lane, 0},
                                       {"/starts/attractor_count", Kind::I32, Axis::Group, 0}};
constexpr LaneField kPrecisionField = {"/precision_used", Kind::I32, Axis::Lane, 0};
constexpr const char* kImpactArrays[] = {"/impacts/time_star", "/impacts/impulse_star", "/impacts/duration_star"};

// Values copied per read while merging (bounds the merge's memory).
constexpr size_t kCopyPiece = size_t{1} << 20;

uint64_t fnv1a(const void* data, size_t bytes, uint64_t h = 1469598103934665603ULL) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (size_t i = 0; i < bytes; ++i) h = (h ^ p[i]) * 1099511628211ULL;
  return h;
}

std::string hex(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%a", v);
  return buf;
}

const char* precision_name(const SweepJob& job) {
  return job.auto_precision                        ? "auto"
         : job.spec.precision == Precision::Double ? "double"
         : job.spec.precision == Precision::Float  ? "float"
                                                   : "long double";
}

template <class T> void write_field(H5Writer& w, const char* name, const std::vector<T>& v) {
  w.write_vector(name, std::span<const T>(v));
}

} // namespace

std::string job_identity(const SweepJob& job, const SweepRunInfo& info) {
  std::string s = "identity = vibrosweep-sweep-identity-1\n";
  auto line = [&](const std::string& k, const std::string& v) { s += k + " = " + v + "\n"; };
  for (size_t c = 0; c < job.chain_params.size(); ++c) {
    std::string toml = "\n";
    toml += to_toml(job.chain_params[c]);
    line("params[" + std::to_string(c) + "]", toml);
  }
  line("grid.count", std::to_string(job.grid.size()));
  line("grid.hash", std::to_string(fnv1a(job.grid.data(), job.grid.size() * sizeof(double))));
  if (!job.grid.empty()) line("grid.first", hex(job.grid.front())), line("grid.last", hex(job.grid.back()));
  line("starts", std::to_string(job.starts));
  line("seed", std::to_string(job.seed));
  line("spread", hex(job.spread));
  const KernelConfig& k = job.spec.kernel;
  line("kernel", std::to_string(k.transient) + " " + std::to_string(k.record) + " " +
                     std::to_string(k.steps_per_period) + " " + std::to_string(k.max_impacts_per_period) + " " +
                     hex(k.safety) + " " + hex(k.graze_resolution) + " " + hex(k.root_tolerance) + " " +
                     std::to_string(k.tangents) + " " + std::to_string(k.strobe) + " " + std::to_string(k.group_steps) +
                     " " + std::to_string(k.batch_events) + " " + std::to_string(k.drop_unexcited));
  line("precision", precision_name(job));
  line("target", target_name(job.spec.target == Target::Best ? best_target() : job.spec.target));
  line("backend", job.spec.backend == Backend::Cuda ? "cuda" : "cpu");
  const AnalysisConfig& a = job.analysis;
  line("analyze", job.analyze ? std::to_string(a.pmax) + " " + hex(a.period_tol) + " " + hex(a.chaos_sigma) + " " +
                                    hex(a.chaos_floor) + " " + hex(a.bifurcation_tol) + " " + hex(a.graze_tol)
                              : "no");
  line("continuation", job.continuation);
  if (job.auto_precision) line("precision.auto", hex(job.precision_cfg.accuracy) + " " + hex(job.precision_cfg.margin));
  const ModalModel& m = job.model;
  uint64_t h = fnv1a(m.T01.data(), static_cast<size_t>(m.T01.size()) * sizeof(double));
  for (const StateModal& st : m.state) h = fnv1a(st.omega.data(), st.omega.size() * sizeof(double), h);
  line("model", std::to_string(m.modes) + " " + hex(m.omega1) + " " + hex(m.k) + " " + hex(m.k_b) + " " + hex(m.L) +
                    " " + std::to_string(h));
  line("modal_source", info.modal_source);
  line("chain", info.chain_key);
  for (double v : info.chain_values) s += hex(v) + " ";
  return s + "\n";
}

void write_sweep_info(const std::string& path, const SweepJob& job, const SweepRunInfo& info) {
  H5Writer w(path);
  const ModalModel& m = job.model;
  w.write_vector("/omega_star", std::span<const double>(job.grid));
  w.set_double_attr("/", "omega1_rad_s", m.omega1);
  w.set_double_attr("/", "k_b", m.k_b);
  w.set_double_attr("/", "L", m.L);
  w.set_double_attr("/", "contact_k", m.k);
  w.set_int_attr("/", "modes", m.modes);
  w.set_string_attr("/", "precision", precision_name(job));
  w.set_string_attr("/", "target", target_name(job.spec.target));
  w.set_string_attr("/", "backend", job.spec.backend == Backend::Cuda ? "cuda" : "cpu");
  if (!info.device.empty()) w.set_string_attr("/", "device", info.device);
  w.set_int_attr("/", "transient", job.spec.kernel.transient);
  w.set_int_attr("/", "record", job.spec.kernel.record);
  w.set_int_attr("/", "steps_per_period", job.spec.kernel.steps_per_period);
  w.set_double_attr("/", "graze_resolution", job.spec.kernel.graze_resolution);
  w.set_string_attr("/", "params_toml", info.params_toml);
  w.set_string_attr("/", "modal_source", info.modal_source);
  w.set_int_attr("/", "chains", static_cast<int64_t>(job.chain_params.size()));
  w.set_int_attr("/", "starts", job.starts);
  w.set_int_attr("/", "frequencies", job.columns());
  w.set_string_attr("/", "continuation", job.continuation);
  if (!info.chain_key.empty()) {
    w.set_string_attr("/", "chain_key", info.chain_key);
    w.write_vector("/lanes/chain_values", std::span<const double>(info.chain_values));
  }
  if (job.analyze) {
    w.set_int_attr("/", "analysis_pmax", job.analysis.pmax);
    w.set_double_attr("/", "analysis_period_tol", job.analysis.period_tol);
    w.set_double_attr("/", "analysis_chaos_sigma", job.analysis.chaos_sigma);
    w.set_double_attr("/", "analysis_chaos_floor", job.analysis.chaos_floor);
    w.set_double_attr("/", "analysis_graze_tol", job.analysis.graze_tol);
  }
  if (info.modes_auto) write_mode_selection(w, *info.modes_auto);
  w.set_int_attr("/", "seed", static_cast<int64_t>(job.seed));
  w.set_double_attr("/", "spread", job.spread);
  w.set_string_attr("/", "identity", info.identity);
  w.set_int_attr("/", "slice_first", job.slice.first); // slices of one run share the identity, and merge
  w.set_int_attr("/", "slice_last", job.slice.last);
  w.set_provenance(kJobSchema);
  w.commit();
}

void write_sweep_part(const std::string& path, const SweepJob& job, const PartResult& part,
                      const std::string& identity) {
  H5Writer w(path);
  const LaneResults& r = part.lanes;
  const auto& imp = r.impacts;
  const std::vector<double> omega(job.grid.begin() + part.columns.first, job.grid.begin() + part.columns.last);
  write_field(w, "/omega_star", omega);
  write_field(w, "/impacts/offsets", r.offsets);
  for (const char* name : kImpactArrays) w.create_vector<double>(name, imp.size());
  std::vector<double> t, I, d; // in pieces: no full copy of the part's impacts
  for (size_t from = 0; from < imp.size(); from += kCopyPiece) {
    const size_t n = std::min(kCopyPiece, imp.size() - from);
    t.resize(n), I.resize(n), d.resize(n);
    for (size_t i = 0; i < n; ++i)
      t[i] = imp[from + i].time_star, I[i] = imp[from + i].impulse_star, d[i] = imp[from + i].duration_star;
    w.write_slab<double>(kImpactArrays[0], from, std::span<const double>(t));
    w.write_slab<double>(kImpactArrays[1], from, std::span<const double>(I));
    w.write_slab<double>(kImpactArrays[2], from, std::span<const double>(d));
  }
  write_field(w, kStatusFields[0].name, r.status);
  write_field(w, kStatusFields[1].name, r.switches);
  if (job.analyze) {
    std::vector<int32_t> period, q, code, bif, grazing;
    std::vector<double> lyap, lerr, lben, fmax, farg, graze;
    for (const LaneAnalysis& x : part.analysis) {
      period.push_back(x.period), q.push_back(x.impacts_per_cycle), code.push_back(x.label_code);
      lyap.push_back(x.lyapunov), lerr.push_back(x.lyapunov_err), lben.push_back(x.lyapunov_benettin);
      fmax.push_back(x.floquet_max), farg.push_back(x.floquet_arg), bif.push_back(x.bifurcation);
      graze.push_back(x.graze_approach), grazing.push_back(x.grazing);
    }
    const LaneField* f = kAnalysisFields;
    write_field(w, f[0].name, period), write_field(w, f[1].name, q), write_field(w, f[2].name, code);
    write_field(w, f[3].name, lyap), write_field(w, f[4].name, lerr), write_field(w, f[5].name, lben);
    write_field(w, f[6].name, fmax), write_field(w, f[7].name, farg), write_field(w, f[8].name, bif);
    write_field(w, f[9].name, graze), write_field(w, f[10].name, grazing);
    if (job.starts > 1) {
      write_field(w, kStartsFields[0].name, part.multistart.attractor);
      write_field(w, kStartsFields[1].name, part.multistart.basin_fraction);
      write_field(w, kStartsFields[2].name, part.multistart.attractor_count);
    }
  }
  if (job.auto_precision) write_precision_selection(w, part.precision);
  if (!part.carry.empty()) {
    std::vector<int32_t> state;
    std::vector<double> eta, eta_dot;
    for (const LaneStart& s : part.carry) {
      state.push_back(s.state);
      eta.insert(eta.end(), s.eta.begin(), s.eta.end());
      eta_dot.insert(eta_dot.end(), s.eta_dot.begin(), s.eta_dot.end());
    }
    write_field(w, "/carry/state", state), write_field(w, "/carry/eta", eta), write_field(w, "/carry/eta_dot", eta_dot);
  }
  w.set_int_attr("/", "columns_first", part.columns.first);
  w.set_int_attr("/", "columns_last", part.columns.last);
  w.set_int_attr("/", "rows", job.rows());
  w.set_int_attr("/", "modes_propagated", r.modes_propagated);
  w.set_string_attr("/", "identity", identity);
  w.set_provenance(kPartSchema);
  w.commit();
}

ColumnRange sweep_file_columns(const H5Reader& f) {
  if (f.has_attr("/", "columns_first"))
    return {f.read_int_attr("/", "columns_first"), f.read_int_attr("/", "columns_last")};
  return {0, f.read_int_attr("/", "frequencies")};
}

std::vector<LaneStart> read_part_carry(const H5Reader& f, int64_t rows, int N) {
  const auto state = f.read_vector<int32_t>("/carry/state", rows);
  const auto eta = f.read_vector<double>("/carry/eta", rows * N),
             eta_dot = f.read_vector<double>("/carry/eta_dot", rows * N);
  std::vector<LaneStart> out(rows);
  for (int64_t r = 0; r < rows; ++r) {
    out[r].state = state[r];
    out[r].eta.assign(eta.begin() + r * N, eta.begin() + (r + 1) * N);
    out[r].eta_dot.assign(eta_dot.begin() + r * N, eta_dot.begin() + (r + 1) * N);
  }
  return out;
}

std::vector<ColumnRange> finished_columns(const H5Reader& f) {
  const ColumnRange c = sweep_file_columns(f);
  const int64_t rows = f.read_int_attr("/", "chains") * f.read_int_attr("/", "starts"), W = c.width();
  std::vector<char> ran(W, 1);
  for (int64_t r = 0; r < rows; ++r)
    for (int64_t from = 0; from < W; from += kCopyPiece) {
      const int64_t count = std::min<int64_t>(kCopyPiece, W - from);
      const auto st = f.read_slab<int32_t>("/lane_status", r * W + from, count);
      for (int64_t j = 0; j < count; ++j) ran[from + j] &= st[j] != kLaneNotRun;
    }
  std::vector<ColumnRange> out;
  for (int64_t j = 0; j < W; ++j)
    if (ran[j]) {
      if (!out.empty() && out.back().last == c.first + j)
        ++out.back().last;
      else
        out.push_back({c.first + j, c.first + j + 1});
    }
  return out;
}

namespace {

// Columns of an input file that a merge takes: `columns` of the file that stores `stored`.
struct Input {
  std::string path;
  ColumnRange columns, stored;
  /// Where lane (row r, column col) is in the file's per-lane datasets.
  int64_t at(int64_t r, int64_t col) const { return r * stored.width() + (col - stored.first); }
};

// The inputs of a merge opened one at a time: a merge of thousands of parts holds one open.
class InputFiles {
public:
  const H5Reader& get(const Input& i) {
    if (!file_ || file_->path() != i.path) {
      file_.reset();
      file_ = std::make_unique<H5Reader>(i.path);
    }
    return *file_;
  }

private:
  std::unique_ptr<H5Reader> file_;
};

// A run of output columns [first, last): from input `source`, or no input (-1: lanes not run).
struct Segment {
  ColumnRange columns;
  int source = -1;
};

// The frequencies of a segment's columns.
using SegmentOmega = std::function<std::vector<double>(const Segment&)>;

// Copies a per-lane (or per-group) field from the inputs into the output, row by row, gaps filled.
template <H5Scalar T>
void merge_field(H5Writer& w, const LaneField& f, const std::vector<Input>& in, InputFiles& files,
                 const std::vector<Segment>& segs, int64_t rows, int64_t W, int64_t F) {
  w.create_vector<T>(f.name, static_cast<size_t>(rows * W), {}, static_cast<T>(f.fill));
  for (const Segment& s : segs) {
    if (s.source < 0) continue;
    const H5Reader& file = files.get(in[s.source]);
    for (int64_t r = 0; r < rows; ++r) {
      const auto v = file.read_slab<T>(f.name, in[s.source].at(r, s.columns.first), s.columns.width());
      w.write_slab<T>(f.name, r * W + (s.columns.first - F), std::span<const T>(v));
    }
  }
}

void merge_any(H5Writer& w, const LaneField& f, const std::vector<Input>& in, InputFiles& files,
               const std::vector<Segment>& segs, int64_t rows, int64_t W, int64_t F) {
  switch (f.kind) {
  case Kind::I32: return merge_field<int32_t>(w, f, in, files, segs, rows, W, F);
  case Kind::I64: return merge_field<int64_t>(w, f, in, files, segs, rows, W, F);
  case Kind::F64: return merge_field<double>(w, f, in, files, segs, rows, W, F);
  }
}

// The CSR impact arrays in lane order: each input's row segment appended in column order (the destinations of every
// (segment, row) counted first, so that each input is read in one visit).
int64_t merge_impacts(H5Writer& w, const std::vector<Input>& in, InputFiles& files, const std::vector<Segment>& segs,
                      int64_t rows, int64_t W, int compress) {
  const auto S = static_cast<int64_t>(segs.size());
  std::vector<int64_t> count(S * rows, 0), dest(S * rows, 0); // [s * rows + r]
  for (int64_t s = 0; s < S; ++s)
    if (segs[s].source >= 0) {
      const Input& i = in[segs[s].source];
      const H5Reader& f = files.get(i);
      for (int64_t r = 0; r < rows; ++r)
        count[s * rows + r] = f.read_slab<int64_t>("/impacts/offsets", i.at(r, segs[s].columns.last), 1)[0] -
                              f.read_slab<int64_t>("/impacts/offsets", i.at(r, segs[s].columns.first), 1)[0];
    }
  int64_t total = 0;
  for (int64_t r = 0; r < rows; ++r)
    for (int64_t s = 0; s < S; ++s) dest[s * rows + r] = total, total += count[s * rows + r];
  const Chunking big{.chunk = 1 << 16, .deflate = compress, .shuffle = true};
  for (const char* name : kImpactArrays) w.create_vector<double>(name, static_cast<size_t>(total), big);
  w.create_vector<int64_t>("/impacts/offsets", static_cast<size_t>(rows * W + 1));
  const int64_t zero = 0;
  w.write_slab<int64_t>("/impacts/offsets", 0, std::span<const int64_t>(&zero, 1));
  const int64_t F = segs.empty() ? 0 : segs.front().columns.first;
  for (int64_t s = 0; s < S; ++s) {
    const Segment& g = segs[s];
    const int64_t width = g.columns.width();
    const H5Reader* f = g.source >= 0 ? &files.get(in[g.source]) : nullptr;
    for (int64_t r = 0; r < rows; ++r) {
      const int64_t at = dest[s * rows + r];
      std::vector<int64_t> out(width, at);
      if (f) {
        const auto off = f->read_slab<int64_t>("/impacts/offsets", in[g.source].at(r, g.columns.first), width + 1);
        for (int64_t j = 0; j < width; ++j) out[j] = at + off[j + 1] - off[0];
        for (int64_t from = off[0]; from < off[width]; from += kCopyPiece) {
          const int64_t n = std::min<int64_t>(kCopyPiece, off[width] - from);
          for (const char* name : kImpactArrays) {
            const auto v = f->read_slab<double>(name, from, n);
            w.write_slab<double>(name, at + (from - off[0]), std::span<const double>(v));
          }
        }
      }
      w.write_slab<int64_t>("/impacts/offsets", r * W + (g.columns.first - F) + 1, std::span<const int64_t>(out));
    }
  }
  return total;
}

// Labels of every lane from its class, and the bands of row 0 (chain value 0, start 0) in column order.
void merge_labels_and_bands(H5Writer& w, const std::vector<Input>& in, InputFiles& files,
                            const std::vector<Segment>& segs, int64_t rows, int64_t W, const SegmentOmega& omega,
                            int64_t F, MergeResult& res) {
  w.create_strings("/label", static_cast<size_t>(rows * W));
  std::vector<Band>& bands = res.bands;
  for (const Segment& s : segs)
    for (int64_t r = 0; r < rows; ++r) {
      const int64_t width = s.columns.width();
      std::vector<int32_t> code(width, kLabelFailed), period(width, 0), q(width, 0);
      if (s.source >= 0) {
        const H5Reader& f = files.get(in[s.source]);
        const int64_t from = in[s.source].at(r, s.columns.first);
        code = f.read_slab<int32_t>("/label_code", from, width);
        period = f.read_slab<int32_t>("/period", from, width);
        q = f.read_slab<int32_t>("/impacts_per_cycle", from, width);
        const std::vector<int32_t> flip = f.read_slab<int32_t>("/bifurcation_flag", from, width);
        const std::vector<int32_t> graze = f.read_slab<int32_t>("/grazing_flag", from, width);
        for (int64_t j = 0; j < width; ++j) res.target_sensitive += is_sensitive(code[j], flip[j], graze[j]);
      }
      const std::vector<double> segment_omega = r == 0 ? omega(s) : std::vector<double>{};
      std::vector<std::string> labels;
      for (int64_t j = 0; j < width; ++j) {
        LaneAnalysis a;
        a.label_code = code[j], a.period = period[j], a.impacts_per_cycle = q[j];
        a.label = label_text(a.label_code, a.period, a.impacts_per_cycle);
        if (r == 0) add_to_bands(bands, segment_omega[j], a);
        if (a.label_code >= 0 && a.label_code < 8) ++res.class_lanes[a.label_code];
        labels.push_back(std::move(a.label));
      }
      w.write_string_slab("/label", static_cast<size_t>(r * W + (s.columns.first - F)), labels);
    }
  std::vector<double> lo, hi;
  std::vector<int32_t> bcode, bp, bq, bn;
  std::vector<std::string> blabel;
  for (const Band& b : bands) {
    lo.push_back(b.omega_lo), hi.push_back(b.omega_hi), bcode.push_back(b.label_code), bp.push_back(b.period);
    bq.push_back(b.impacts), bn.push_back(b.lanes), blabel.push_back(b.label);
  }
  write_field(w, "/bands/omega_lo", lo), write_field(w, "/bands/omega_hi", hi);
  write_field(w, "/bands/label_code", bcode), write_field(w, "/bands/period", bp);
  write_field(w, "/bands/impacts_per_cycle", bq), write_field(w, "/bands/lanes", bn);
  w.write_strings("/bands/label", blabel);
}

IoError merge_error(const std::string& what) {
  return IoError("merge: " + what);
}

} // namespace

MergeResult merge_sweep_files(const std::string& info_path, const std::vector<MergeInput>& inputs,
                              const std::string& out, const MergeOptions& opt) {
  const H5Reader info(info_path);
  const std::string identity = info.read_string_attr("/", "identity");
  std::vector<Input> in;
  InputFiles files;
  for (const MergeInput& mi : inputs) {
    const std::string& p = mi.path;
    Input i{p, {}, {}};
    const H5Reader& f = files.get(i);
    const std::string schema = f.has_attr("/", "schema") ? f.read_string_attr("/", "schema") : "";
    if (schema != kPartSchema && schema != kSweepSchema)
      throw merge_error(p + ": not a vibrosweep sweep or part file (schema '" + schema + "')");
    if (!f.has_attr("/", "identity") || f.read_string_attr("/", "identity") != identity)
      throw merge_error(p + ": made by another run (its parameters, grid or options differ from " + info_path + ")");
    if (mi.ranges.empty() && f.has_attr("/", "complete") && f.read_int_attr("/", "complete") != 1)
      throw merge_error(p + ": an incomplete run (complete = 0); resume it first");
    i.stored = sweep_file_columns(f);
    if (mi.ranges.empty()) {
      i.columns = i.stored;
      in.push_back(std::move(i));
    }
    for (const ColumnRange& c : mi.ranges) {
      if (c.first < i.stored.first || c.last > i.stored.last) throw merge_error(p + ": holds no such columns");
      in.push_back({i.path, c, i.stored});
    }
  }
  std::sort(in.begin(), in.end(), [](const Input& a, const Input& b) { return a.columns.first < b.columns.first; });
  const int64_t F = opt.columns.first, W = opt.columns.width();
  std::vector<Segment> segs;
  int64_t at = F;
  for (int s = 0; s < static_cast<int>(in.size()); ++s) {
    const ColumnRange c = in[s].columns;
    if (c.first < at || c.last > opt.columns.last)
      throw merge_error(
          inputs.size() > 1 && c.first < at
              ? "columns [" + std::to_string(c.first) + ", " + std::to_string(c.last) + ") overlap another input"
              : "columns [" + std::to_string(c.first) + ", " + std::to_string(c.last) + ") lie outside the output's [" +
                    std::to_string(F) + ", " + std::to_string(opt.columns.last) + ")");
    if (c.first > at) segs.push_back({{at, c.first}, -1});
    if (c.width() > 0) segs.push_back({c, s});
    at = c.last;
  }
  if (at < opt.columns.last) segs.push_back({{at, opt.columns.last}, -1});
  if (!opt.allow_gaps)
    for (const Segment& s : segs)
      if (s.source < 0)
        throw merge_error("columns [" + std::to_string(s.columns.first) + ", " + std::to_string(s.columns.last) +
                          ") are in no input");
  const int64_t chains = info.read_int_attr("/", "chains"), K = info.read_int_attr("/", "starts");
  const int64_t rows = chains * K;
  const bool analyzed = info.has_attr("/", "analysis_pmax");
  const bool auto_precision = info.read_string_attr("/", "precision") == "auto";
  if (auto_precision)
    for (const Input& i : in)
      if (i.columns != i.stored) throw merge_error(i.path + ": --precision auto blocks of a partial file");
  const bool info_has_grid =
      info.shape("/omega_star").at(0) == static_cast<size_t>(info.read_int_attr("/", "frequencies"));
  for (const Segment& s : segs)
    if (s.source < 0 && !info_has_grid) throw merge_error("no grid for the columns no input holds");
  // A segment's frequencies: from its input, for a gap from the job file's grid (read per segment: no per-lane vector).
  const SegmentOmega omega = [&](const Segment& s) {
    return s.source >= 0 ? files.get(in[s.source])
                               .read_slab<double>("/omega_star", in[s.source].at(0, s.columns.first), s.columns.width())
                         : info.read_slab<double>("/omega_star", s.columns.first, s.columns.width());
  };

  MergeResult res;
  res.lanes = rows * W;
  H5Writer w(out);
  w.copy_attrs(info, "/",
               {"schema", "complete", "columns_first", "columns_last", "lanes_done", "modes_propagated", "slice_first",
                "slice_last"});
  if (info.has("/lanes/chain_values")) // read and written, not copied: a sweep file's copy is a dimension scale
    write_field(w, "/lanes/chain_values", info.read_vector<double>("/lanes/chain_values"));
  if (info.has("/modes_auto")) w.copy_object(info, "/modes_auto");
  w.create_vector<double>("/omega_star", static_cast<size_t>(rows * W)); // per lane: each row repeats the grid
  for (const Segment& s : segs) {
    const std::vector<double> v = omega(s);
    for (int64_t r = 0; r < rows; ++r)
      w.write_slab<double>("/omega_star", r * W + (s.columns.first - F), std::span<const double>(v));
  }
  res.impacts = merge_impacts(w, in, files, segs, rows, W, opt.compress);
  for (const LaneField& f : kStatusFields) merge_any(w, f, in, files, segs, rows, W, F);
  for (const Segment& s : segs)
    if (s.source >= 0)
      for (int64_t r = 0; r < rows; ++r)
        for (int32_t st :
             files.get(in[s.source])
                 .read_slab<int32_t>("/lane_status", in[s.source].at(r, s.columns.first), s.columns.width()))
          res.failed += st != kLaneOk && st != kLaneNotRun;
  if (analyzed) {
    for (const LaneField& f : kAnalysisFields) merge_any(w, f, in, files, segs, rows, W, F);
    merge_labels_and_bands(w, in, files, segs, rows, W, omega, F, res);
    if (K > 1) {
      for (const LaneField& f : kStartsFields)
        merge_any(w, f, in, files, segs, f.axis == Axis::Lane ? rows : chains, W, F);
      for (const Segment& s : segs)
        if (s.source >= 0)
          for (int64_t c = 0; c < chains; ++c)
            for (int32_t a : files.get(in[s.source])
                                 .read_slab<int32_t>("/starts/attractor_count", in[s.source].at(c, s.columns.first),
                                                     s.columns.width()))
              res.groups_multi += a > 1;
      res.groups = chains * W;
    }
  }
  if (auto_precision) {
    merge_any(w, kPrecisionField, in, files, segs, rows, W, F);
    // The blocks of the inputs in column order (sample lanes counted from the output's first lane).
    std::vector<int64_t> sample_lane;
    std::vector<double> sample_error;
    std::vector<int32_t> block_float;
    int64_t forced = 0;
    for (const Input& i : in) {
      const H5Reader& f = files.get(i);
      for (int64_t l : f.read_vector<int64_t>("/precision_auto/sample_lane"))
        sample_lane.push_back(l + i.stored.first - F);
      for (double e : f.read_vector<double>("/precision_auto/sample_error")) sample_error.push_back(e);
      for (int32_t b : f.read_vector<int32_t>("/precision_auto/block_float")) block_float.push_back(b);
      forced += f.read_int_attr("/precision_auto", "blocks_forced");
    }
    write_field(w, "/precision_auto/sample_lane", sample_lane);
    write_field(w, "/precision_auto/sample_error", sample_error);
    write_field(w, "/precision_auto/block_float", block_float);
    if (!in.empty())
      w.copy_attrs(files.get(in[0]), "/precision_auto",
                   {"blocks", "blocks_float", "blocks_forced", "DIMENSION_LIST", "REFERENCE_LIST", "CLASS", "NAME"});
    w.set_int_attr("/precision_auto", "blocks", static_cast<int64_t>(block_float.size()));
    w.set_int_attr("/precision_auto", "blocks_float",
                   std::accumulate(block_float.begin(), block_float.end(), int64_t{0}));
    w.set_int_attr("/precision_auto", "blocks_forced", forced);
  }
  const char* index_names[] = {"/lanes/chain_index", "/lanes/start_index", "/lanes/frequency_index"};
  for (const char* name : index_names) w.create_vector<int32_t>(name, static_cast<size_t>(rows * W));
  for (int64_t r = 0; r < rows; ++r)
    for (int64_t from = 0; from < W; from += kCopyPiece) { // lane (r, i): chain value r / K, start r % K, frequency i
      const int64_t count = std::min<int64_t>(kCopyPiece, W - from);
      std::vector<int32_t> c(count, static_cast<int32_t>(r / K)), k(count, static_cast<int32_t>(r % K)), f(count);
      for (int64_t j = 0; j < count; ++j) f[j] = static_cast<int32_t>(F + from + j);
      w.write_slab<int32_t>(index_names[0], r * W + from, std::span<const int32_t>(c));
      w.write_slab<int32_t>(index_names[1], r * W + from, std::span<const int32_t>(k));
      w.write_slab<int32_t>(index_names[2], r * W + from, std::span<const int32_t>(f));
    }
  int64_t done = 0, propagated = 0;
  for (const Segment& s : segs)
    if (s.source >= 0) {
      done += s.columns.width() * rows;
      propagated = std::max(propagated, files.get(in[s.source]).read_int_attr("/", "modes_propagated"));
    }
  w.set_int_attr("/", "modes_propagated", propagated);
  w.set_int_attr("/", "lanes_done", done);
  if (F != 0 || opt.columns.last != info.read_int_attr("/", "frequencies")) {
    w.set_int_attr("/", "columns_first", F);
    w.set_int_attr("/", "columns_last", opt.columns.last);
  }
  for (const auto& [k, v] : opt.provenance) w.set_string_attr("/provenance", k, v);
  SweepScales scales;
  scales.frequencies = static_cast<size_t>(W);
  scales.rows = static_cast<size_t>(rows);
  if (info.has_attr("/", "chain_key")) scales.chain_key = info.read_string_attr("/", "chain_key");
  annotate_sweep_scales(w, scales);
  w.set_provenance(kSweepSchema);
  res.lanes_done = done;
  res.complete = opt.complete && done == rows * W;
  if (res.complete)
    w.commit();
  else
    w.commit_incomplete();
  return res;
}

} // namespace vs
