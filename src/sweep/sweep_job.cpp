#include "sweep/sweep_job.hpp"

#include <algorithm>
#include <chrono>
#include <stdexcept>

namespace vs {

namespace {

// Kernel-side bytes one lane holds until its part is written: strobe ring, tangents, final state, impact capacity.
int64_t lane_bytes(const SweepJob& job) {
  const KernelConfig& k = job.spec.kernel;
  const int64_t n2 = 2 * static_cast<int64_t>(job.model.modes);
  const int64_t impacts = static_cast<int64_t>(k.record) * 4; // typical recorded impacts per lane, 24 bytes each
  return 8 * (n2 * (k.strobe + 1) + n2 * k.tangents) + 4 * k.strobe + 24 * impacts + 256;
}

// Whether the grid's index order is its omega* order (ascending) or the reverse; 0 if neither.
int grid_direction(const std::vector<double>& g) {
  bool up = true, down = true;
  for (size_t i = 1; i < g.size(); ++i) up &= g[i] > g[i - 1], down &= g[i] < g[i - 1];
  return up ? 1 : down ? -1 : 0;
}

// Whether a continuation visits columns in ascending index order.
bool visits_ascending(const SweepJob& job) {
  return (job.continuation == "up") == (grid_direction(job.grid) >= 0);
}

// The lanes of a results set in the order given by `order` (indices into r), as a new set.
LaneResults reorder(const LaneResults& r, const std::vector<int64_t>& order, int N, const KernelConfig& cfg) {
  LaneResults out;
  out.offsets.assign(1, 0);
  for (int64_t l : order) append_results(out, lane_of(r, l, N, cfg));
  out.modes_propagated = r.modes_propagated;
  return out;
}

template <class T> std::vector<T> permute(const std::vector<T>& v, const std::vector<int64_t>& order) {
  std::vector<T> out;
  out.reserve(order.size());
  for (int64_t l : order) out.push_back(v[l]);
  return out;
}

} // namespace

int64_t part_columns(const SweepJob& job) {
  if (job.auto_precision && job.rows() > 1) return std::max<int64_t>(1, job.slice.width()); // blocks span rows
  if (!job.continuation.empty() && grid_direction(job.grid) == 0) return std::max<int64_t>(1, job.slice.width());
  // A GPU call should fill the device (1 GB of results, up to 2^20 lanes); a CPU part, 128 MB (up to 65536 lanes).
  const bool gpu = job.spec.backend == Backend::Cuda;
  const int64_t part_bytes = int64_t{gpu ? 1024 : 128} << 20, max_lanes = gpu ? int64_t{1} << 20 : 65536;
  int64_t lanes =
      job.part_lanes > 0 ? job.part_lanes : std::clamp(part_bytes / lane_bytes(job), int64_t{64}, max_lanes);
  if (job.part_lanes <= 0 || job.auto_precision) lanes = std::max<int64_t>(64, lanes - lanes % 64); // whole blocks
  return std::max<int64_t>(1, lanes / std::max<int64_t>(1, job.rows()));
}

void lanes_of(const SweepJob& job, const ColumnRange& columns, std::vector<LaneSpec>& lanes,
              std::vector<LaneStart>& starts) {
  lanes.clear();
  starts.clear();
  const std::vector<double> omega(job.grid.begin() + columns.first, job.grid.begin() + columns.last);
  for (const Params& p : job.chain_params) {
    const std::vector<LaneSpec> row = lanes_for(p, job.model.omega1, omega);
    for (int k = 0; k < job.starts; ++k)
      for (int64_t j = 0; j < columns.width(); ++j) {
        lanes.push_back(row[j]);
        starts.push_back(random_start(job.model, row[j], job.seed, columns.first + j, k, job.spread));
      }
  }
}

namespace {

// Continuation over the part's columns: one kernel call per step for all rows; stops between steps.
PartResult run_continuation_part(const SweepJob& job, const ColumnRange& columns,
                                 const std::vector<LaneStart>* carry_in, const std::vector<LaneSpec>& lanes,
                                 const std::vector<LaneStart>& starts, const std::atomic<bool>& stop,
                                 const std::function<void(int64_t)>& progress) {
  const int64_t R = job.rows(), w = columns.width();
  const int N = job.model.modes;
  const bool ascending = visits_ascending(job);
  std::vector<LaneStart> first;
  if (carry_in || job.starts > 1) {
    first.assign(lanes.size(), LaneStart{});
    const int64_t j0 = ascending ? 0 : w - 1;
    for (int64_t r = 0; r < R; ++r) first[r * w + j0] = carry_in ? (*carry_in)[r] : starts[r * w + j0];
  }
  const ProgressFn report = [&](int64_t done, int64_t, double) {
    if (progress) progress(done);
  };
  const SweepResult res = run_continuation(job.model, lanes, static_cast<int>(R), job.continuation == "up", job.spec,
                                           stop, report, first.empty() ? nullptr : &first);
  const int64_t steps = res.lanes_done / R;
  PartResult part;
  part.columns =
      ascending ? ColumnRange{columns.first, columns.first + steps} : ColumnRange{columns.last - steps, columns.last};
  std::vector<int64_t> keep;
  for (int64_t r = 0; r < R; ++r)
    for (int64_t j = part.columns.first - columns.first; j < part.columns.last - columns.first; ++j)
      keep.push_back(r * w + j);
  part.lanes = reorder(res.lanes, keep, N, job.spec.kernel);
  if (steps > 0) {
    const int64_t last = ascending ? part.columns.last - 1 - columns.first : part.columns.first - columns.first;
    for (int64_t r = 0; r < R; ++r) {
      const int64_t l = r * w + last;
      LaneStart s;
      s.state = res.lanes.final_state[l];
      s.eta.assign(res.lanes.final_eta.begin() + l * N, res.lanes.final_eta.begin() + (l + 1) * N);
      s.eta_dot.assign(res.lanes.final_eta_dot.begin() + l * N, res.lanes.final_eta_dot.begin() + (l + 1) * N);
      part.carry.push_back(std::move(s));
    }
  }
  if (job.analyze && steps > 0) {
    std::vector<LaneSpec> kept_lanes = permute(lanes, keep);
    SweepResult kept{std::move(part.lanes), static_cast<int64_t>(keep.size()), true, 0};
    part.analysis = analyze_lanes(job.model, kept_lanes, job.spec, kept, job.analysis);
    part.lanes = std::move(kept.lanes);
  }
  return part;
}

// --precision auto, one row: the part's lanes plus one float block on each side, so that every block of the part
// decides with its neighbours' samples as in one run of all lanes; the part's blocks are kept.
PartResult run_auto_precision_part(const SweepJob& job, const ColumnRange& columns, const std::atomic<bool>& stop,
                                   const std::function<void(int64_t)>& progress) {
  const Target target = job.spec.target == Target::Best ? best_target() : job.spec.target;
  const int64_t Wf = batch_width(target, Precision::Float);
  if (columns.first % Wf != 0) throw std::logic_error("run_part: --precision auto parts begin at a whole block");
  const ColumnRange ext{std::max<int64_t>(0, columns.first - Wf), std::min(job.columns(), columns.last + Wf)};
  std::vector<LaneSpec> lanes;
  std::vector<LaneStart> starts;
  lanes_of(job, ext, lanes, starts);
  const ProgressFn report = [&](int64_t done, int64_t total, double) {
    if (progress) progress(done * columns.width() / std::max<int64_t>(1, total));
  };
  PrecisionSelection sel;
  const SweepResult res =
      run_sweep_auto_precision(job.model, lanes, job.spec, job.precision_cfg, stop, report, nullptr, sel);
  PartResult part;
  part.columns = {columns.first, res.complete ? columns.last : columns.first};
  if (!res.complete) return part;
  const int64_t off = columns.first - ext.first, w = columns.width();
  std::vector<int64_t> keep(w);
  for (int64_t j = 0; j < w; ++j) keep[j] = off + j;
  part.lanes = reorder(res.lanes, keep, job.model.modes, job.spec.kernel);
  PrecisionSelection& p = part.precision;
  p.block = sel.block, p.accuracy = sel.accuracy, p.margin = sel.margin;
  p.lane_float = permute(sel.lane_float, keep);
  const auto blocks = static_cast<int64_t>(sel.block_float.size());
  auto sampled_ok = [&](int64_t b) { return sel.sample_error[b] <= sel.margin * sel.accuracy; };
  for (int64_t b = off / Wf; b < (off + w + Wf - 1) / Wf; ++b) {
    p.sample_lane.push_back(sel.sample_lane[b] - off);
    p.sample_error.push_back(sel.sample_error[b]);
    p.block_float.push_back(sel.block_float[b]);
    const bool chosen = sampled_ok(b) && (b == 0 || sampled_ok(b - 1)) && (b + 1 == blocks || sampled_ok(b + 1));
    p.blocks_forced += chosen && !sel.block_float[b]; // float by the samples, sent back by the float pass
  }
  if (job.analyze) {
    SweepResult kept{std::move(part.lanes), w, true, 0};
    part.analysis = analyze_lanes(job.model, permute(lanes, keep), job.spec, kept, job.analysis);
    part.lanes = std::move(kept.lanes);
  }
  return part;
}

} // namespace

PartResult run_part(const SweepJob& job, const ColumnRange& columns, const std::vector<LaneStart>* carry_in,
                    const std::atomic<bool>& stop, const std::function<void(int64_t lanes_done)>& progress) {
  std::vector<LaneSpec> lanes;
  std::vector<LaneStart> starts;
  lanes_of(job, columns, lanes, starts);
  if (!job.continuation.empty()) return run_continuation_part(job, columns, carry_in, lanes, starts, stop, progress);
  const int64_t R = job.rows(), w = columns.width();
  if (job.auto_precision && R == 1) return run_auto_precision_part(job, columns, stop, progress);
  const int N = job.model.modes;
  // The kernel takes the lanes column by column, so that an interrupted call has finished whole columns (in lane
  // order with --precision auto, whose blocks of lanes decide together, as in one run).
  const bool column_major = R > 1 && !job.auto_precision;
  auto kernel_index = [&](int64_t r, int64_t j, int64_t width) { return column_major ? j * R + r : r * width + j; };
  std::vector<int64_t> by_column;
  for (int64_t j = 0; j < w; ++j)
    for (int64_t r = 0; r < R; ++r) by_column.push_back(r * w + j);
  const std::vector<LaneSpec> kernel_lanes = column_major ? permute(lanes, by_column) : lanes;
  const std::vector<LaneStart> kernel_starts = column_major ? permute(starts, by_column) : starts;
  const ProgressFn report = [&](int64_t done, int64_t, double) {
    if (progress) progress(done);
  };
  PartResult part;
  SweepResult res =
      job.auto_precision
          ? run_sweep_auto_precision(job.model, kernel_lanes, job.spec, job.precision_cfg, stop, report,
                                     job.starts > 1 ? &kernel_starts : nullptr, part.precision)
          : run_sweep(job.model, kernel_lanes, job.spec, stop, report, job.starts > 1 ? &kernel_starts : nullptr);
  const int64_t cols = res.complete ? w : res.lanes_done / R;
  if (job.auto_precision && !res.complete) return PartResult{{columns.first, columns.first}, {}, {}, {}, {}, {}};
  part.columns = {columns.first, columns.first + cols};
  std::vector<int64_t> to_kernel(cols * R); // row-major index -> kernel index
  for (int64_t j = 0; j < cols; ++j)
    for (int64_t r = 0; r < R; ++r) to_kernel[r * cols + j] = kernel_index(r, j, w);
  if (cols < w) { // drop the unfinished lanes
    std::vector<int64_t> first(cols * R);
    for (int64_t l = 0; l < cols * R; ++l) first[l] = l;
    res.lanes = reorder(res.lanes, first, N, job.spec.kernel);
  }
  if (job.analyze && cols > 0) {
    const std::vector<LaneSpec> run_lanes(kernel_lanes.begin(), kernel_lanes.begin() + cols * R);
    SweepResult ran{std::move(res.lanes), cols * R, true, 0};
    const std::vector<LaneAnalysis> a = analyze_lanes(job.model, run_lanes, job.spec, ran, job.analysis);
    res.lanes = std::move(ran.lanes);
    if (job.starts > 1) {
      std::vector<std::vector<int>> groups; // group (c, j): the starts of chain value c at column j
      const int C = static_cast<int>(job.chain_params.size()), K = job.starts;
      for (int c = 0; c < C; ++c)
        for (int64_t j = 0; j < cols; ++j) {
          groups.emplace_back();
          for (int k = 0; k < K; ++k) groups.back().push_back(static_cast<int>(kernel_index(c * K + k, j, w)));
        }
      part.multistart = group_attractors(job.model, res.lanes, a, groups, job.spec.kernel.strobe, job.analysis);
      part.multistart.attractor = permute(part.multistart.attractor, to_kernel);
      part.multistart.basin_fraction = permute(part.multistart.basin_fraction, to_kernel);
    }
    part.analysis = column_major ? permute(a, to_kernel) : a;
  }
  part.lanes = column_major ? reorder(res.lanes, to_kernel, N, job.spec.kernel) : std::move(res.lanes);
  part.lanes.strobe = {}, part.lanes.strobe_state = {}, part.lanes.tangent = {}; // served the analysis; not kept
  return part;
}

std::vector<ColumnRange> missing_columns(const ColumnRange& within, std::vector<ColumnRange> done) {
  std::sort(done.begin(), done.end(), [](const ColumnRange& a, const ColumnRange& b) { return a.first < b.first; });
  std::vector<ColumnRange> gaps;
  int64_t at = within.first;
  for (const ColumnRange& d : done) {
    if (d.last <= at || d.first >= within.last) continue;
    if (d.first > at) gaps.push_back({at, d.first});
    at = std::max(at, d.last);
  }
  if (at < within.last) gaps.push_back({at, within.last});
  return gaps;
}

std::vector<ColumnRange> plan_parts(const SweepJob& job, const PartStore& store) {
  const int64_t width = part_columns(job);
  std::vector<ColumnRange> todo;
  for (const ColumnRange& gap : missing_columns(job.slice, store.finished()))
    for (int64_t a = gap.first; a < gap.last; a += width) todo.push_back({a, std::min(gap.last, a + width)});
  if (!job.continuation.empty() && !visits_ascending(job)) std::reverse(todo.begin(), todo.end());
  return todo;
}

std::optional<ColumnRange> PlanSource::next() {
  if (at_ == plan_.size()) return std::nullopt;
  return plan_[at_++];
}

JobOutcome run_parts(const SweepJob& job, PartStore& store, PartSource& source, int64_t total, int64_t done_before,
                     const std::atomic<bool>& stop, const ProgressFn& progress) {
  const auto t0 = std::chrono::steady_clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  const int64_t R = job.rows();
  const bool continuation = !job.continuation.empty(), ascending = continuation && visits_ascending(job);
  JobOutcome out;
  out.lanes_done = done_before;
  auto report = [&](int64_t here) {
    source.poll();
    if (progress) progress(here + source.lanes_elsewhere(), total, elapsed());
  };
  report(out.lanes_done);
  while (!stop.load()) {
    const std::optional<ColumnRange> c = source.next();
    if (!c) break;
    std::vector<LaneStart> carry;
    const bool first_visit = ascending ? c->first == job.slice.first : c->last == job.slice.last;
    if (continuation && !first_visit) carry = store.carry(ascending ? c->first : c->last, ascending);
    const int64_t before = out.lanes_done;
    const auto started = std::chrono::steady_clock::now();
    const PartResult part =
        run_part(job, *c, carry.empty() ? nullptr : &carry, stop, [&](int64_t d) { report(before + d); });
    if (part.columns.width() > 0) store.put(part);
    out.busy_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    out.lanes_done += part.columns.width() * R;
    out.lanes_run += part.columns.width() * R;
    report(out.lanes_done);
    if (part.columns.width() < c->width()) break;
  }
  out.complete = out.lanes_done == total;
  out.seconds = elapsed();
  return out;
}

int64_t lanes_in(const std::vector<ColumnRange>& plan, int64_t rows) {
  int64_t lanes = 0;
  for (const ColumnRange& c : plan) lanes += c.width() * rows;
  return lanes;
}

JobOutcome run_job(const SweepJob& job, PartStore& store, const std::atomic<bool>& stop, const ProgressFn& progress) {
  const std::vector<ColumnRange> plan = plan_parts(job, store);
  const int64_t total = job.slice.width() * job.rows();
  PlanSource source(plan);
  return run_parts(job, store, source, total, total - lanes_in(plan, job.rows()), stop, progress);
}

} // namespace vs
