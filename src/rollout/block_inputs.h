#pragma once
// What every learned policy of the batched loop shares: its frames side by side for one
// forward pass, and LibTorch on one thread per worker.

#include <torch/torch.h>

#include <algorithm>
#include <cstdint>
#include <vector>

#include "socnav/learn/chunked_gradient.h"
#include "socnav/sensors/observation.h"

namespace socnav::rollout {

/// Rollout workers are the parallelism; LibTorch's own threads would only contend with
/// them (learn/chunked_gradient.h says why). OpenMP's thread count is per thread.
inline void single_torch_thread() {
  learn::use_single_threaded_kernels();
  at::init_num_threads();
}

/// A block's depth frames ([n, pixels]) and desired forces ([n, 2]) side by side, in
/// buffers kept between steps.
struct BlockInputs {
  std::vector<float> depth, desired;

  void pack(const std::vector<const sensors::Observation*>& observations, std::int64_t pixels) {
    const std::int64_t n = std::int64_t(observations.size());
    depth.resize(std::size_t(n * pixels));
    desired.resize(std::size_t(2 * n));
    for (std::int64_t i = 0; i < n; ++i) {
      std::copy(observations[i]->depth.begin(), observations[i]->depth.end(), depth.begin() + i * pixels);
      std::copy(observations[i]->desired_force.begin(), observations[i]->desired_force.end(), desired.begin() + 2 * i);
    }
  }
};

}  // namespace socnav::rollout
