#include "socnav/learn/behavior_cloning.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <optional>
#include <sstream>
#include <tuple>

#include "batch_stream.h"
#include "socnav/core/clock.h"
#include "socnav/core/csv.h"
#include "socnav/core/error.h"
#include "socnav/core/io.h"
#include "socnav/core/output.h"
#include "socnav/learn/checkpoint.h"
#include "socnav/learn/chunked_gradient.h"

namespace socnav::learn {
namespace {

namespace fs = std::filesystem;
using Clock = SteadyClock;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// Per-batch losses of one pass: rows of (action, social force, total).
using PassLosses = std::vector<std::vector<double>>;

LossStats stats(const PassLosses& rows, std::size_t column) {
  if (rows.empty()) return {kNaN, kNaN};
  double sum = 0, sum2 = 0;
  for (const auto& r : rows) sum += r[column], sum2 += r[column] * r[column];
  const double mean = sum / double(rows.size());
  return {mean, std::sqrt(std::max(0.0, sum2 / double(rows.size()) - mean * mean))};
}

// a history row: epoch, lr, then mean and std of the six losses, then seconds
std::vector<double> to_row(const EpochMetrics& m) {
  std::vector<double> r{double(m.epoch), m.learning_rate};
  for (const LossStats* s :
       {&m.train_action, &m.train_social_force, &m.train_total, &m.eval_action, &m.eval_social_force, &m.eval_total}) {
    r.push_back(s->mean);
    r.push_back(s->std);
  }
  r.push_back(m.seconds);
  return r;
}

EpochMetrics from_row(const std::vector<double>& r) {
  EpochMetrics m;
  m.epoch = int(r.at(0));
  m.learning_rate = r.at(1);
  LossStats* s[] = {&m.train_action, &m.train_social_force, &m.train_total,
                    &m.eval_action,  &m.eval_social_force,  &m.eval_total};
  for (int i = 0; i < 6; ++i) *s[i] = {r.at(2 + 2 * i), r.at(3 + 2 * i)};
  m.seconds = r.at(14);
  return m;
}

bool all_finite(const std::vector<double>& v) {
  return std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
}

/// The model, its optimizer, and the workers that share each batch.
struct Trainer {
  const BcConfig& config;
  Generator model;
  torch::optim::RMSprop optimizer;
  ChunkedGradient gradient;

  Trainer(const BcConfig& c, const GeneratorConfig& g)
      : config(c),
        model(g),
        optimizer(model->parameters(), torch::optim::RMSpropOptions(c.learning_rate).alpha(c.rmsprop_alpha).eps(1e-8)),
        gradient(model.ptr(), c.threads, c.chunk_size) {}

  /// One batch: its losses (action, social force, total); with `learn` the model is updated.
  std::vector<double> batch(const Batch& b, bool learn) {
    model->train(learn);
    const ChunkedGradient::ChunkLoss loss = [&](torch::nn::Module& replica, std::int64_t first, std::int64_t n) {
      auto& g = dynamic_cast<GeneratorImpl&>(replica);
      const GeneratorOutput out = g.forward(b.depth.narrow(0, first, n), b.desired_force.narrow(0, first, n));
      const torch::Tensor action = torch::mse_loss(out.action_mean, b.action.narrow(0, first, n));
      const torch::Tensor force = torch::mse_loss(out.social_force, b.social_force.narrow(0, first, n));
      const torch::Tensor total = config.action_weight * action + config.social_force_weight * force;
      return std::vector<torch::Tensor>{total, action, force};
    };
    const std::int64_t n = b.action.size(0);
    const std::vector<double> v = learn ? gradient.backward(n, loss) : gradient.evaluate(n, loss);
    if (learn) optimizer.step();
    return {v[1], v[2], v[0]};
  }

