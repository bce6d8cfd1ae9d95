#include "cli/mpi_world.hpp"

#include <cstdlib>

#ifdef VIBROSWEEP_MPI
#include <mpi.h>
#endif

namespace vs::cli {

namespace {

World g_world;

#ifdef VIBROSWEEP_MPI
constexpr int kTagAsk = 1, kTagPart = 2;

// Whether an MPI launcher started this process (a plain start stays one process, without MPI).
bool launched_by_mpi() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK", "MPI_LOCALNRANKS"})
    if (std::getenv(v) != nullptr) return true;
  return false;
}
#endif

} // namespace

const World& start_world(int& argc, char**& argv) {
#ifdef VIBROSWEEP_MPI
  if (launched_by_mpi()) {
    int provided = 0;
    MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
    MPI_Comm_rank(MPI_COMM_WORLD, &g_world.rank);
    MPI_Comm_size(MPI_COMM_WORLD, &g_world.size);
    g_world.mpi = true;
  }
#else
  (void)argc, (void)argv;
#endif
  return g_world;
}

const World& world() {
  return g_world;
}

void end_world() {
#ifdef VIBROSWEEP_MPI
  if (g_world.mpi) MPI_Finalize();
  g_world.mpi = false;
#endif
}

void abort_world(int code) {
#ifdef VIBROSWEEP_MPI
  if (g_world.mpi && g_world.size > 1) MPI_Abort(MPI_COMM_WORLD, code);
#endif
  std::exit(code);
}

int share_status(int code) {
#ifdef VIBROSWEEP_MPI
  if (g_world.mpi) MPI_Bcast(&code, 1, MPI_INT, 0, MPI_COMM_WORLD);
#endif
  return code;
}

std::vector<double> gather_on_root(double value) {
  std::vector<double> all(g_world.rank == 0 ? g_world.size : 1, value);
#ifdef VIBROSWEEP_MPI
  if (g_world.mpi) MPI_Gather(&value, 1, MPI_DOUBLE, all.data(), 1, MPI_DOUBLE, 0, MPI_COMM_WORLD);
#endif
  return all;
}

std::vector<Ticket> tickets(const std::vector<ColumnRange>& plan, int64_t row) {
  std::vector<Ticket> t;
  for (const ColumnRange& c : plan) t.push_back({row, c});
  return t;
}

PartDealer::PartDealer(std::vector<Ticket> plan, int64_t lanes_per_column, bool keep_on_root,
                       const std::atomic<bool>& stop)
    : plan_(std::move(plan)), lanes_per_column_(lanes_per_column), keep_on_root_(keep_on_root), stop_(stop),
      workers_left_(g_world.size - 1) {}

std::optional<Ticket> PartDealer::next_ticket() {
  poll();
  if (stop_.load() || at_ == plan_.size()) return std::nullopt;
  return plan_[at_++];
}

std::optional<ColumnRange> PartDealer::next() {
  const std::optional<Ticket> t = next_ticket();
  if (!t) return std::nullopt;
  return t->columns;
}

void PartDealer::poll() {
  answer(false);
}

void PartDealer::answer([[maybe_unused]] bool block) {
#ifdef VIBROSWEEP_MPI
  if (!g_world.mpi) return;
  while (workers_left_ > 0) {
    int ready = 0;
    MPI_Status st;
    if (block)
      MPI_Probe(MPI_ANY_SOURCE, kTagAsk, MPI_COMM_WORLD, &st), ready = 1;
    else
      MPI_Iprobe(MPI_ANY_SOURCE, kTagAsk, MPI_COMM_WORLD, &ready, &st);
    if (!ready) return;
    long long finished = 0;
    MPI_Recv(&finished, 1, MPI_LONG_LONG, st.MPI_SOURCE, kTagAsk, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    elsewhere_ += finished;
    long long ticket[3] = {-1, -1, -1};
    if (!keep_on_root_ && !stop_.load() && at_ < plan_.size()) {
      ticket[0] = plan_[at_].row, ticket[1] = plan_[at_].columns.first, ticket[2] = plan_[at_].columns.last;
      ++at_;
    } else {
      --workers_left_;
    }
    MPI_Send(ticket, 3, MPI_LONG_LONG, st.MPI_SOURCE, kTagPart, MPI_COMM_WORLD);
    if (block) return;
  }
#endif
}

void PartDealer::finish() {
  while (workers_left_ > 0) answer(true);
}

std::optional<Ticket> PartRequester::next_ticket() {
#ifdef VIBROSWEEP_MPI
  long long finished = last_width_ * lanes_per_column_, ticket[3] = {-1, -1, -1};
  MPI_Send(&finished, 1, MPI_LONG_LONG, 0, kTagAsk, MPI_COMM_WORLD);
  MPI_Recv(ticket, 3, MPI_LONG_LONG, 0, kTagPart, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  if (ticket[0] < 0) return std::nullopt;
  last_width_ = ticket[2] - ticket[1];
  return Ticket{ticket[0], {ticket[1], ticket[2]}};
#else
  (void)lanes_per_column_, (void)last_width_;
  return std::nullopt;
#endif
}

std::optional<ColumnRange> PartRequester::next() {
  const std::optional<Ticket> t = next_ticket();
  if (!t) return std::nullopt;
  return t->columns;
}

} // namespace vs::cli
