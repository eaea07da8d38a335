#include "socnav/dist/communicator.h"

#include <chrono>
#include <climits>
#include <cstdlib>
#include <string>
#include <thread>

#include "socnav/core/error.h"

#ifdef SOCNAV_WITH_MPI
// the C API only: OpenMPI's deprecated C++ bindings are not warning-free
#define OMPI_SKIP_MPICXX 1
#define MPICH_SKIP_MPICXX 1
#include <mpi.h>
#endif

namespace socnav::dist {
namespace {

using Clock = std::chrono::steady_clock;

/// Adds the time of a collective call to the communicator's account.
class Timed {
 public:
  explicit Timed(double& seconds) : seconds_(seconds), start_(Clock::now()) {}
  ~Timed() { seconds_ += std::chrono::duration<double>(Clock::now() - start_).count(); }

 private:
  double& seconds_;
  Clock::time_point start_;
};

int env_int(const char* name) {
  const char* v = std::getenv(name);
  return v ? std::atoi(v) : 0;
}

#ifdef SOCNAV_WITH_MPI
void check(int code, const char* what) {
  if (code != MPI_SUCCESS) throw Error(std::string("MPI: ") + what + " failed (code " + std::to_string(code) + ")");
}

/// Waits for a nonblocking collective without holding a core: MPI's blocking calls poll
/// at full speed, which on a machine with no core to spare (ranks beside their worker
/// threads) takes the CPU from the workers that the waiting rank waits for. A short spin
/// keeps the latency of quick exchanges; then the thread sleeps between tests.
void wait_for(MPI_Request& request, const char* what) {
  int done = 0;
  const auto start = Clock::now();
  for (;;) {
    check(MPI_Test(&request, &done, MPI_STATUS_IGNORE), what);
    if (done) return;
    if (Clock::now() - start > std::chrono::microseconds(200))
      std::this_thread::sleep_for(std::chrono::microseconds(100));
  }
}

/// MPI counts are ints: blocks over 2 GiB in all would need splitting, which nothing here sends.
int as_count(std::uint64_t n) {
  if (n > std::uint64_t(INT_MAX))
    throw Error("MPI: a block of " + std::to_string(n) + " bytes is over MPI's 2 GiB limit");
  return int(n);
}

std::vector<Bytes> split(const Bytes& all, const std::vector<std::uint64_t>& sizes) {
  std::vector<Bytes> out;
  std::size_t at = 0;
  for (const std::uint64_t n : sizes) {
    out.emplace_back(all.begin() + std::ptrdiff_t(at), all.begin() + std::ptrdiff_t(at + n));
    at += n;
  }
  return out;
}

std::vector<int> displacements(const std::vector<int>& counts) {
  std::vector<int> d(counts.size(), 0);
  std::int64_t at = 0;
  for (std::size_t i = 0; i < counts.size(); ++i) {
    d[i] = as_count(std::uint64_t(at));
    at += counts[i];
  }
  as_count(std::uint64_t(at));
  return d;
}
#endif

}  // namespace

Communicator::Communicator() = default;
Communicator::Communicator(int rank, int size) : rank_(rank), size_(size) {}

std::vector<Bytes> Communicator::all_gather(const Bytes& mine) const {
  if (size_ == 1) return {mine};
#ifdef SOCNAV_WITH_MPI
  const Timed timed(seconds_);
  std::uint64_t n = mine.size();
  std::vector<std::uint64_t> sizes(static_cast<std::size_t>(size_));
  MPI_Request request;
  check(MPI_Iallgather(&n, 1, MPI_UINT64_T, sizes.data(), 1, MPI_UINT64_T, MPI_COMM_WORLD, &request), "MPI_Iallgather");
  wait_for(request, "MPI_Iallgather");
  std::vector<int> counts;
  for (const std::uint64_t s : sizes) counts.push_back(as_count(s));
  const std::vector<int> displs = displacements(counts);
  Bytes all(std::size_t(displs.back()) + std::size_t(counts.back()));
  check(MPI_Iallgatherv(mine.data(), as_count(n), MPI_BYTE, all.data(), counts.data(), displs.data(), MPI_BYTE,
                        MPI_COMM_WORLD, &request),
        "MPI_Iallgatherv");
  wait_for(request, "MPI_Iallgatherv");
  bytes_received_ += all.size() - mine.size();
  return split(all, sizes);
#else
  throw Error("internal error: a communicator of several ranks without MPI");
#endif
}

std::vector<Bytes> Communicator::gather(const Bytes& mine) const {
  if (size_ == 1) return {mine};
#ifdef SOCNAV_WITH_MPI
  const Timed timed(seconds_);
  std::uint64_t n = mine.size();
  std::vector<std::uint64_t> sizes(is_root() ? std::size_t(size_) : 0);
  MPI_Request request;
  check(MPI_Igather(&n, 1, MPI_UINT64_T, sizes.data(), 1, MPI_UINT64_T, 0, MPI_COMM_WORLD, &request), "MPI_Igather");
  wait_for(request, "MPI_Igather");
  std::vector<int> counts, displs;
  Bytes all;
  if (is_root()) {
    for (const std::uint64_t s : sizes) counts.push_back(as_count(s));
    displs = displacements(counts);
    all.resize(std::size_t(displs.back()) + std::size_t(counts.back()));
  }
  check(MPI_Igatherv(mine.data(), as_count(n), MPI_BYTE, all.data(), counts.data(), displs.data(), MPI_BYTE, 0,
                     MPI_COMM_WORLD, &request),
        "MPI_Igatherv");
  wait_for(request, "MPI_Igatherv");
  if (!is_root()) return {};
  bytes_received_ += all.size() - mine.size();
  return split(all, sizes);
#else
  throw Error("internal error: a communicator of several ranks without MPI");
#endif
}

Bytes Communicator::broadcast(const Bytes& from_root) const {
  if (size_ == 1) return from_root;
#ifdef SOCNAV_WITH_MPI
  const Timed timed(seconds_);
  std::uint64_t n = from_root.size();
  MPI_Request request;
  check(MPI_Ibcast(&n, 1, MPI_UINT64_T, 0, MPI_COMM_WORLD, &request), "MPI_Ibcast");
  wait_for(request, "MPI_Ibcast");
  Bytes out = is_root() ? from_root : Bytes(n);
  check(MPI_Ibcast(out.data(), as_count(n), MPI_BYTE, 0, MPI_COMM_WORLD, &request), "MPI_Ibcast");
  wait_for(request, "MPI_Ibcast");
  if (!is_root()) bytes_received_ += n;
  return out;
#else
  throw Error("internal error: a communicator of several ranks without MPI");
#endif
}

bool Communicator::any(bool mine) const {
  if (size_ == 1) return mine;
#ifdef SOCNAV_WITH_MPI
  const Timed timed(seconds_);
  int in = mine ? 1 : 0, out = 0;
  MPI_Request request;
  check(MPI_Iallreduce(&in, &out, 1, MPI_INT, MPI_LOR, MPI_COMM_WORLD, &request), "MPI_Iallreduce");
  wait_for(request, "MPI_Iallreduce");
  return out != 0;
#else
  throw Error("internal error: a communicator of several ranks without MPI");
#endif
}

void Communicator::abort(int exit_code) const {
#ifdef SOCNAV_WITH_MPI
  if (size_ > 1) MPI_Abort(MPI_COMM_WORLD, exit_code);
#endif
  std::exit(exit_code);
}

bool Session::built_with_mpi() {
#ifdef SOCNAV_WITH_MPI
  return true;
#else
  return false;
#endif
}

int Session::launched_ranks() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_SIZE"}) {
    if (const int n = env_int(name); n > 0) return n;
  }
  return std::getenv("PMIX_RANK") ? 1 : 0;
}

Session::Session(int* argc, char*** argv) {
  const int launched = launched_ranks();
  if (launched == 0) return;
#ifdef SOCNAV_WITH_MPI
  int provided = 0;
  // MPI is called only from the thread that made the session; worker threads compute
  check(MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided), "MPI_Init_thread");
  initialised_ = true;
  int rank = 0, size = 1;
  check(MPI_Comm_rank(MPI_COMM_WORLD, &rank), "MPI_Comm_rank");
  check(MPI_Comm_size(MPI_COMM_WORLD, &size), "MPI_Comm_size");
  world_ = Communicator(rank, size);
#else
  (void)argc;
  (void)argv;
  if (launched > 1) {
    throw Error("started by mpirun with " + std::to_string(launched) +
                " ranks, but this socnav was built without MPI: install libopenmpi-dev (scripts/bootstrap does) and "
                "rebuild, or run it without mpirun");
  }
#endif
}

Session::~Session() {
#ifdef SOCNAV_WITH_MPI
  if (initialised_) MPI_Finalize();
#endif
}

}  // namespace socnav::dist
