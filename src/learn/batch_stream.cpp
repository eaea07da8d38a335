#include "batch_stream.h"

#include <algorithm>
#include <cstring>
#include <numeric>

#include "socnav/core/error.h"
#include "socnav/core/output.h"

namespace socnav::learn {
namespace {

constexpr std::int64_t kBlockPairs = 64;

template <typename T>
void shuffle(std::vector<T>& v, Rng& rng) {
  for (std::size_t i = v.size(); i > 1; --i) std::swap(v[i - 1], v[rng.below(i)]);
}

}  // namespace

BatchStream::BatchStream(const data::DatasetReader& reader, data::Split split, int batch_size, int buffer_pairs,
                         std::uint64_t seed)
    : reader_(reader),
      batch_size_(batch_size),
      height_(reader.shape().height),
      width_(reader.shape().width),
      seed_(seed),
      buffer_pairs_(std::max<std::int64_t>(buffer_pairs, kBlockPairs)) {
  const std::vector<std::int32_t> splits = reader.columns().split;
  for (std::int64_t i = 0; i < std::int64_t(splits.size()); ++i) {
    if (splits[std::size_t(i)] != std::int32_t(split)) continue;
    ++pairs_;
    if (!blocks_.empty() && blocks_.back().first + blocks_.back().second == i && blocks_.back().second < kBlockPairs) {
      ++blocks_.back().second;
    } else {
      blocks_.emplace_back(i, 1);
    }
  }
  cached_ = pairs_ <= buffer_pairs_;
}

void BatchStream::start(int epoch, bool shuffle_pairs) {
  shuffle_ = shuffle_pairs;
  rng_ = Rng(Rng::derive(seed_, std::uint64_t(epoch)));
  std::vector<std::size_t> order(blocks_.size());
  std::iota(order.begin(), order.end(), 0);
  if (shuffle_ && !cached_) shuffle(order, rng_);
  // cut the block order into groups that fit the buffer
  groups_.clear();
  std::int64_t in_group = 0;
  for (const std::size_t b : order) {
    if (groups_.empty() || in_group + blocks_[b].second > buffer_pairs_) {
      groups_.emplace_back();
      in_group = 0;
    }
    groups_.back().push_back(b);
    in_group += blocks_[b].second;
  }
  // a batch never spans two groups
  batches_ = 0;
  for (const auto& g : groups_) {
    std::int64_t n = 0;
    for (const std::size_t b : g) n += blocks_[b].second;
    batches_ += (n + batch_size_ - 1) / batch_size_;
  }
  group_ = 0;
  cursor_ = 0;
  order_.clear();
  if (!groups_.empty()) load_group(0);
}

void BatchStream::load_group(std::size_t group) {
  if (!(cached_ && loaded_)) {
    const std::size_t pixels = std::size_t(height_) * width_;
    std::int64_t n = 0;
    for (const std::size_t b : groups_[group]) n += blocks_[b].second;
    depth_.resize(std::size_t(n) * pixels);
    desired_.resize(std::size_t(n) * 2);
    action_.resize(std::size_t(n) * 2);
    social_.resize(std::size_t(n) * 2);
    std::vector<data::Sample> samples;
    std::size_t row = 0;
    for (const std::size_t b : groups_[group]) {
      reader_.read_range(blocks_[b].first, blocks_[b].second, samples);
      for (const data::Sample& s : samples) {
        std::memcpy(&depth_[row * pixels], s.depth.data(), pixels * sizeof(float));
        std::memcpy(&desired_[2 * row], s.desired_force.data(), 2 * sizeof(float));
        std::memcpy(&action_[2 * row], s.action.data(), 2 * sizeof(float));
        std::memcpy(&social_[2 * row], s.social_force.data(), 2 * sizeof(float));
        ++row;
      }
    }
    loaded_ = true;
  }
  order_.resize(action_.size() / 2);
  std::iota(order_.begin(), order_.end(), 0);
  if (shuffle_) shuffle(order_, rng_);
  cursor_ = 0;
}

std::pair<std::size_t, std::int64_t> BatchStream::advance() {
  while (cursor_ == order_.size()) {
    if (group_ + 1 >= groups_.size()) return {cursor_, 0};
    load_group(++group_);
  }
  const std::int64_t b = std::min<std::int64_t>(batch_size_, std::int64_t(order_.size() - cursor_));
  const std::size_t first = cursor_;
  cursor_ += std::size_t(b);
  return {first, b};
}

void BatchStream::skip(std::int64_t count) {
  for (std::int64_t i = 0; i < count && advance().second > 0; ++i) {
  }
}

bool BatchStream::next(Batch& out) {
  const auto [first, b] = advance();
  if (b == 0) return false;
  const std::size_t pixels = std::size_t(height_) * width_;
  out.depth = torch::empty({b, 1, height_, width_});
  out.desired_force = torch::empty({b, 2});
  out.action = torch::empty({b, 2});
  out.social_force = torch::empty({b, 2});
  float* depth = out.depth.data_ptr<float>();
  float* desired = out.desired_force.data_ptr<float>();
  float* action = out.action.data_ptr<float>();
  float* social = out.social_force.data_ptr<float>();
  for (std::int64_t i = 0; i < b; ++i) {
    const std::size_t r = std::size_t(order_[first + std::size_t(i)]);
    std::memcpy(depth + i * std::int64_t(pixels), &depth_[r * pixels], pixels * sizeof(float));
    std::memcpy(desired + 2 * i, &desired_[2 * r], 2 * sizeof(float));
    std::memcpy(action + 2 * i, &action_[2 * r], 2 * sizeof(float));
    std::memcpy(social + 2 * i, &social_[2 * r], 2 * sizeof(float));
  }
  return true;
}

namespace {

std::string partial_suffix_removed(const std::string& path) {
  const std::string suffix = ".partial";
  if (path.size() > suffix.size() && path.compare(path.size() - suffix.size(), suffix.size(), suffix) == 0) {
    return path.substr(0, path.size() - suffix.size());
  }
  return path;
}

}  // namespace

data::DatasetReader open_complete_dataset(const std::string& path) {
  check_input_file(path, "the expert data set");
  data::DatasetReader reader(path);
  const auto complete = reader.attributes().find("complete");
  if (complete == reader.attributes().end() || complete->second != "true") {
    throw Error(path + ": an unfinished collection (the collector has not marked it complete); finish it with " +
                "`socnav collect --config <its config> --out " + partial_suffix_removed(path) +
                " --resume`, then train on " + partial_suffix_removed(path));
  }
  return reader;
}

std::string dataset_fingerprint(const data::DatasetReader& reader) {
  // FNV-1a, 64 bits
  std::uint64_t h = 0xcbf29ce484222325ull;
  auto mix = [&](const void* data, std::size_t bytes) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < bytes; ++i) h = (h ^ p[i]) * 0x100000001b3ull;
  };
  const std::int64_t size = reader.size();
  mix(&size, sizeof size);
  const data::DatasetShape shape = reader.shape();
  mix(&shape.height, sizeof shape.height);
  mix(&shape.width, sizeof shape.width);
  for (const auto& [key, value] : reader.attributes()) {
    mix(key.data(), key.size());
    mix(value.data(), value.size());
  }
  const data::DatasetReader::Columns c = reader.columns();
  auto mix_column = [&](const auto& v) { mix(v.data(), v.size() * sizeof(v[0])); };
  mix_column(c.desired_force), mix_column(c.social_force), mix_column(c.action), mix_column(c.velocity);
  mix_column(c.scenario), mix_column(c.episode), mix_column(c.step), mix_column(c.split);
  char text[17];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(h));
  return text;
}

}  // namespace socnav::learn
