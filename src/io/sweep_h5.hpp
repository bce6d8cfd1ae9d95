// Sweep files (docs/sweep-schema.md): the run's description, the part files a run writes as it goes, and the merge
// of parts or slices into one sweep file.
#pragma once

#include "io/h5file.hpp"
#include "sweep/mode_selection.hpp"
#include "sweep/sweep_job.hpp"

#include <optional>
#include <string>
#include <vector>

namespace vs {

/// What a sweep file records about its run besides the lanes' results.
struct SweepRunInfo {
  std::string params_toml;  ///< the parameter set (chain value 0)
  std::string modal_source; ///< "exact" or the modal file
  std::string device;       ///< the GPU's name (--backend cuda)
  std::string chain_key;    ///< --chain key ("" without --chain)
  std::vector<double> chain_values;
  std::string identity;                    ///< job_identity: every input that decides the results
  std::optional<ModeSelection> modes_auto; ///< evidence of --modes auto
};

/// Everything that decides a job's results as text ("key = value" lines, the grid as a hash); two runs with
/// equal identities compute equal files.
std::string job_identity(const SweepJob& job, const SweepRunInfo& info);

/// Writes the run's description: the root attributes every sweep file of the run carries, /lanes/chain_values and
/// /modes_auto. The parts directory keeps it as its job file; merge copies it into the sweep file.
void write_sweep_info(const std::string& path, const SweepJob& job, const SweepRunInfo& info);

/// Writes one finished part (its columns' lanes, uncompressed) atomically.
void write_sweep_part(const std::string& path, const SweepJob& job, const PartResult& part,
                      const std::string& identity);

/// The columns a part or sweep file holds.
ColumnRange sweep_file_columns(const H5Reader& f);

/// Continuation: the rows' states after a part (rows x N values each).
std::vector<LaneStart> read_part_carry(const H5Reader& f, int64_t rows, int N);

/// How merge_sweep_files joins its inputs.
struct MergeOptions {
  ColumnRange columns;     ///< the columns of the output (inputs must lie inside)
  bool allow_gaps = false; ///< columns no input holds are lanes not run (an interrupted run); else refused
  int compress = 1;        ///< gzip level of the impact arrays
  bool complete = true;    ///< mark the output complete (= 1) when no column is missing
  std::vector<std::pair<std::string, std::string>> provenance; ///< attributes of /provenance
};

/// An input of a merge: a part or sweep file, all its columns or (a stopped run's file) the finished ranges given.
struct MergeInput {
  std::string path;
  std::vector<ColumnRange> ranges;
};

/// The maximal column ranges of a sweep file in which every lane ran (lane_status other than 4).
std::vector<ColumnRange> finished_columns(const H5Reader& f);

/// What a merge wrote, for the run's console summary.
struct MergeResult {
  int64_t lanes = 0, lanes_done = 0, impacts = 0;
  int64_t failed = 0;                   ///< lanes that ran and stopped early (lane_status other than 0 and 4)
  std::vector<Band> bands;              ///< analyzed: the bands of chain value 0, start 0
  int64_t class_lanes[8] = {};          ///< analyzed: lanes per label_code, every row
  int64_t target_sensitive = 0; ///< analyzed: lanes whose impacts may differ between instruction sets (is_sensitive)
  int64_t groups = 0, groups_multi = 0; ///< starts > 1, analyzed: frequencies (x chain values), with > 1 attractor
  bool complete = false;
};

/// Joins part or sweep files of one run (same identity, non-overlapping columns) into the sweep file `out`, with the
/// run description of `info_path`; writes it atomically.
MergeResult merge_sweep_files(const std::string& info_path, const std::vector<MergeInput>& inputs,
                              const std::string& out, const MergeOptions& opt);

} // namespace vs
