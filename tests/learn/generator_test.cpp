// The generator network: shapes, size, and that all three streams are used.

#include "socnav/learn/generator.h"

#include <gtest/gtest.h>

#include "socnav/core/error.h"

namespace socnav::learn {
namespace {

TEST(Generator, OutputShapesForABatch) {
  Generator g(GeneratorConfig{});
  const GeneratorOutput out = g->forward(torch::rand({3, 1, 50, 80}) * 3.5, torch::rand({3, 2}));
  EXPECT_EQ(out.action_mean.sizes(), (std::vector<std::int64_t>{3, 2}));
  EXPECT_EQ(out.social_force.sizes(), (std::vector<std::int64_t>{3, 2}));
  EXPECT_EQ(g->log_std().sizes(), (std::vector<std::int64_t>{2}));
}

// Counted by hand for 80 x 50 input, 16 stem and 24 stream channels, 128 hidden units:
// stem 1*16*25+16 = 416; deep 3480 + 5208 + 5208; shallow 3480 + 5208; skip 16*24+24 = 408;
// merge 5208 (to 24 x 4 x 5 = 480 features); image_fc 480*128+128 = 61568;
// joint_fc 130*128+128 = 16768; two heads of 128*64+64 + 64*2+2 = 8386; log_std 2.
TEST(Generator, ParameterCountMatchesHandCount) {
  Generator g(GeneratorConfig{});
  EXPECT_EQ(parameter_count(*g), 416 + 3480 + 5208 + 5208 + 3480 + 5208 + 408 + 5208 + 61568 + 16768 + 2 * 8386 + 2);
}

TEST(Generator, OtherInputSizesWork) {
  GeneratorConfig c;
  c.width_px = 400;
  c.height_px = 250;
  Generator g(c);
  EXPECT_EQ(g->forward(torch::rand({1, 1, 250, 400}), torch::rand({1, 2})).action_mean.size(1), 2);
  // FLOPs grow with the pixel count (the convolutions dominate)
  EXPECT_GT(g->flops(), 10 * Generator(GeneratorConfig{})->flops());
}

TEST(Generator, GradientsReachEveryStream) {
  torch::manual_seed(3);
  Generator g(GeneratorConfig{});
  const GeneratorOutput out = g->forward(torch::rand({4, 1, 50, 80}) * 3.5, torch::rand({4, 2}));
  (out.action_mean.sum() + out.social_force.sum()).backward();
  for (const std::string& stream : GeneratorImpl::stream_names()) {
    double norm = 0;
    for (const auto& p : g->stream_parameters(stream)) {
      ASSERT_TRUE(p.grad().defined()) << stream;
      norm += p.grad().norm().item<double>();
    }
    EXPECT_GT(norm, 1e-6) << stream;
  }
}

TEST(Generator, EachStreamChangesTheOutput) {
  torch::manual_seed(4);
  Generator g(GeneratorConfig{});
  torch::NoGradGuard no_grad;
  const torch::Tensor depth = torch::rand({2, 1, 50, 80}) * 3.5, desired = torch::rand({2, 2});
  const torch::Tensor before = g->forward(depth, desired).action_mean.clone();
  for (const std::string& stream : GeneratorImpl::stream_names()) {
    Generator ablated = std::dynamic_pointer_cast<GeneratorImpl>(g->clone());
    for (auto& p : ablated->stream_parameters(stream)) p.zero_();
    EXPECT_FALSE(torch::allclose(ablated->forward(depth, desired).action_mean, before)) << stream;
  }
}

// small no-grad batches take oneDNN directly (LibTorch would pick its slow path): same numbers
TEST(Generator, FastInferencePathMatchesTrainingPath) {
  torch::manual_seed(5);
  Generator g(GeneratorConfig{});
  const torch::Tensor depth = torch::rand({1, 1, 50, 80}) * 3.5, desired = torch::rand({1, 2});
  const torch::Tensor with_grad = g->forward(depth, desired).action_mean.detach();
  torch::NoGradGuard no_grad;
  const torch::Tensor inference = g->forward(depth, desired).action_mean;
  EXPECT_TRUE(torch::allclose(with_grad, inference, 1e-5, 1e-6)) << with_grad << inference;
}

// the batched closed loop decides for a block of episodes in one pass: a frame's action
// may depend on the frames beside it, by rounding only (the kernels LibTorch picks change
// with the batch size), which is why the engine keeps each block's composition fixed
TEST(Generator, AFramesActionDependsOnTheFramesBesideItByRoundingOnly) {
  at::set_num_threads(1);
  torch::manual_seed(3);
  Generator g(GeneratorConfig{});
  g->eval();
  torch::NoGradGuard no_grad;
  const torch::Tensor depth = torch::rand({16, 1, 50, 80}) * 3.5, desired = torch::rand({16, 2});
  std::vector<torch::Tensor> alone;
  for (std::int64_t i = 0; i < 16; ++i) {
    alone.push_back(g->forward(depth.slice(0, i, i + 1), desired.slice(0, i, i + 1)).action_mean);
  }
  const torch::Tensor each = torch::cat(alone);
  for (const std::int64_t n : {2, 3, 8, 15, 16}) {
    const torch::Tensor part = g->forward(depth.slice(0, 0, n), desired.slice(0, 0, n)).action_mean;
    EXPECT_TRUE(torch::allclose(part, each.slice(0, 0, n), 0.0, 1e-6))
        << n << " frames: max difference " << (part - each.slice(0, 0, n)).abs().max().item<float>();
  }
}

TEST(Generator, RejectsBadConfig) {
  GeneratorConfig c;
  c.hidden = 0;
  EXPECT_THROW(Generator{c}, Error);
  c = GeneratorConfig{};
  c.width_px = 4;
  EXPECT_THROW(Generator{c}, Error);
}

}  // namespace
}  // namespace socnav::learn
