#pragma once
// Batches of one split of the expert data set, streamed from the HDF5 file: contiguous
// blocks of pairs are read, shuffled together within a buffer, and served as tensors.
// A split that fits the buffer is read once and kept. The order depends only on the
// seed and the epoch.

#include <torch/torch.h>

#include <cstdint>
#include <vector>

#include "socnav/core/rng.h"
#include "socnav/data/dataset.h"

namespace socnav::learn {

struct Batch {
  torch::Tensor depth;          // B x 1 x H x W, metres
  torch::Tensor desired_force;  // B x 2
  torch::Tensor action;         // B x 2
  torch::Tensor social_force;   // B x 2
};

class BatchStream {
 public:
  BatchStream(const data::DatasetReader& reader, data::Split split, int batch_size, int buffer_pairs,
              std::uint64_t seed);

  std::int64_t size() const { return pairs_; }
  /// Starts a pass; without `shuffle` pairs come in file order (for evaluation).
  void start(int epoch, bool shuffle);
  /// The next batch, or false at the end of the pass.
  bool next(Batch& out);
  /// Passes over the next `count` batches without building them (resuming mid-epoch).
  void skip(std::int64_t count);
  /// Batches in the pass that `start` began.
  std::int64_t batches() const { return batches_; }

 private:
  void load_group(std::size_t group);
  /// Moves to the next batch: its first position in `order_` and its size (0 at the end).
  std::pair<std::size_t, std::int64_t> advance();

  const data::DatasetReader& reader_;
  int batch_size_, height_, width_;
  std::uint64_t seed_;
  std::int64_t pairs_ = 0;
  std::int64_t buffer_pairs_;
  // contiguous runs of the split's pairs: (first, count)
  std::vector<std::pair<std::int64_t, std::int64_t>> blocks_;
  std::vector<std::vector<std::size_t>> groups_;  // block indices per group, this pass
  std::size_t group_ = 0;
  std::int64_t batches_ = 0;
  bool shuffle_ = false;
  Rng rng_{0};
  // the loaded group, as flat arrays, and the order to serve it in
  std::vector<float> depth_, desired_, action_, social_;
  std::vector<std::int64_t> order_;
  std::size_t cursor_ = 0;
  bool cached_ = false, loaded_ = false;
};

/// The data set at `path`, refused with a message saying how to finish it unless its
/// collection finished.
data::DatasetReader open_complete_dataset(const std::string& path);

/// A fingerprint of a data set (shape, provenance and every label column), to tie a
/// checkpoint to the data it was trained on.
std::string dataset_fingerprint(const data::DatasetReader& reader);

}  // namespace socnav::learn
