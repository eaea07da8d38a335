#include "socnav/learn/critic.h"

#include "batch_stream.h"
#include "socnav/core/error.h"

namespace socnav::learn {

CriticConfig parse_critic_config(const ConfigNode& n, CriticConfig c) {
  c.network = parse_score_network_config(n, c.network);
  c.learning_rate = n.number("learning_rate", 1e-8, 1.0, c.learning_rate);
  c.rmsprop_alpha = n.number("rmsprop_alpha", 0.0, 0.9999, c.rmsprop_alpha);
  c.clip = n.number("clip", 1e-6, 10.0, c.clip);
  c.batch_size = int(n.integer("batch_size", 1, 100000, c.batch_size));
  c.steps = int(n.integer("steps", 0, 10000, c.steps));
  c.warmup_iterations = int(n.integer("warmup_iterations", 0, 100000, c.warmup_iterations));
  c.warmup_steps = int(n.integer("warmup_steps", 0, 10000, c.warmup_steps));
  c.chunk_size = int(n.integer("chunk_size", 1, 100000, c.chunk_size));
  return c;
}

ValueConfig parse_value_config(const ConfigNode& n, ValueConfig c) {
  c.network = parse_score_network_config(n, c.network);
  c.learning_rate = n.number("learning_rate", 1e-8, 1.0, c.learning_rate);
  c.epochs = int(n.integer("epochs", 0, 1000, c.epochs));
  c.batch_size = int(n.integer("batch_size", 1, 100000, c.batch_size));
  c.chunk_size = int(n.integer("chunk_size", 1, 100000, c.chunk_size));
  return c;
}

PairTensors PairTensors::rows(const torch::Tensor& index) const {
  return {depth.index_select(0, index), desired_force.index_select(0, index), action.index_select(0, index)};
}

ExpertPairs load_expert_pairs(const std::string& path) {
  const data::DatasetReader reader = open_complete_dataset(path);
  const std::int64_t pairs = BatchStream(reader, data::Split::Train, 1, 1, 0).size();
  if (pairs == 0) throw Error(path + ": the data set holds no training pairs");
  BatchStream stream(reader, data::Split::Train, int(pairs), int(pairs), 0);
  stream.start(0, false);
  Batch b;
  stream.next(b);
  return {{b.depth, b.desired_force, b.action}, dataset_fingerprint(reader), reader.shape().height,
          reader.shape().width};
}

WassersteinCritic::WassersteinCritic(const CriticConfig& config, int threads, std::uint64_t seed,
                                     const dist::Communicator* ranks)
    : config_(config),
      network_(make_score_network(config.network, seed)),
      optimizer_(network_->parameters(),
                 torch::optim::RMSpropOptions(config.learning_rate).alpha(config.rmsprop_alpha).eps(1e-8)),
      gradient_(network_.ptr(), threads, config.chunk_size, ranks) {
  torch::NoGradGuard no_grad;
  for (auto& p : network_->parameters()) p.clamp_(-config_.clip, config_.clip);
}

double WassersteinCritic::step(const PairTensors& policy, const PairTensors& expert) {
  const std::int64_t np = policy.size(), ne = expert.size();
  const torch::Tensor depth = torch::cat({policy.depth, expert.depth}, 0);
  const torch::Tensor desired = torch::cat({policy.desired_force, expert.desired_force}, 0);
  const torch::Tensor action = torch::cat({policy.action, expert.action}, 0);
  // per pair: -D / np for the policy's, +D / ne for the expert's; the batch mean of
  // (np + ne) * weight * D is E_expert[D] - E_policy[D], the loss to descend
  const double total = double(np + ne);
  const torch::Tensor weight = torch::cat({torch::full({np}, -total / double(np)), torch::full({ne}, total / double(ne))});
  const ChunkedGradient::ChunkLoss loss = [&](torch::nn::Module& replica, std::int64_t first, std::int64_t count) {
    auto& net = dynamic_cast<ScoreNetworkImpl&>(replica);
    const torch::Tensor d =
        net.forward(depth.narrow(0, first, count), desired.narrow(0, first, count), action.narrow(0, first, count));
    return std::vector<torch::Tensor>{(weight.narrow(0, first, count) * d).mean()};
  };
  const double value = gradient_.backward(np + ne, loss).at(0);
  optimizer_.step();
  torch::NoGradGuard no_grad;
  for (auto& p : network_->parameters()) p.clamp_(-config_.clip, config_.clip);
  return -value;
}

torch::Tensor WassersteinCritic::score(const PairTensors& pairs) {
  torch::NoGradGuard no_grad;
  std::vector<torch::Tensor> parts;
  const std::int64_t n = pairs.size(), chunk = 200;
  for (std::int64_t first = 0; first < n; first += chunk) {
    const std::int64_t count = std::min(chunk, n - first);
    parts.push_back(network_->forward(pairs.depth.narrow(0, first, count), pairs.desired_force.narrow(0, first, count),
                                      pairs.action.narrow(0, first, count)));
  }
  return parts.empty() ? torch::zeros({0}) : torch::cat(parts, 0);
}

double WassersteinCritic::max_abs_parameter() const {
  double m = 0.0;
  for (const auto& p : network_->parameters()) m = std::max(m, p.abs().max().item<double>());
  return m;
}

}  // namespace socnav::learn
