// Chunked gradients on worker threads: the same numbers whatever the thread count, and
// the whole-batch gradient up to rounding.

#include "socnav/learn/chunked_gradient.h"

#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>

#include "socnav/learn/generator.h"

namespace socnav::learn {
namespace {

GeneratorConfig small_model() {
  GeneratorConfig c;
  c.height_px = 24;
  c.width_px = 32;
  c.stem_channels = 4;
  c.stream_channels = 6;
  c.hidden = 16;
  return c;
}

struct Data {
  torch::Tensor depth, desired, action, force;
};

Data random_batch(std::int64_t n, std::uint64_t seed) {
  torch::manual_seed(seed);
  return {torch::rand({n, 1, 24, 32}) * 3.5, torch::rand({n, 2}), torch::rand({n, 2}), torch::rand({n, 2})};
}

ChunkedGradient::ChunkLoss loss_of(const Data& d) {
  return [&d](torch::nn::Module& replica, std::int64_t first, std::int64_t n) {
    auto& g = dynamic_cast<GeneratorImpl&>(replica);
    const GeneratorOutput out = g.forward(d.depth.narrow(0, first, n), d.desired.narrow(0, first, n));
    const torch::Tensor action = torch::mse_loss(out.action_mean, d.action.narrow(0, first, n));
    const torch::Tensor force = torch::mse_loss(out.social_force, d.force.narrow(0, first, n));
    return std::vector<torch::Tensor>{action + force, action};
  };
}

/// Parameters after `steps` RMSprop steps on batches of 40 in chunks of 16 (16 + 16 + 8).
std::vector<torch::Tensor> train_steps(int threads, int steps) {
  use_single_threaded_kernels();
  torch::manual_seed(3);
  Generator g(small_model());
  torch::optim::RMSprop opt(g->parameters(), torch::optim::RMSpropOptions(1e-3));
  ChunkedGradient gradient(g.ptr(), threads, 16);
  for (int s = 0; s < steps; ++s) {
    const Data d = random_batch(40, 100 + std::uint64_t(s));
    gradient.backward(40, loss_of(d));
    opt.step();
  }
  std::vector<torch::Tensor> out;
  for (const auto& p : g->parameters()) out.push_back(p.detach().clone());
  return out;
}

TEST(ChunkedGradient, ParametersAreBitIdenticalForAnyThreadCount) {
  const auto one = train_steps(1, 4), two = train_steps(2, 4), three = train_steps(3, 4);
  ASSERT_EQ(one.size(), two.size());
  for (std::size_t i = 0; i < one.size(); ++i) {
    EXPECT_TRUE(torch::equal(one[i], two[i])) << "parameter " << i;
    EXPECT_TRUE(torch::equal(one[i], three[i])) << "parameter " << i;
  }
  const auto initial = train_steps(1, 0);
  int changed = 0;
  for (std::size_t i = 0; i < one.size(); ++i) changed += !torch::equal(one[i], initial[i]);
  EXPECT_EQ(changed, int(one.size()) - 1) << "the steps changed every parameter but log_std (not in this loss)";
}

// The reference: one ordinary backward pass over the whole batch.
TEST(ChunkedGradient, EqualsTheWholeBatchGradientAndLoss) {
  use_single_threaded_kernels();
  torch::manual_seed(4);
  Generator g(small_model());
  const Data d = random_batch(40, 7);
  const std::vector<torch::Tensor> whole = loss_of(d)(*g, 0, 40);
  whole[0].backward();
  std::vector<torch::Tensor> reference;
  for (const auto& p : g->parameters()) reference.push_back(p.grad().defined() ? p.grad().clone() : torch::Tensor());
  g->zero_grad();
  ChunkedGradient gradient(g.ptr(), 2, 16);
  const std::vector<double> means = gradient.backward(40, loss_of(d));
  EXPECT_NEAR(means[0], whole[0].item<double>(), 1e-6 * whole[0].item<double>());
  EXPECT_NEAR(means[1], whole[1].item<double>(), 1e-6 * whole[1].item<double>());
  const auto params = g->parameters();
  for (std::size_t i = 0; i < params.size(); ++i) {
    ASSERT_EQ(reference[i].defined(), params[i].grad().defined()) << i;
    if (!reference[i].defined()) continue;  // log_std: not in this loss
    EXPECT_TRUE(torch::allclose(params[i].grad(), reference[i], 1e-4, 1e-7)) << "parameter " << i;
  }
}

TEST(WorkerPool, RunsEveryTaskOnceAndRethrows) {
  WorkerPool pool(3);
  std::vector<std::atomic<int>> runs(50);
  pool.run(50, [&](int worker, int i) {
    EXPECT_GE(worker, 0);
    EXPECT_LT(worker, 3);
    ++runs[std::size_t(i)];
  });
  for (const auto& r : runs) EXPECT_EQ(r.load(), 1);
  EXPECT_THROW(pool.run(5,
                        [](int, int i) {
                          if (i == 3) throw std::runtime_error("task 3");
                        }),
               std::runtime_error);
  std::atomic<int> after{0};
  pool.run(4, [&](int, int) { ++after; });
  EXPECT_EQ(after.load(), 4) << "the pool still works after an exception";
}

}  // namespace
}  // namespace socnav::learn
