// The parts directory of a sweep in progress, OUT.parts/: the job file (the run's description), one complete HDF5
// file per finished part, and a lock held by the run writing it. It survives any crash; --resume continues from it.
#pragma once

#include "io/run_dir.hpp"
#include "io/sweep_h5.hpp"
#include "sweep/sweep_job.hpp"

#include <string>
#include <vector>

namespace vs {

/// OUT.parts/ for an output path: creates or reopens it, locks it, and keeps finished parts there.
class SweepPartsDir : public PartStore {
public:
  /// The directory of `out`'s run (RunDir). Resume without a directory but with a stopped run's OUT (complete = 0, the
  /// same identity): OUT moves into a new directory as its first input, and only its lanes not run are computed.
  SweepPartsDir(const std::string& out, const SweepJob& job, const SweepRunInfo& info, bool resume);

  std::vector<ColumnRange> finished() const override;
  void put(const PartResult& part) override;
  std::vector<LaneStart> carry(int64_t boundary, bool ascending) const override;

  /// Merges the finished parts (those on disk now, other processes' included) into `out`; complete only when every
  /// column of the slice is there.
  MergeResult merge_into(const std::string& out, const MergeOptions& opt);
  /// Deletes the directory and everything in it (after a complete merge).
  void remove();

  /// The directory's path.
  const std::string& path() const { return dir_.path(); }

private:
  SweepPartsDir(const std::string& out, const SweepJob& job, const SweepRunInfo& info, bool resume, bool from_output);
  void scan(); ///< lists the finished parts on disk, removing the temporaries of killed writers

  RunDir dir_;
  std::string identity_;
  const SweepJob& job_;
  std::vector<ColumnRange> parts_, prior_; ///< the part files; the finished ranges of a stopped run's OUT
};

/// Writes parts into a parts directory another process holds (an MPI worker; rank 0 owns the lock and the merge).
class SweepPartsWriter : public PartStore {
public:
  SweepPartsWriter(const std::string& out, const SweepJob& job, std::string identity);
  std::vector<ColumnRange> finished() const override { return {}; }
  void put(const PartResult& part) override;
  /// Never needed: a continuation runs on the rank that holds the directory.
  std::vector<LaneStart> carry(int64_t boundary, bool ascending) const override;

private:
  std::string dir_, identity_;
  const SweepJob& job_;
};

/// The path of a part's file in a parts directory.
std::string part_file(const std::string& dir, const ColumnRange& c);

} // namespace vs
