#include "socnav/learn/chunked_gradient.h"

#include <ATen/Parallel.h>
#include <dlfcn.h>

#include <algorithm>
#include <cassert>

#include "chunk_ranks.h"

namespace socnav::learn {

void use_single_threaded_kernels() {
  torch::set_num_threads(1);
  // OpenBLAS (the stem convolution's GEMM) keeps its own count; looked up at run time so
  // that another BLAS works too
  using SetThreads = void (*)(int);
  if (auto set = reinterpret_cast<SetThreads>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads"))) set(1);
}

WorkerPool::WorkerPool(int threads) {
  assert(threads >= 1);
  for (int w = 1; w < threads; ++w) helpers_.emplace_back([this, w] { help(w); });
}

WorkerPool::~WorkerPool() {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    quit_ = true;
  }
  wake_.notify_all();
  for (std::thread& t : helpers_) t.join();
}

void WorkerPool::run(int count, const std::function<void(int, int)>& task) {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    task_ = &task;
    count_ = count;
    next_ = 0;
    ++generation_;
  }
  wake_.notify_all();
  work(0);
  std::exception_ptr error;
  {
    std::unique_lock<std::mutex> lock(mutex_);
    done_.wait(lock, [&] { return running_ == 0; });
    task_ = nullptr;
    std::swap(error, error_);
  }
  if (error) std::rethrow_exception(error);
}

void WorkerPool::help(int worker) {
  // a new thread's OpenMP thread count is the process default (all cores), not 1
  at::init_num_threads();
  std::uint64_t seen = 0;
  for (;;) {
    {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [&] { return quit_ || generation_ != seen; });
      if (quit_) return;
      seen = generation_;
    }
    work(worker);
  }
}

void WorkerPool::work(int worker) {
  for (;;) {
    int index;
    const std::function<void(int, int)>* task;
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      if (next_ >= count_) return;
      index = next_++;
      task = task_;
      ++running_;
    }
    std::exception_ptr error;
    try {
      (*task)(worker, index);
    } catch (...) {
      error = std::current_exception();
    }
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      if (error && !error_) error_ = error;
      if (--running_ == 0 && next_ >= count_) done_.notify_all();
    }
  }
}

ChunkedGradient::ChunkedGradient(std::shared_ptr<torch::nn::Module> model, int threads, int chunk_size,
                                 const dist::Communicator* ranks)
    : model_(std::move(model)), chunk_size_(chunk_size), ranks_(ranks), pool_(threads) {
  assert(chunk_size_ >= 1);
  for (int w = 0; w < threads; ++w) replicas_.push_back(model_->clone());
}

std::vector<double> ChunkedGradient::backward(std::int64_t batch_size, const ChunkLoss& loss) {
  return run(batch_size, loss, true);
}

std::vector<double> ChunkedGradient::evaluate(std::int64_t batch_size, const ChunkLoss& loss) {
  return run(batch_size, loss, false);
}

void ChunkedGradient::sync_replicas() {
  torch::NoGradGuard no_grad;
  const auto params = model_->parameters();
  const auto buffers = model_->buffers();
  for (const auto& replica : replicas_) {
    const auto rp = replica->parameters();
    for (std::size_t i = 0; i < params.size(); ++i) rp[i].copy_(params[i]);
    const auto rb = replica->buffers();
    for (std::size_t i = 0; i < buffers.size(); ++i) rb[i].copy_(buffers[i]);
    replica->train(model_->is_training());
  }
}

std::vector<double> ChunkedGradient::run(std::int64_t batch_size, const ChunkLoss& loss, bool learn) {
  assert(batch_size >= 1);
  const int chunks = int((batch_size + chunk_size_ - 1) / chunk_size_);
  auto count_of = [&](int c) {
    return std::min<std::int64_t>(chunk_size_, batch_size - std::int64_t(c) * chunk_size_);
  };
  sync_replicas();
  chunk_results_.assign(std::size_t(chunks), {});
  const std::vector<int> owned = owned_chunks(chunks, ranks_);
  pool_.run(int(owned.size()), [&](int worker, int k) {
    const int c = owned[std::size_t(k)];
    torch::nn::Module& replica = *replicas_[std::size_t(worker)];
    const torch::AutoGradMode grad_mode(learn);
    const std::vector<torch::Tensor> values = loss(replica, std::int64_t(c) * chunk_size_, count_of(c));
    std::vector<torch::Tensor>& result = chunk_results_[std::size_t(c)];
    std::vector<double> chunk_means;
    for (const torch::Tensor& v : values) chunk_means.push_back(v.item<double>());
    result.push_back(torch::tensor(chunk_means, torch::kDouble));
    if (learn) {
      values.at(0).backward();
      // take the gradients over, leaving the replica's empty for its next chunk
      for (auto& p : replica.parameters()) {
        result.push_back(p.grad());
        p.mutable_grad() = torch::Tensor();
      }
    }
  });
  share_chunks(ranks_, chunk_results_);
  // weighted by chunk size, in chunk order: the same sums whatever worker or rank did what
  std::vector<double> means(std::size_t(chunk_results_.at(0).at(0).numel()), 0.0);
  for (int c = 0; c < chunks; ++c) {
    const double w = double(count_of(c)) / double(batch_size);
    const double* values = chunk_results_[std::size_t(c)][0].data_ptr<double>();
    for (std::size_t k = 0; k < means.size(); ++k) means[k] += w * values[k];
  }
  if (learn) {
    torch::NoGradGuard no_grad;
    auto params = model_->parameters();
    for (std::size_t i = 0; i < params.size(); ++i) {
      torch::Tensor sum;
      for (int c = 0; c < chunks; ++c) {
        const torch::Tensor& g = chunk_results_[std::size_t(c)][i + 1];
        if (!g.defined()) continue;  // a parameter this loss does not use (log_std in BC)
        const double w = double(count_of(c)) / double(batch_size);
        if (sum.defined()) {
          sum.add_(g, w);
        } else {
          sum = g * w;
        }
      }
      params[i].mutable_grad() = sum;
    }
  }
  return means;
}

}  // namespace socnav::learn
