#pragma once
/// @file
/// Behavior cloning of the generator from the expert data set (the paper's Sec. III-A):
/// RMSprop, a step learning-rate schedule, a weighted sum of the action and social-force
/// losses. Streams batches from the HDF5 file, reports per-epoch losses of both tasks on
/// the training and held-out splits, saves checkpoints atomically, and resumes an
/// interrupted run exactly where it stopped, even in the middle of an epoch.
///
/// Parallelism follows chunked_gradient.h: LibTorch runs on one thread and `threads`
/// workers share each batch in chunks of `chunk_size`, so a run gives the same parameters
/// bit for bit with any thread count (and may be resumed with another one).

#include <cstddef>
#include <cstdint>
#include <deque>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "socnav/learn/generator_config.h"

namespace socnav::learn {

struct BcConfig {
  GeneratorConfig model;
  double learning_rate = 1e-4;
  /// RMSprop's smoothing constant (LibTorch's default 0.99; Keras uses 0.9).
  double rmsprop_alpha = 0.99;
  /// The learning rate is multiplied by `decay_factor` every `decay_every_epochs` epochs.
  int decay_every_epochs = 20;
  double decay_factor = 0.9;
  /// loss = action_weight * action MSE + social_force_weight * social-force MSE
  double action_weight = 1.0;
  double social_force_weight = 1.0;
  int epochs = 200;
  int batch_size = 64;
  std::uint64_t seed = 1;
  /// Worker threads sharing each batch; the result does not depend on it.
  int threads = 2;
  /// Samples per chunk of a batch (a unit of work of one worker); changes the rounding.
  int chunk_size = 32;
  int checkpoint_every_epochs = 20;
  /// Pairs shuffled together; a split that fits is read once and kept in memory.
  int shuffle_buffer = 16384;
  /// The YAML text the config came from (kept in checkpoints); empty: bc_config_yaml().
  std::string source;
};

/// Reads configs/train/bc_*.yaml; errors name the file and key.
BcConfig load_bc_config(const std::string& path);
/// The same from YAML text; `origin` names it in errors.
BcConfig parse_bc_config(const std::string& text, const std::string& origin);
/// The config as YAML that parse_bc_config reads back to equal values.
std::string bc_config_yaml(const BcConfig& config);

/// Throws socnav::Error unless the run in `checkpoint`, made with the config text
/// `run_config` (it has done `epochs_done` whole epochs, and `mid_epoch` when it stopped
/// inside the next), can go on with `given_config`. The YAML data is compared, not the
/// texts, so that no key escapes; `threads` and `checkpoint_every_epochs` may change,
/// `epochs` (`given_epochs`) may grow. The message names the first differing key.
void check_resumable(const std::string& checkpoint, const std::string& run_config, const std::string& given_config,
                     int given_epochs, int epochs_done, bool mid_epoch);

/// The learning rate in `epoch` (0-based): learning_rate * decay_factor^floor(epoch / decay_every_epochs).
double learning_rate_at(const BcConfig& config, int epoch);

/// Mean and standard deviation over an epoch's batches; NaN for a split with no pairs.
struct LossStats {
  double mean = 0.0;
  double std = 0.0;
};

struct EpochMetrics {
  int epoch = 0;  ///< 1-based: the number of epochs done
  double learning_rate = 0.0;
  LossStats train_action, train_social_force, train_total;
  LossStats eval_action, eval_social_force, eval_total;
  double seconds = 0.0;
};

/// Where a run stands, reported while it trains.
struct BcProgress {
  int epoch = 0;  ///< 1-based: the epoch in progress
  int epochs = 0;
  std::int64_t batch = 0;  ///< training batches done in this epoch
  std::int64_t batches = 0;
  /// Training throughput over the last few batches (0 before the first).
  double samples_per_s = 0.0;
  /// Estimated from that throughput (and the last held-out pass).
  double seconds_left = 0.0;
};

/// What a run starts from, reported before the first batch.
struct BcStart {
  std::int64_t train_pairs = 0, eval_pairs = 0;
  int epochs_done = 0;            ///< whole epochs done by a resumed run
  std::int64_t batches_done = 0;  ///< training batches done in the next epoch
};

struct BcOptions {
  /// Continue the run in the folder (its last.pt).
  bool resume = false;
  /// Remove the run files in the folder and start over.
  bool force = false;
  std::function<void(const BcStart&)> on_start;
  /// Called after every training batch.
  std::function<void(const BcProgress&)> on_batch;
  /// Called after every epoch with the whole history so far.
  std::function<void(const std::vector<EpochMetrics>&, const BcProgress&)> on_epoch;
  /// Polled after every training batch; true stops the run after saving last.pt, from
  /// which `resume` goes on exactly as if it had not stopped.
  std::function<bool()> should_stop;
};

struct BcSummary {
  bool complete = false;
  std::vector<EpochMetrics> history;
  int best_epoch = 0;
  /// The held-out total loss of best_epoch, or its training total when nothing is held out.
  double best_eval_total = 0.0;
  std::int64_t train_pairs = 0, eval_pairs = 0;
  /// Training throughput over this run's batches.
  double train_samples_per_s = 0.0;
  /// Where an incomplete run stopped: whole epochs, then batches of the next.
  int stopped_epochs = 0;
  std::int64_t stopped_batch = 0, batches_per_epoch = 0;
};

/// The files a run writes into its folder, besides epoch_NNNN.pt.
inline const std::vector<std::string>& bc_run_files() {
  static const std::vector<std::string> files{"config.yaml", "metrics.csv", "best.pt", "last.pt", "losses.png"};
  return files;
}

/// Trains into `out_dir`: metrics.csv, last.pt (every epoch, and where a run stopped),
/// best.pt (lowest held-out loss; the training loss when nothing is held out),
/// epoch_NNNN.pt (every checkpoint_every_epochs), config.yaml. Locks the folder for the
/// run; refuses a folder that holds run files unless `resume` or `force`; refuses a data
/// set whose collection was not finished.
BcSummary train_bc(const BcConfig& config, const std::string& data_path, const std::string& out_dir,
                   const BcOptions& options = {});

/// Writes the history as CSV (atomically); a held-out loss of a run with nothing held out
/// is an empty field.
void write_metrics_csv(const std::string& path, const std::vector<EpochMetrics>& history);

/// Throughput over the last `window` batches, for a time-left estimate that a slow start
/// (kernel set-up, the first read of the data) does not skew.
class ThroughputMeter {
 public:
  explicit ThroughputMeter(std::size_t window = 32) : window_(window) {}
  void add(std::int64_t samples, double seconds);
  /// 0 before the first batch.
  double samples_per_s() const;

 private:
  std::size_t window_;
  std::deque<std::pair<std::int64_t, double>> recent_;
};

}  // namespace socnav::learn