  void set_learning_rate(double lr) {
    for (auto& group : optimizer.param_groups()) static_cast<torch::optim::RMSpropOptions&>(group.options()).lr(lr);
  }
};

/// Shortest text that reads back as `v`.
std::string number_text(double v) {
  char text[32];
  for (int precision = 6; precision <= 17; ++precision) {
    std::snprintf(text, sizeof text, "%.*g", precision, v);
    if (std::strtod(text, nullptr) == v) break;
  }
  return text;
}

std::vector<std::string> run_files_in(const std::string& dir) {
  std::vector<std::string> found;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return found;
  for (const fs::directory_entry& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    const bool epoch_file = name.rfind("epoch_", 0) == 0 && e.path().extension() == ".pt";
    bool run_file = epoch_file;
    for (const std::string& f : bc_run_files()) run_file = run_file || name == f;
    if (run_file) found.push_back(e.path().string());
  }
  return found;
}

/// One training run: the data, the trainer and where things go.

struct Run {
  const BcConfig& config;
  const std::string text;  // the config as stored with the run
  const std::string data_path, out_dir, last, best;
  const data::DatasetReader reader;
  const std::string fingerprint;
  Trainer trainer;
  BatchStream train, eval;
  BcSummary summary;
  ThroughputMeter meter;
  std::optional<double> eval_seconds;  // of the last held-out pass
  double train_seconds = 0;
  std::int64_t trained = 0;

  Run(const BcConfig& c, const std::string& data, const std::string& out)
      : config(c),
        text(c.source.empty() ? bc_config_yaml(c) : c.source),
        data_path(data),
        out_dir(out),
        last(out + "/last.pt"),
        best(out + "/best.pt"),
        reader(open_complete_dataset(data)),
        fingerprint(dataset_fingerprint(reader)),
        trainer(c, sized_for(c.model, reader, data)),
        train(reader, data::Split::Train, c.batch_size, c.shuffle_buffer, c.seed),
        eval(reader, data::Split::Eval, c.batch_size, c.shuffle_buffer, c.seed) {
    if (train.size() == 0) throw Error(data_path + ": has no training pairs");
    summary.train_pairs = train.size();
    summary.eval_pairs = eval.size();
  }

  /// The generator for the data set's frames: their size, and depth scaled by the far
  /// limit of the camera that recorded them.
  static GeneratorConfig sized_for(GeneratorConfig g, const data::DatasetReader& reader, const std::string& path) {
    g.height_px = reader.shape().height;
    g.width_px = reader.shape().width;
    if (const double far = data::recorded_far_m(reader.attributes(), path); far > 0) g.max_depth_m = far;
    return g;
  }

  /// Where `last.pt` stopped, after checking it is this run's: whole epochs done, and the
  /// losses of the batches done in the next.
  int restore(PassLosses& partial) {
    const CheckpointMeta meta = load_checkpoint(last, trainer.model, &trainer.optimizer);
    check_resumable(last, meta.config, text, config.epochs, int(meta.epoch), meta.batch > 0);
    if (meta.data_fingerprint != fingerprint) {
      throw Error(last + ": was trained on another data set (fingerprint " + meta.data_fingerprint + ", " + data_path +
                  " has " + fingerprint + "); cannot resume");
    }
    for (const auto& row : meta.history) summary.history.push_back(from_row(row));
    summary.best_epoch = int(meta.best_epoch);
    summary.best_eval_total = meta.best_eval;
    partial = meta.partial;
    return int(meta.epoch);
  }

  BcProgress progress(int index, std::int64_t batch) const {
    BcProgress p;
    p.epoch = index + 1;
    p.epochs = config.epochs;
    p.batch = batch;
    p.batches = train.batches();
    p.samples_per_s = meter.samples_per_s();
    if (p.samples_per_s > 0) {
      const double left_this_epoch = double(train.size()) * double(p.batches - batch) / double(p.batches);
      const double samples_left = left_this_epoch + double(train.size()) * double(config.epochs - p.epoch);
      // a held-out pass is a forward pass only, about a third of a training step
      const double eval_pass = eval_seconds ? *eval_seconds : double(eval.size()) / (3 * p.samples_per_s);
      p.seconds_left = samples_left / p.samples_per_s + eval_pass * double(config.epochs - index);
    }
    return p;
  }

