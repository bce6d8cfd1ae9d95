// A sweep as a job: every lane (chain value c, start k, frequency i) of a run, computed in parts of whole frequency
// columns so that memory stays bounded, finished parts are kept by a store, and a run can be resumed or split.
#pragma once

#include "kernels/kernel_api.hpp"
#include "model/modal_model.hpp"
#include "model/params.hpp"
#include "sweep/analysis.hpp"
#include "sweep/multistart.hpp"
#include "sweep/precision_selection.hpp"
#include "sweep/sweep.hpp"

#include <atomic>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace vs {

/// Frequency columns [first, last) of a job's grid: all rows (chain value, start) of those frequencies.
struct ColumnRange {
  int64_t first = 0, last = 0;
  int64_t width() const { return last - first; } ///< columns in the range
  bool operator==(const ColumnRange&) const = default;
};

/// Everything that decides a sweep's results. Lane (c, k, i) is row r = c * starts + k of column i.
struct SweepJob {
  ModalModel model;
  std::vector<Params> chain_params; ///< one parameter set per chain value (one when there is no --chain)
  std::vector<double> grid;         ///< the frequencies, omega*
  int starts = 1;                   ///< initial conditions per frequency (rest, then seeded random states)
  uint64_t seed = 1;
  double spread = 3;
  SweepSpec spec;       ///< kernel settings (with analysis_kernel applied when analyze), precision, target
  bool analyze = false; ///< classify every lane (and group the starts of each frequency into attractors)
  AnalysisConfig analysis;
  std::string continuation; ///< "", "up" or "down": each frequency of a chain starts from the previous one's end
  bool auto_precision = false;
  PrecisionSelectionConfig precision_cfg;
  ColumnRange slice;      ///< the columns this run computes (--lanes); the whole grid unless set
  int64_t part_lanes = 0; ///< lanes per part (0: from the memory of the per-lane buffers); no effect on results

  int64_t rows() const { return static_cast<int64_t>(chain_params.size()) * starts; } ///< lanes per column
  int64_t columns() const { return static_cast<int64_t>(grid.size()); }               ///< frequencies in the grid
};

/// The results of one part: lane (r, j) of its columns at index r * width + j (row-major, as in the sweep file).
struct PartResult {
  ColumnRange columns;
  LaneResults lanes;
  std::vector<LaneAnalysis> analysis; ///< analyze: one per lane
  MultiStart multistart;              ///< analyze with starts > 1: per lane, and per (chain value, column) group
  PrecisionSelection precision;       ///< auto precision: the part's blocks
  std::vector<LaneStart> carry;       ///< continuation: each row's state after the part's last step
};

/// Where finished parts go (the io layer keeps them on disk); the job asks it what is already done.
class PartStore {
public:
  virtual ~PartStore() = default;
  /// The column ranges already finished, in any order (they never overlap).
  virtual std::vector<ColumnRange> finished() const = 0;
  /// Keeps a finished part durably before returning.
  virtual void put(const PartResult& part) = 0;
  /// Continuation: the rows' states after the finished part that ends at column `boundary` (ascending visits) or
  /// begins at it (descending visits).
  virtual std::vector<LaneStart> carry(int64_t boundary, bool ascending) const = 0;
};

/// Columns per part for a job: bounded by the memory of the kernel's per-lane buffers (a multiple of 64 lanes).
int64_t part_columns(const SweepJob& job);

/// The lane parameters and starting states of one column range, in row-major order.
void lanes_of(const SweepJob& job, const ColumnRange& columns, std::vector<LaneSpec>& lanes,
              std::vector<LaneStart>& starts);

/// Runs one part: the kernel over its lanes, and the analysis when asked. With `stop` set it returns the finished
/// leading columns only (columns.last moved back; possibly none). `carry_in`: continuation state entering the part.
PartResult run_part(const SweepJob& job, const ColumnRange& columns, const std::vector<LaneStart>* carry_in,
                    const std::atomic<bool>& stop, const std::function<void(int64_t lanes_done)>& progress);

/// How a job run ended.
struct JobOutcome {
  bool complete = false;  ///< every column of the slice is in the store
  int64_t lanes_done = 0; ///< lanes of the slice in the store (finished before or now)
  int64_t lanes_run = 0;  ///< lanes computed by this call
  double seconds = 0;
  double busy_seconds = 0; ///< time spent computing parts (the rest: waiting, writing progress)
};

/// Hands out the parts a process computes: all of them in order, or (MPI) those a coordinating rank deals to it.
class PartSource {
public:
  virtual ~PartSource() = default;
  /// The next part to compute; none when the work is out (or stopped).
  virtual std::optional<ColumnRange> next() = 0;
  /// Called often while a part runs (between blocks of lanes, from the calling thread): serves other processes.
  virtual void poll() {}
  /// Lanes finished elsewhere so far (by the processes this source deals to).
  virtual int64_t lanes_elsewhere() const { return 0; }
};

/// The parts of job.slice that the store does not hold, in the order they must run (a continuation's visiting order).
std::vector<ColumnRange> plan_parts(const SweepJob& job, const PartStore& store);

/// The lanes of a plan's parts (rows lanes per column).
int64_t lanes_in(const std::vector<ColumnRange>& plan, int64_t rows);

/// The parts of a plan in order, in this process.
class PlanSource : public PartSource {
public:
  explicit PlanSource(std::vector<ColumnRange> plan) : plan_(std::move(plan)) {}
  std::optional<ColumnRange> next() override;

private:
  std::vector<ColumnRange> plan_;
  size_t at_ = 0;
};

/// Runs the parts `source` hands out, putting each as it finishes; stops between parts (keeping a stopped part's
/// finished columns) once `stop` is set. `total` lanes (for progress) of which `done_before` were finished before.
JobOutcome run_parts(const SweepJob& job, PartStore& store, PartSource& source, int64_t total, int64_t done_before,
                     const std::atomic<bool>& stop, const ProgressFn& progress);

/// Runs the columns of job.slice that the store does not hold, part by part, in this process (plan_parts, run_parts).
JobOutcome run_job(const SweepJob& job, PartStore& store, const std::atomic<bool>& stop, const ProgressFn& progress);

/// The column ranges of `within` not covered by `done`, in ascending order.
std::vector<ColumnRange> missing_columns(const ColumnRange& within, std::vector<ColumnRange> done);

} // namespace vs
