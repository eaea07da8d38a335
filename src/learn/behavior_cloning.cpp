#include "socnav/learn/behavior_cloning.h"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "batch_stream.h"
#include "socnav/core/error.h"
#include "socnav/core/io.h"
#include "socnav/learn/checkpoint.h"

namespace socnav::learn {
namespace {

namespace fs = std::filesystem;

/// Per-batch losses of one pass.
struct PassLosses {
  std::vector<double> action, force, total;
  void add(double a, double f, double t) {
    action.push_back(a);
    force.push_back(f);
    total.push_back(t);
  }
};

LossStats stats(const std::vector<double>& v) {
  if (v.empty()) return {};
  double sum = 0, sum2 = 0;
  for (const double x : v) sum += x, sum2 += x * x;
  const double mean = sum / double(v.size());
  return {mean, std::sqrt(std::max(0.0, sum2 / double(v.size()) - mean * mean))};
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

struct Trainer {
  const BcConfig& config;
  Generator model;
  torch::optim::RMSprop optimizer;

  Trainer(const BcConfig& c, const GeneratorConfig& g)
      : config(c),
        model(g),
        optimizer(model->parameters(), torch::optim::RMSpropOptions(c.learning_rate).alpha(c.rmsprop_alpha).eps(1e-8)) {
  }

  /// One pass over `stream`; with `learn` the model is updated after every batch.
  PassLosses pass(BatchStream& stream, int epoch, bool learn) {
    PassLosses losses;
    stream.start(epoch, learn);
    model->train(learn);
    Batch b;
    while (stream.next(b)) {
      torch::AutoGradMode grad(learn);
      const GeneratorOutput out = model->forward(b.depth, b.desired_force);
      const torch::Tensor action = torch::mse_loss(out.action_mean, b.action);
      const torch::Tensor force = torch::mse_loss(out.social_force, b.social_force);
      const torch::Tensor total = config.action_weight * action + config.social_force_weight * force;
      if (learn) {
        optimizer.zero_grad();
        total.backward();
        optimizer.step();
      }
      losses.add(action.item<double>(), force.item<double>(), total.item<double>());
    }
    return losses;
  }

  void set_learning_rate(double lr) {
    for (auto& group : optimizer.param_groups()) static_cast<torch::optim::RMSpropOptions&>(group.options()).lr(lr);
  }
};

}  // namespace

double learning_rate_at(const BcConfig& c, int epoch) {
  return c.learning_rate * std::pow(c.decay_factor, double(epoch / c.decay_every_epochs));
}

void write_metrics_csv(const std::string& path, const std::vector<EpochMetrics>& history) {
  std::ostringstream out;
  out << "epoch,learning_rate,train_action_mean,train_action_std,train_social_force_mean,train_social_force_std,"
         "train_total_mean,train_total_std,eval_action_mean,eval_action_std,eval_social_force_mean,"
         "eval_social_force_std,eval_total_mean,eval_total_std,seconds\n";
  out.precision(9);
  for (const EpochMetrics& m : history) {
    const std::vector<double> r = to_row(m);
    for (std::size_t i = 0; i < r.size(); ++i) out << (i ? "," : "") << r[i];
    out << "\n";
  }
  write_file_atomically(path, out.str());
}

namespace {

/// One training run: the data, the trainer and where things go.
struct Run {
  const BcConfig& config;
  const std::string data_path, out_dir, last, best;
  const data::DatasetReader reader;
  const std::string fingerprint;
  Trainer trainer;
  BatchStream train, eval;
  BcSummary summary;

  Run(const BcConfig& c, const std::string& data, const std::string& out)
      : config(c),
        data_path(data),
        out_dir(out),
        last(out + "/last.pt"),
        best(out + "/best.pt"),
        reader(data),
        fingerprint(dataset_fingerprint(reader)),
        trainer(c, sized_for(c.model, reader)),
        train(reader, data::Split::Train, c.batch_size, c.shuffle_buffer, c.seed),
        eval(reader, data::Split::Eval, c.batch_size, c.shuffle_buffer, c.seed) {
    if (train.size() == 0) throw Error(data_path + ": has no training pairs");
    summary.train_pairs = train.size();
    summary.eval_pairs = eval.size();
  }

  static GeneratorConfig sized_for(GeneratorConfig g, const data::DatasetReader& reader) {
    g.height_px = reader.shape().height;
    g.width_px = reader.shape().width;
    return g;
  }