  /// Trains epoch `index` on from batch `losses.size()` (a resumed epoch); false when
  /// stopped on request before its last batch.
  bool train_epoch(int index, PassLosses& losses, const BcOptions& o) {
    trainer.set_learning_rate(learning_rate_at(config, index));
    train.start(index, true);
    train.skip(std::int64_t(losses.size()));
    Batch b;
    auto t0 = Clock::now();
    while (train.next(b)) {
      losses.push_back(trainer.batch(b, true));
      if (!all_finite(losses.back())) throw diverged(index, std::int64_t(losses.size()), "its loss");
      const double s = seconds_since(t0);
      t0 = Clock::now();
      meter.add(b.action.size(0), s);
      train_seconds += s;
      trained += b.action.size(0);
      const std::int64_t done = std::int64_t(losses.size());
      if (o.on_batch) o.on_batch(progress(index, done));
      if (done < train.batches() && o.should_stop && o.should_stop()) return false;
    }
    return true;
  }

  EpochMetrics evaluate(int index, const PassLosses& tl, Clock::time_point t0) {
    const auto e0 = Clock::now();
    PassLosses el;
    eval.start(0, false);
    Batch b;
    while (eval.next(b)) {
      el.push_back(trainer.batch(b, false));
      if (!all_finite(el.back())) throw diverged(index, train.batches(), "the held-out loss");
    }
    eval_seconds = seconds_since(e0);
    EpochMetrics m;
    m.epoch = index + 1;
    m.learning_rate = learning_rate_at(config, index);
    m.train_action = stats(tl, 0), m.train_social_force = stats(tl, 1), m.train_total = stats(tl, 2);
    m.eval_action = stats(el, 0), m.eval_social_force = stats(el, 1), m.eval_total = stats(el, 2);
    m.seconds = seconds_since(t0);
    return m;
  }

  CheckpointMeta meta(int epochs_done) const {
    CheckpointMeta meta;
    meta.epoch = epochs_done;
    meta.config = text;
    meta.data_fingerprint = fingerprint;
    meta.platform = data::recorded_platform(reader.attributes());
    const auto sensors = reader.attributes().find("sensor_config");
    if (sensors != reader.attributes().end()) meta.sensor_config = sensors->second;
    meta.best_epoch = summary.best_epoch;
    meta.best_eval = summary.best_eval_total;
    for (const EpochMetrics& h : summary.history) meta.history.push_back(to_row(h));
    return meta;
  }

  /// A training whose loss or weights are no longer finite: stopped, with what to change,
  /// before any checkpoint takes the weights (last.pt keeps the last finite epoch).
  Error diverged(int index, std::int64_t batch, const std::string& what) const {
    const int kept = summary.history.empty() ? 0 : summary.history.back().epoch;
    return Error("train-bc: the training diverged in epoch " + std::to_string(index + 1) + ", batch " +
                 std::to_string(batch) + ": " + what + " is not finite (NaN or inf); lower optimizer.learning_rate (" +
                 number_text(learning_rate_at(config, index)) + ") and train again; " +
                 (kept > 0 ? last + " keeps epoch " + std::to_string(kept) : "no checkpoint was written"));
  }

  void require_finite_weights(int index, std::int64_t batch) const {
    for (const torch::Tensor& p : trainer.model->parameters()) {
      if (!torch::isfinite(p).all().item<bool>()) throw diverged(index, batch, "a weight");
    }
  }

