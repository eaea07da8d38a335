// Checkpoint files: exact round trip and clear errors for bad files.

#include "socnav/learn/checkpoint.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <limits>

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
  EXPECT_NE(error_of([&] { load_generator(truncated); }).find(truncated + ": checkpoint is truncated"),
            std::string::npos);

  const std::string text = temp("text.pt");
  write_file_atomically(text, "hello, I am not a checkpoint\n");
  EXPECT_EQ(error_of([&] { load_generator(text); }),
            text + ": not a socnav checkpoint (train-bc and train-gail write them)");

  // LibTorch's own archive, as socnav wrote them before they carried a checksum
  const std::string bare = temp("bare.pt");
  torch::nn::Linear linear(3, 4);
  torch::serialize::OutputArchive archive;
  linear->save(archive);
  archive.save_to(bare);
  EXPECT_NE(error_of([&] { load_generator(bare); }).find(bare + ": a checkpoint of an earlier socnav, without a checksum"),
            std::string::npos);

  GeneratorConfig wider;
  wider.stream_channels = 32;
  Generator other(wider);
  EXPECT_NE(error_of([&] { load_checkpoint(good, other, nullptr); }).find("not the one configured"), std::string::npos);
  EXPECT_NE(error_of([&] { load_generator(temp("missing.pt")); }).find("no such checkpoint"), std::string::npos);
}

/// The byte at `at` changed to `to`.
std::string changed(std::string bytes, std::size_t at, char to) {
  bytes[at] = to;
  return bytes;
}

TEST(Checkpoint, NoChangedByteLoads) {
  Generator g(GeneratorConfig{});
  const std::string good = temp("flip_good.pt"), bad = temp("flip_bad.pt");
  save_checkpoint(good, g, nullptr, meta_for_test());
  const std::string bytes = read_file(good);
  // LibTorch's reader crashed on one changed byte of the archive's code ("Module" ->
  // "Modrle"): the checksum must refuse it before LibTorch reads anything
  const std::size_t code = bytes.find("Module");
  ASSERT_NE(code, std::string::npos);
  write_file_atomically(bad, changed(bytes, code + 4, 'r'));
  EXPECT_NE(error_of([&] { load_generator(bad); }).find(bad + ": checkpoint is corrupt (checksum"), std::string::npos);
  // anywhere else: 200 seeded positions over the whole file, each byte plus one
  std::uint64_t state = 12345;
  for (int k = 0; k < 200; ++k) {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    const std::size_t at = std::size_t(state >> 33) % bytes.size();
    write_file_atomically(bad, changed(bytes, at, char(bytes[at] + 1)));
    const std::string e = error_of([&] { read_checkpoint_meta(bad); });
    EXPECT_NE(e.find(bad + ": "), std::string::npos) << "byte " << at << " changed, and it loaded";
  }
}

TEST(Checkpoint, WeightsOfAnotherTypeOrNotFiniteAreRefused) {
  const std::string path = temp("typed.pt");
  Generator wide(GeneratorConfig{});
  wide->to(torch::kDouble);
  save_checkpoint(path, wide, nullptr, meta_for_test());
  EXPECT_NE(error_of([&] { load_generator(path); }).find("is Double, not Float"), std::string::npos);

  Generator poisoned(GeneratorConfig{});
  {
    torch::NoGradGuard no_grad;
    poisoned->parameters().back()[0].fill_(std::numeric_limits<float>::quiet_NaN());
  }
  save_checkpoint(path, poisoned, nullptr, meta_for_test());
  EXPECT_NE(error_of([&] { load_generator(path); }).find("is not finite"), std::string::npos);
}

}  // namespace
}  // namespace socnav::learn