  /// The epoch to start from: 0, or where `last.pt` stopped (after checking it is this run's).
  int restore(bool resume) {
    if (!resume) {
      if (fs::exists(last)) {
        throw Error(out_dir + " already holds a run (last.pt): add --resume to continue it, or choose another --out");
      }
      return 0;
    }
    const CheckpointMeta meta = load_checkpoint(last, trainer.model, &trainer.optimizer);
    if (meta.config != config.source) throw Error(last + ": was trained with another configuration; cannot resume");
    if (meta.data_fingerprint != fingerprint) {
      throw Error(last + ": was trained on another data set (fingerprint " + meta.data_fingerprint + ", " + data_path +
                  " has " + fingerprint + "); cannot resume");
    }
    for (const auto& row : meta.history) summary.history.push_back(from_row(row));
    summary.best_epoch = int(meta.best_epoch);
    summary.best_eval_total = meta.best_eval;
    return int(meta.epoch);
  }

  /// Trains one epoch and measures both splits; adds the time spent training to `train_seconds`.
  EpochMetrics epoch(int index, double& train_seconds) {
    const auto t0 = std::chrono::steady_clock::now();
    trainer.set_learning_rate(learning_rate_at(config, index));
    const PassLosses tl = trainer.pass(train, index, true);
    train_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const PassLosses el = trainer.pass(eval, 0, false);
    EpochMetrics m;
    m.epoch = index + 1;
    m.learning_rate = learning_rate_at(config, index);
    m.train_action = stats(tl.action), m.train_social_force = stats(tl.force), m.train_total = stats(tl.total);
    m.eval_action = stats(el.action), m.eval_social_force = stats(el.force), m.eval_total = stats(el.total);
    m.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return m;
  }

  /// Records the epoch: best.pt when the held-out loss improved (the training loss when
  /// nothing is held out), epoch_NNNN.pt when due, last.pt and metrics.csv always.
  void save(const EpochMetrics& m) {
    summary.history.push_back(m);
    const double score = eval.size() > 0 ? m.eval_total.mean : m.train_total.mean;
    const bool improved = summary.best_epoch == 0 || score < summary.best_eval_total;
    if (improved) summary.best_epoch = m.epoch, summary.best_eval_total = score;
    CheckpointMeta meta;
    meta.epoch = m.epoch;
    meta.config = config.source;
    meta.data_fingerprint = fingerprint;
    meta.best_epoch = summary.best_epoch;
    meta.best_eval = summary.best_eval_total;
    for (const EpochMetrics& h : summary.history) meta.history.push_back(to_row(h));
    if (improved) save_checkpoint(best, trainer.model, nullptr, meta);
    if (m.epoch % config.checkpoint_every_epochs == 0) {
      char name[32];
      std::snprintf(name, sizeof name, "/epoch_%04d.pt", m.epoch);
      save_checkpoint(out_dir + name, trainer.model, &trainer.optimizer, meta);
    }
    save_checkpoint(last, trainer.model, &trainer.optimizer, meta);
    write_metrics_csv(out_dir + "/metrics.csv", summary.history);
  }
};

}  // namespace

BcSummary train_bc(const BcConfig& config, const std::string& data_path, const std::string& out_dir,
                   const BcOptions& options) {
  torch::set_num_threads(config.threads);
  torch::manual_seed(config.seed);
  Run run(config, data_path, out_dir);
  const int start = run.restore(options.resume);
  write_file_atomically(out_dir + "/config.yaml", config.source);
  double train_seconds = 0;
  std::int64_t trained = 0;
  for (int epoch = start; epoch < config.epochs; ++epoch) {
    run.save(run.epoch(epoch, train_seconds));
    trained += run.train.size();
    if (options.on_epoch) options.on_epoch(run.summary.history);
    if (options.should_stop && options.should_stop() && epoch + 1 < config.epochs) break;
  }
  BcSummary& summary = run.summary;
  summary.complete = !summary.history.empty() && summary.history.back().epoch >= config.epochs;
  summary.train_samples_per_s = train_seconds > 0 ? double(trained) / train_seconds : 0.0;
  return summary;
}

BcConfig load_bc_config(const std::string& path) {
  const ConfigNode n = ConfigNode::load_file(path);
  BcConfig c;
  c.source = read_file(path);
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
  c.checkpoint_every_epochs = int(n.integer("checkpoint_every_epochs", 1, 100000));
  c.shuffle_buffer = int(n.integer("shuffle_buffer", 64, 100000000));
  n.reject_unknown_keys();
  return c;
}

}  // namespace socnav::learn
