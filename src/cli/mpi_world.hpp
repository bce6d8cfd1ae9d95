// The processes of a run: one, or the ranks of an MPI job (mpirun) among which rank 0 deals parts of a sweep.
#pragma once

#include "sweep/sweep_job.hpp"

#include <atomic>
#include <memory>
#include <vector>

namespace vs::cli {

/// This process's place in the run.
struct World {
  int rank = 0, size = 1;
  bool mpi = false; ///< started by an MPI launcher in a build with MPI
};

/// Starts MPI when the program was launched by mpirun (and built with VIBROSWEEP_MPI); else one process.
const World& start_world(int& argc, char**& argv);
/// The world start_world made.
const World& world();
/// Ends MPI (after the run, on every rank).
void end_world();
/// Ends every rank at once after an error on one (the message was printed): MPI_Abort, or exit.
[[noreturn]] void abort_world(int code);

/// Rank 0's code (0: go on) given to every rank.
int share_status(int code);
/// Every rank's value, on rank 0 (one value elsewhere).
std::vector<double> gather_on_root(double value);

/// A part to compute: columns of one row of work (a map's row; 0 for a sweep).
struct Ticket {
  int64_t row = 0;
  ColumnRange columns;
};

/// Rank 0: deals the plan's parts to itself and to the other ranks as they ask, one part at a time (lane cost varies
/// several-fold across a spectrum); a continuation's plan stays on rank 0. finish() waits until every rank is done.
class PartDealer : public PartSource {
public:
  /// `lanes_per_column`: lanes of a ticket's column (for the progress of the other ranks).
  PartDealer(std::vector<Ticket> plan, int64_t lanes_per_column, bool keep_on_root, const std::atomic<bool>& stop);
  std::optional<ColumnRange> next() override;
  /// The next ticket for this rank; none when the work is out or stopped.
  std::optional<Ticket> next_ticket();
  void poll() override;
  int64_t lanes_elsewhere() const override { return elsewhere_; }
  /// Answers the other ranks until each has been told the work is out.
  void finish();

private:
  void answer(bool block);

  std::vector<Ticket> plan_;
  size_t at_ = 0;
  [[maybe_unused]] int64_t lanes_per_column_; // not read (clang: -Wunused-private-field)
  int64_t elsewhere_ = 0;
  [[maybe_unused]] bool keep_on_root_; // read by the MPI build only
  const std::atomic<bool>& stop_;
  int workers_left_;
};

/// A rank other than 0: asks rank 0 for each next part, reporting the lanes it finished.
class PartRequester : public PartSource {
public:
  explicit PartRequester(int64_t lanes_per_column) : lanes_per_column_(lanes_per_column) {}
  std::optional<ColumnRange> next() override;
  /// The next ticket rank 0 deals this rank; none when the work is out.
  std::optional<Ticket> next_ticket();

private:
  int64_t lanes_per_column_, last_width_ = 0;
};

/// The tickets of one row of work.
std::vector<Ticket> tickets(const std::vector<ColumnRange>& plan, int64_t row = 0);

} // namespace vs::cli
