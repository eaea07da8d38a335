#pragma once
/// @file
/// How socnav uses more than one core for LibTorch work: LibTorch's own (intra-op)
/// threads stay at 1, and the work is split at a coarse grain that we own.
///
/// Why: with intra-op threads every convolution, GEMM and elementwise operation is an
/// OpenMP parallel region that needs all its threads, thousands per training batch. On a
/// shared machine the kernel takes a core away for a time slice now and then, and every
/// region stalls until that thread runs again (libgomp also spins at the barrier meanwhile).
/// Measured on 2 cores beside one busy process: an epoch took 14.0 s with 2 threads and
/// 3.8 s with 1. Here a batch is cut into fixed-size chunks, each chunk's gradient is
/// computed on a replica of the model by whichever worker is free, and the workers meet
/// once per batch: a worker that the kernel pauses just takes fewer chunks.
///
/// The chunk size comes from the configuration, never from the thread count, and chunk
/// gradients are summed in chunk order on the calling thread, so the result is bit for bit
/// the same for any thread count. It equals the whole-batch gradient up to rounding only
/// for models without batch-dependent layers (no batch norm); the generator has none.

#include <torch/torch.h>

#include <condition_variable>
#include <cstdint>
#include <exception>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

namespace socnav::dist {
class Communicator;
}

namespace socnav::learn {

/// Sets LibTorch's intra-op threads and OpenBLAS's threads to 1 (process-wide); every
/// WorkerPool thread also applies it to itself. Call before any LibTorch work.
void use_single_threaded_kernels();

/// A fixed set of threads that run numbered tasks; the calling thread is worker 0.
/// Tasks are handed out one at a time to whichever worker is free; waiting workers sleep.
class WorkerPool {
 public:
  /// `threads` workers in all (the caller and threads - 1 helpers), at least 1.
  explicit WorkerPool(int threads);
  ~WorkerPool();
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  int size() const { return int(helpers_.size()) + 1; }

  /// Runs task(worker, index) for every index in [0, count) and returns when all are
  /// done; a task's exception is rethrown here (the first one; the rest still run).
  void run(int count, const std::function<void(int worker, int index)>& task);

 private:
  void help(int worker);
  void work(int worker);

  std::vector<std::thread> helpers_;
  std::mutex mutex_;
  std::condition_variable wake_, done_;
  const std::function<void(int, int)>* task_ = nullptr;
  std::uint64_t generation_ = 0;
  int count_ = 0, next_ = 0, running_ = 0;
  bool quit_ = false;
  std::exception_ptr error_;
};

/// Gradients of a batch loss computed chunk by chunk on replicas of `model`.
class ChunkedGradient {
 public:
  /// What a chunk contributes: its tensors' means over the chunk's samples. The first is
  /// the loss whose gradient is taken; all are averaged over the batch and returned.
  using ChunkLoss =
      std::function<std::vector<torch::Tensor>(torch::nn::Module& replica, std::int64_t first, std::int64_t count)>;

  /// `model` must be Cloneable (replicas are clones); `chunk_size` samples per chunk.
  /// With `ranks`, every rank computes its share of the chunks and receives the others'
  /// (chunk_ranks.h): each rank's model must then hold the same parameters and see the
  /// same batch, and the result is the same as on one process.
  ChunkedGradient(std::shared_ptr<torch::nn::Module> model, int threads, int chunk_size,
                  const dist::Communicator* ranks = nullptr);

  /// Sets the gradients of `model`'s parameters to those of the mean loss over a batch of
  /// `batch_size` samples and returns the batch means of `loss`'s tensors.
  std::vector<double> backward(std::int64_t batch_size, const ChunkLoss& loss);
  /// The batch means of `loss`'s tensors without gradients (evaluation).
  std::vector<double> evaluate(std::int64_t batch_size, const ChunkLoss& loss);

  int threads() const { return pool_.size(); }
  int chunk_size() const { return chunk_size_; }

 private:
  std::vector<double> run(std::int64_t batch_size, const ChunkLoss& loss, bool learn);
  void sync_replicas();

  std::shared_ptr<torch::nn::Module> model_;
  int chunk_size_;
  const dist::Communicator* ranks_;
  WorkerPool pool_;
  std::vector<std::shared_ptr<torch::nn::Module>> replicas_;
  /// Per chunk: its loss values (a double tensor) and then its parameters' gradients.
  std::vector<std::vector<torch::Tensor>> chunk_results_;
};

}  // namespace socnav::learn