  /// Records the epoch: best.pt when the held-out loss improved (the training loss when
  /// nothing is held out), epoch_NNNN.pt when due, last.pt and metrics.csv always.
  void save(const EpochMetrics& m) {
    require_finite_weights(m.epoch - 1, train.batches());
    summary.history.push_back(m);
    const double score = eval.size() > 0 ? m.eval_total.mean : m.train_total.mean;
    const bool improved = summary.best_epoch == 0 || score < summary.best_eval_total;
    if (improved) summary.best_epoch = m.epoch, summary.best_eval_total = score;
    const CheckpointMeta done = meta(m.epoch);
    if (improved) save_checkpoint(best, trainer.model, nullptr, done);
    if (m.epoch % config.checkpoint_every_epochs == 0) {
      char name[32];
      std::snprintf(name, sizeof name, "/epoch_%04d.pt", m.epoch);
      save_checkpoint(out_dir + name, trainer.model, &trainer.optimizer, done);
    }
    save_checkpoint(last, trainer.model, &trainer.optimizer, done);
    write_metrics_csv(out_dir + "/metrics.csv", summary.history);
  }

  /// last.pt of a run stopped inside epoch `index`, with what resuming needs.
  void save_stopped(int index, const PassLosses& losses) {
    require_finite_weights(index, std::int64_t(losses.size()));
    CheckpointMeta stopped = meta(index);
    stopped.batch = std::int64_t(losses.size());
    stopped.partial = losses;
    save_checkpoint(last, trainer.model, &trainer.optimizer, stopped);
    summary.stopped_epochs = index;
    summary.stopped_batch = stopped.batch;
  }
};

}  // namespace

double learning_rate_at(const BcConfig& c, int epoch) {
  return c.learning_rate * std::pow(c.decay_factor, double(epoch / c.decay_every_epochs));
}

void ThroughputMeter::add(std::int64_t samples, double seconds) {
  recent_.emplace_back(samples, seconds);
  if (recent_.size() > window_) recent_.pop_front();
}

double ThroughputMeter::samples_per_s() const {
  // summed afresh each time: running sums would drift over a long run
  std::int64_t samples = 0;
  double seconds = 0;
  for (const auto& [n, s] : recent_) samples += n, seconds += s;
  return seconds > 0 ? double(samples) / seconds : 0.0;
}

void write_metrics_csv(const std::string& path, const std::vector<EpochMetrics>& history) {
  std::vector<std::vector<double>> rows;
  for (const EpochMetrics& m : history) rows.push_back(to_row(m));
  write_numbers_csv(
      path,
      {"epoch", "learning_rate", "train_action_mean", "train_action_std", "train_social_force_mean",
       "train_social_force_std", "train_total_mean", "train_total_std", "eval_action_mean", "eval_action_std",
       "eval_social_force_mean", "eval_social_force_std", "eval_total_mean", "eval_total_std", "seconds"},
      rows);
}

BcSummary train_bc(const BcConfig& config, const std::string& data_path, const std::string& out_dir,
                   const BcOptions& options) {
  use_single_threaded_kernels();
  torch::manual_seed(config.seed);
  const OutputLock lock = open_run_folder(out_dir, run_files_in, options.resume, options.force);
  Run run(config, data_path, out_dir);
  PassLosses losses;
  const int start = options.resume ? run.restore(losses) : 0;
  write_file_atomically(out_dir + "/config.yaml", run.text);
  if (options.on_start) options.on_start({run.train.size(), run.eval.size(), start, std::int64_t(losses.size())});
  BcSummary& summary = run.summary;
  for (int epoch = start; epoch < config.epochs; ++epoch, losses.clear()) {
    const auto t0 = Clock::now();
    if (!run.train_epoch(epoch, losses, options)) {
      run.save_stopped(epoch, losses);
      break;
    }
    run.save(run.evaluate(epoch, losses, t0));
    if (options.on_epoch) options.on_epoch(summary.history, run.progress(epoch + 1, 0));
    if (options.should_stop && options.should_stop() && epoch + 1 < config.epochs) {
      summary.stopped_epochs = epoch + 1;
      break;
    }
  }
  summary.complete = !summary.history.empty() && summary.history.back().epoch >= config.epochs;
  summary.batches_per_epoch = run.train.batches();
  summary.train_samples_per_s = run.train_seconds > 0 ? double(run.trained) / run.train_seconds : 0.0;
  return summary;
}

BcConfig parse_bc_config(const std::string& text, const std::string& origin) {
  const ConfigNode n = ConfigNode::parse(text, origin);
  BcConfig c;
  c.source = text;
  c.model = parse_generator_config(n.child("model"));
  const ConfigNode opt = n.child("optimizer");
  c.learning_rate = opt.number("learning_rate", 1e-9, 1.0);
  c.rmsprop_alpha = opt.number("rmsprop_alpha", 0.0, 1.0);
  c.decay_every_epochs = int(opt.integer("decay_every_epochs", 1, 100000));
  c.decay_factor = opt.number("decay_factor", 0.0, 1.0);
  opt.reject_unknown_keys();
  const ConfigNode loss = n.child("loss");
  c.action_weight = loss.number("action_weight", 0.0, 1e6);
  c.social_force_weight = loss.number("social_force_weight", 0.0, 1e6);
  if (c.action_weight + c.social_force_weight <= 0) loss.fail("action_weight", "and social_force_weight are both 0");
  loss.reject_unknown_keys();
  c.epochs = int(n.integer("epochs", 1, 100000));
  c.batch_size = int(n.integer("batch_size", 1, 100000));
  c.seed = std::uint64_t(n.integer("seed", 0, std::int64_t(1) << 62));
  c.threads = int(n.integer("threads", 1, 256));
  c.chunk_size = int(n.integer("chunk_size", 1, 100000, c.chunk_size));
  c.checkpoint_every_epochs = int(n.integer("checkpoint_every_epochs", 1, 100000));
  c.shuffle_buffer = int(n.integer("shuffle_buffer", 64, 100000000));
  n.reject_unknown_keys();
  return c;
}

BcConfig load_bc_config(const std::string& path) {
  check_input_file(path, "a training config");
  return parse_bc_config(read_file(path), path);
}

std::string bc_config_yaml(const BcConfig& c) {
  std::ostringstream y;
  y << "model:\n  stem_channels: " << c.model.stem_channels << "\n  stream_channels: " << c.model.stream_channels
    << "\n  hidden: " << c.model.hidden << "\n  initial_log_std: " << number_text(c.model.initial_log_std)
    << "\noptimizer:\n  learning_rate: " << number_text(c.learning_rate)
    << "\n  rmsprop_alpha: " << number_text(c.rmsprop_alpha) << "\n  decay_every_epochs: " << c.decay_every_epochs
    << "\n  decay_factor: " << number_text(c.decay_factor)
    << "\nloss:\n  action_weight: " << number_text(c.action_weight)
    << "\n  social_force_weight: " << number_text(c.social_force_weight) << "\nepochs: " << c.epochs
    << "\nbatch_size: " << c.batch_size << "\nseed: " << c.seed << "\nthreads: " << c.threads
    << "\nchunk_size: " << c.chunk_size << "\ncheckpoint_every_epochs: " << c.checkpoint_every_epochs
    << "\nshuffle_buffer: " << c.shuffle_buffer << "\n";
  return y.str();
}

void check_resumable(const std::string& checkpoint, const std::string& run_config, const std::string& given_config,
                     int given_epochs, int epochs_done, bool mid_epoch) {
  require_resumable_config(checkpoint, run_config, given_config, {"epochs", "threads", "checkpoint_every_epochs"});
  const int needed = epochs_done + (mid_epoch ? 1 : 0);
  if (given_epochs < needed) {
    throw Error(checkpoint + ": cannot resume: epochs is " + std::to_string(given_epochs) +
                " in the given config, but the run " +
                (mid_epoch ? "is in epoch " + std::to_string(needed) : "has done " + std::to_string(epochs_done)) +
                " already");
  }
}

}  // namespace socnav::learn
