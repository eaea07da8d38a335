#pragma once
/// @file
/// The processes of one run: MPI ranks when socnav was started by `mpirun` (built with
/// Debian's OpenMPI), otherwise the one process alone. The work that spans ranks
/// (sampling, evaluation, collection, the critic's and TRPO's chunked sums) talks only
/// through this class, so every module builds and runs the same without MPI.
///
/// Every call is collective: all ranks make the same calls in the same order, from the
/// thread that created the Session. Blocks come back in rank order, so results can be
/// combined in a fixed order, the same as on one process.

#include <cstdint>
#include <memory>
#include <vector>

namespace socnav::dist {

using Bytes = std::vector<std::uint8_t>;

class Communicator {
 public:
  /// One process alone: rank 0 of 1; every call returns at once.
  Communicator();

  int rank() const { return rank_; }
  int size() const { return size_; }
  bool is_root() const { return rank_ == 0; }

  /// Every rank's block, in rank order, on every rank.
  std::vector<Bytes> all_gather(const Bytes& mine) const;
  /// On rank 0: every rank's block in rank order; elsewhere: nothing.
  std::vector<Bytes> gather(const Bytes& mine) const;
  /// Rank 0's block, on every rank (the others' argument is ignored).
  Bytes broadcast(const Bytes& from_root) const;
  /// Whether any rank passed true.
  bool any(bool mine) const;

  /// Ends every rank of the run with `exit_code`: a rank that fails cannot leave the
  /// others waiting in a collective call.
  [[noreturn]] void abort(int exit_code) const;

  /// Seconds spent in the calls above (waiting for other ranks included) and bytes
  /// received, since the start: the communication part of an iteration.
  double seconds() const { return seconds_; }
  std::uint64_t bytes_received() const { return bytes_received_; }

 private:
  friend class Session;
  Communicator(int rank, int size);

  int rank_ = 0, size_ = 1;
  mutable double seconds_ = 0.0;
  mutable std::uint64_t bytes_received_ = 0;
};

/// MPI for the life of a program. When the program was started by an MPI launcher
/// (mpirun sets OMPI_COMM_WORLD_SIZE, PMI_SIZE or PMIX_RANK), it initialises MPI and
/// its world() holds every rank; otherwise world() is the single process and MPI is
/// never touched. Started by a launcher but built without MPI: throws socnav::Error
/// (the ranks would each run the whole job and write over each other's files).
class Session {
 public:
  Session(int* argc, char*** argv);
  ~Session();
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;

  const Communicator& world() const { return world_; }

  /// Whether socnav was built with MPI (CMake found it).
  static bool built_with_mpi();
  /// Whether an MPI launcher started this process, with the number of ranks it started.
  static int launched_ranks();

 private:
  Communicator world_;
  bool initialised_ = false;
};

}  // namespace socnav::dist
