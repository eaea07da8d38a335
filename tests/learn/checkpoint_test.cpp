// Checkpoint files: exact round trip and clear errors for bad files.

#include "socnav/learn/checkpoint.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "error_of.h"
#include "socnav/core/error.h"
#include "socnav/core/io.h"

namespace socnav::learn {
namespace {

namespace fs = std::filesystem;

std::string temp(const std::string& name) { return (fs::temp_directory_path() / ("socnav_ckpt_" + name)).string(); }

using socnav::testing::error_of;

CheckpointMeta meta_for_test() {
  CheckpointMeta m;
  m.epoch = 7;
  m.config = "model: {}";
  m.data_fingerprint = "0123456789abcdef";
  m.history = {{1, 2, 3}, {4, 5, 6}};
  m.best_epoch = 2;
  m.best_eval = 0.25;
  return m;
}

TEST(Checkpoint, RoundTripGivesBitIdenticalOutputs) {
  torch::manual_seed(1);
  Generator a(GeneratorConfig{});
  torch::optim::RMSprop opt(a->parameters(), torch::optim::RMSpropOptions(1e-3));
  const std::string path = temp("roundtrip.pt");
  save_checkpoint(path, a, &opt, meta_for_test());
  torch::manual_seed(2);
  Generator b(GeneratorConfig{});
  torch::optim::RMSprop opt_b(b->parameters(), torch::optim::RMSpropOptions(1e-3));
  const CheckpointMeta m = load_checkpoint(path, b, &opt_b);
  EXPECT_EQ(m.epoch, 7);
  EXPECT_EQ(m.config, "model: {}");
  EXPECT_EQ(m.history, (std::vector<std::vector<double>>{{1, 2, 3}, {4, 5, 6}}));
  torch::NoGradGuard no_grad;
  const torch::Tensor depth = torch::rand({2, 1, 50, 80}) * 3.5, desired = torch::rand({2, 2});
  EXPECT_TRUE(torch::equal(a->forward(depth, desired).action_mean, b->forward(depth, desired).action_mean));
  EXPECT_TRUE(torch::equal(a->log_std(), b->log_std()));
  Generator c = load_generator(path);
  EXPECT_TRUE(torch::equal(a->forward(depth, desired).social_force, c->forward(depth, desired).social_force));
}

TEST(Checkpoint, CorruptTruncatedForeignAndMismatchedFilesGiveClearErrors) {
  Generator g(GeneratorConfig{});
  const std::string good = temp("good.pt");
  save_checkpoint(good, g, nullptr, meta_for_test());
  const std::string bytes = read_file(good);

  const std::string truncated = temp("truncated.pt");
  write_file_atomically(truncated, bytes.substr(0, bytes.size() / 2));
  EXPECT_NE(error_of([&] { load_generator(truncated); }).find("not a readable checkpoint"), std::string::npos);

  const std::string text = temp("text.pt");
  write_file_atomically(text, "hello, I am not a checkpoint\n");
  EXPECT_NE(error_of([&] { load_generator(text); }).find("not a readable checkpoint"), std::string::npos);

  const std::string foreign = temp("foreign.pt");
  torch::nn::Linear linear(3, 4);
  torch::serialize::OutputArchive archive;
  linear->save(archive);
  archive.save_to(foreign);
  EXPECT_EQ(error_of([&] { load_generator(foreign); }), foreign + ": not a socnav checkpoint");

  GeneratorConfig wider;
  wider.stream_channels = 32;
  Generator other(wider);
  EXPECT_NE(error_of([&] { load_checkpoint(good, other, nullptr); }).find("not the one configured"), std::string::npos);
  EXPECT_NE(error_of([&] { load_generator(temp("missing.pt")); }).find("no such checkpoint"), std::string::npos);
}

}  // namespace
}  // namespace socnav::learn
