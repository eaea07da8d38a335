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

BcSummary train_bc(const BcConfig& config, const std::string& data_path, const std::string& out_dir,
                   const BcOptions& options) {
  torch::set_num_threads(config.threads);
  torch::manual_seed(config.seed);
  const data::DatasetReader reader(data_path);
  GeneratorConfig g = config.model;
  g.height_px = reader.shape().height;
  g.width_px = reader.shape().width;
  Trainer trainer(config, g);
  const std::string fingerprint = dataset_fingerprint(reader);
  const std::string last = out_dir + "/last.pt", best = out_dir + "/best.pt";

  BcSummary summary;
  int start = 0;
  if (options.resume) {
    const CheckpointMeta meta = load_checkpoint(last, trainer.model, &trainer.optimizer);
    if (meta.config != config.source) throw Error(last + ": was trained with another configuration; cannot resume");
    if (meta.data_fingerprint != fingerprint) {
      throw Error(last + ": was trained on another data set (fingerprint " + meta.data_fingerprint + ", " + data_path +
                  " has " + fingerprint + "); cannot resume");
    }
    start = int(meta.epoch);
    for (const auto& row : meta.history) summary.history.push_back(from_row(row));
    summary.best_epoch = int(meta.best_epoch);
    summary.best_eval_total = meta.best_eval;
  } else if (fs::exists(last)) {
    throw Error(out_dir + " already holds a run (last.pt): add --resume to continue it, or choose another --out");
  }
  write_file_atomically(out_dir + "/config.yaml", config.source);

  BatchStream train(reader, data::Split::Train, config.batch_size, config.shuffle_buffer, config.seed);
  BatchStream eval(reader, data::Split::Eval, config.batch_size, config.shuffle_buffer, config.seed);
  if (train.size() == 0) throw Error(data_path + ": has no training pairs");
  summary.train_pairs = train.size();
  summary.eval_pairs = eval.size();

  double train_seconds = 0;
  std::int64_t trained = 0;
  for (int epoch = start; epoch < config.epochs; ++epoch) {
    const auto t0 = std::chrono::steady_clock::now();
    trainer.set_learning_rate(learning_rate_at(config, epoch));
    const PassLosses tl = trainer.pass(train, epoch, true);
    const double t_train = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const PassLosses el = trainer.pass(eval, 0, false);
    EpochMetrics m;
    m.epoch = epoch + 1;
    m.learning_rate = learning_rate_at(config, epoch);
    m.train_action = stats(tl.action), m.train_social_force = stats(tl.force), m.train_total = stats(tl.total);
    m.eval_action = stats(el.action), m.eval_social_force = stats(el.force), m.eval_total = stats(el.total);
    m.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    summary.history.push_back(m);
    train_seconds += t_train;
    trained += train.size();

    // the held-out loss picks the best model; without a held-out split, the training loss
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
    if (options.on_epoch) options.on_epoch(summary.history);
    if (options.should_stop && options.should_stop() && m.epoch < config.epochs) break;
  }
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
